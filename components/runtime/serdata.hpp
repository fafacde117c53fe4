// The sertype of the project's DDS writers: its samples are the CDR a Publisher writes straight
// from the C++ message (idl::CdrWriter), the message's large runs of numbers (an image's data)
// referenced where the message holds it and the message kept alive by the sample, so an image is
// never copied on the way out but by the kernel. Cyclone sends each fragment from the reference
// (to_ser_ref); only a fragment that straddles two pieces is copied, into a buffer of its own.
// So a message must not change once published, as local subscriptions already share it: a
// retransmit sends what the message holds then.
//
// The wire is what Cyclone's own sertype writes (XCDR1, the idlc type's name, keyless), so peers
// of any kind read it; only writers use it (a topic may have several sertypes of one type name),
// readers keep the idlc type's. It has no C sample: Cyclone never needs one from a writer that
// only dds_writecdr feeds, and the calls that would (dds_write, dds_read on it) are refused.
#pragma once

#include <dds/ddsi/ddsi_serdata.h>

#include <memory>

#include "idl/cdr.hpp"

namespace lookout::runtime {

// A new sertype of `type_name` (the idlc descriptor's m_typename) for dds_create_topic_sertype,
// which takes it over.
ddsi_sertype* new_cdr_sertype(const char* type_name);

// A sample of `type` (one made by new_cdr_sertype) holding `cdr`, finished, whose referenced runs
// `owner` keeps alive as long as Cyclone holds the sample (a reliable writer's history, a
// retransmit). The caller owns the reference (dds_writecdr takes it).
ddsi_serdata* new_cdr_serdata(const ddsi_sertype* type, idl::CdrWriter&& cdr,
                              std::shared_ptr<const void> owner);

// Whether `type` is one made by new_cdr_sertype.
bool is_cdr_sertype(const ddsi_sertype* type);

}  // namespace lookout::runtime
