// Raw CDR bytes as they arrive from the network, through the project's own reader (idl/cdr.hpp,
// what a subscription reads XCDR1 samples with) into a message type, then validation and
// printing (what a subscription and `lookout topic echo` do next). No DDS: the reader takes bytes.
//
// The input's first byte picks one of all the project's types, in the order of cdr_fuzz (so the
// two share seeds: corpus/cdr_reader holds Cyclone-written samples of every type).
#include <cstdint>
#include <sstream>
#include <vector>

#include "idl/validation.hpp"
#include "msg/all_types.hpp"

namespace {

using Reader = void (*)(const uint8_t*, std::size_t);
std::vector<Reader> g_readers;

template <class T>
void read_one(const uint8_t* data, std::size_t size) {
  T m;
  try {
    lookout::idl::read_cdr(data, size, m);
  } catch (const lookout::idl::CdrError&) {
    return;  // refused, as a subscription refuses it
  }
  if (lookout::idl::validate(m).empty()) {
    std::ostringstream os;
    lookout::idl::TypeSupport<T>::print(os, m, 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  lookout::idl::for_each_message_type([&]<class T>() { g_readers.push_back(&read_one<T>); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const Reader read = g_readers[data[0] % g_readers.size()];
  // The exact length, so AddressSanitizer sees any read past the sample.
  const std::vector<uint8_t> bytes(data + 1, data + size);
  read(bytes.data(), bytes.size());
  return 0;
}
