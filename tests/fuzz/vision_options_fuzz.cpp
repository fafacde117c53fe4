// The vision options file (vision/options.hpp): only std::invalid_argument naming the file.
#include <cstdint>
#include <stdexcept>

#include "tests/fuzz/fuzz_support.hpp"
#include "vision/options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = lookout::fuzz::write_input("vision.yaml", data, size);
  try {
    lookout::vision::load_vision_options(file);
  } catch (const std::invalid_argument& e) {
    lookout::fuzz::expect_names(e.what(), file.string());
  }
  return 0;
}
