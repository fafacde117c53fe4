// The sertype Cyclone serializes a topic's samples with. CDR written by the project is handed to
// Cyclone in it (ddsi_serdata_from_ser_iov, dds_writecdr), and a recording's bytes are turned
// back into samples with it. Cyclone 0.10 has no call that gives a topic's sertype, so it is
// learned from one sample written and taken in a partition no other process uses.
#pragma once

#include <dds/dds.h>

struct ddsi_sertype;

namespace lookout::runtime {

// Null when Cyclone could not create the probe's writer or reader or deliver the sample (out of
// resources): the caller says so. The topic keeps the sertype alive.
const ddsi_sertype* probe_sertype(dds_entity_t participant, dds_entity_t topic,
                                  const dds_topic_descriptor_t* descriptor);

}  // namespace lookout::runtime
