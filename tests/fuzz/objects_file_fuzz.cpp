// The objects file (vision/objects_file.hpp, docs/objects_format.md): only common::YamlError
// naming the file. Photos may name "fuzz.png", a small image beside the file.
#include <cstdint>

#include "common/yaml_reader.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "vision/objects_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool image = (lookout::fuzz::write_fuzz_image(lookout::fuzz::scratch_dir()), true);
  (void)image;
  const auto file = lookout::fuzz::write_input("objects.yaml", data, size);
  try {
    lookout::vision::load_objects_file(file);
  } catch (const lookout::common::YamlError& e) {
    lookout::fuzz::expect_names(e.what(), file.string());
  }
  return 0;
}
