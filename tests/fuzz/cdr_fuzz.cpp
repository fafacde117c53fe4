// Raw CDR bytes as they arrive from the network, through Cyclone DDS's deserializer (its
// normalization of the payload, then the read into the C sample) into a message type, then the
// project's conversion and validation. Subscriptions no longer read through Cyclone's deserializer
// (they read XCDR1 only, with idl/cdr.hpp, which cdr_reader fuzzes); the normalization here still
// runs on every sample Cyclone receives, and tools that take C samples still use the rest.
//
// $LOOKOUT_FUZZ_TYPE names the type ("sensor_msgs/msg/CameraInfo"); unset, the input's first
// byte picks one of all the project's types. With $LOOKOUT_FUZZ_VIA_READER=1 the sample goes
// through a real writer and reader of one participant (dds_writecdr, dds_take) instead of
// straight to the C sample. With $LOOKOUT_FUZZ_WRITE_SEEDS=DIR it writes one serialized sample
// of each type into DIR (the seed corpus, as Cyclone writes them) and exits.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "idl/validation.hpp"
#include "msg/all_types.hpp"

namespace {

struct FuzzType {
  std::string ros_name;
  const dds_topic_descriptor_t* descriptor = nullptr;
  dds_entity_t writer = 0;
  dds_entity_t reader = 0;
  const ddsi_sertype* sertype = nullptr;
  std::function<void(const void* c_sample)> check;  // conversion, validation, printing
};

std::vector<FuzzType> g_types;
bool g_via_reader = false;

template <class T>
FuzzType make_type(dds_entity_t participant) {
  using TS = lookout::idl::TypeSupport<T>;
  FuzzType t;
  t.ros_name = TS::kRosName;
  t.descriptor = TS::descriptor();
  const std::string topic_name = "fuzz_" + std::to_string(g_types.size());
  const dds_entity_t topic =
      dds_create_topic(participant, t.descriptor, topic_name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  t.writer = dds_create_writer(participant, topic, qos, nullptr);
  t.reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (topic < 0 || t.writer < 0 || t.reader < 0) {
    std::fprintf(stderr, "cdr_fuzz: cannot create the DDS entities of %s\n", TS::kRosName);
    std::abort();
  }
  // The sertype Cyclone deserializes with: that of a sample written and taken once.
  T message;
  lookout::idl::BorrowArena arena;
  typename TS::CType c{};
  TS::to_c(message, c, arena);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (dds_write(t.writer, &c) < 0 || dds_takecdr(t.reader, &sd, 1, &info, 0) != 1) {
    std::fprintf(stderr, "cdr_fuzz: cannot take a sample of %s\n", TS::kRosName);
    std::abort();
  }
  t.sertype = sd->type;  // the topic keeps it
  if (const char* seeds = std::getenv("LOOKOUT_FUZZ_WRITE_SEEDS")) {
    std::vector<unsigned char> bytes(ddsi_serdata_size(sd) + 1);
    bytes[0] = static_cast<unsigned char>(g_types.size());  // the selector byte
    ddsi_serdata_to_ser(sd, 0, bytes.size() - 1, bytes.data() + 1);
    std::string name = TS::kRosName;
    for (char& ch : name) ch = ch == '/' ? '_' : ch;
    std::FILE* f = std::fopen((std::string(seeds) + "/" + name).c_str(), "wb");
    if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) std::abort();
    std::fclose(f);
  }
  ddsi_serdata_unref(sd);
  t.check = [](const void* c_sample) {
    T m;
    TS::from_c(*static_cast<const typename TS::CType*>(c_sample), m);
    if (lookout::idl::validate(m).empty()) {
      std::ostringstream os;
      TS::print(os, m, 0);
    }
  };
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const dds_entity_t participant = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cdr_fuzz: cannot create a DDS participant: %s\n",
                 dds_strretcode(participant));
    std::abort();
  }
  const char* only = std::getenv("LOOKOUT_FUZZ_TYPE");
  lookout::idl::for_each_message_type([&]<class T>() {
    if (only == nullptr || *only == '\0' ||
        lookout::idl::TypeSupport<T>::kRosName == std::string(only))
      g_types.push_back(make_type<T>(participant));
  });
  if (g_types.empty()) {
    std::fprintf(stderr, "cdr_fuzz: LOOKOUT_FUZZ_TYPE=%s is not a type of the project\n", only);
    std::abort();
  }
  if (std::getenv("LOOKOUT_FUZZ_WRITE_SEEDS") != nullptr) std::exit(0);
  const char* via = std::getenv("LOOKOUT_FUZZ_VIA_READER");
  g_via_reader = via != nullptr && std::strcmp(via, "1") == 0;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const FuzzType* type = &g_types.front();
  if (g_types.size() > 1) {
    if (size == 0) return 0;
    type = &g_types[data[0] % g_types.size()];
    ++data;
    --size;
  }
  // XCDR2 (encapsulation 00 06..00 0b) is left out: Cyclone 0.10.2 reads past a truncated 8-byte
  // value of it (docs/RELIABILITY.md, pinned by Cdr.CycloneXcdr2TruncatedEightByteValuesPass-
  // ItsBoundsCheck), and fuzzing it finds only that known defect again (2026-12-21: a
  // PoseWithCovariance, a 344-byte read past the payload in dds_stream_read_sample). This target
  // calls Cyclone's deserializer itself, so the subscriptions' refusal of XCDR2 does not apply.
  if (size >= 2 && data[0] == 0 && data[1] >= 0x06 && data[1] <= 0x0b) return 0;
  std::vector<unsigned char> bytes(data, data + size);
  ddsrt_iovec_t iov;
  iov.iov_base = bytes.data();
  iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
  // NULL: Cyclone refuses the payload, as it drops such a sample off the network.
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(type->sertype, SDK_DATA, 1, &iov, bytes.size());
  if (sd == nullptr) return 0;
  void* sample = dds_alloc(type->descriptor->m_size);
  bool have = false;
  if (g_via_reader) {
    if (dds_writecdr(type->writer, sd) >= 0) {  // takes the reference
      void* samples[1] = {sample};
      dds_sample_info_t info;
      have = dds_take(type->reader, samples, &info, 1, 1) == 1 && info.valid_data;
    }
  } else {
    have = ddsi_serdata_to_sample(sd, sample, nullptr, nullptr);
    ddsi_serdata_unref(sd);
  }
  if (have) type->check(sample);
  dds_sample_free(sample, type->descriptor, DDS_FREE_ALL);
  return 0;
}
