// The sertype Cyclone serializes an idlc topic's samples with: a recording's bytes are turned back
// into samples with it (ddsi_serdata_from_ser_iov, dds_writecdr). Publishers do not need it: they
// write with the project's own sertype (serdata.hpp). Cyclone 0.10 has no call that gives a
// topic's sertype, so it is learned from one sample written and taken in a partition no other
// process uses.
#pragma once

#include <dds/dds.h>

struct ddsi_sertype;

namespace lookout::runtime {

// Null when Cyclone could not create the probe's writer or reader or deliver the sample (out of
// resources): the caller says so. The topic keeps the sertype alive.
const ddsi_sertype* probe_sertype(dds_entity_t participant, dds_entity_t topic,
                                  const dds_topic_descriptor_t* descriptor);

}  // namespace lookout::runtime
