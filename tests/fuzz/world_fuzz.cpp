// The world loader (drivers/sim/world.hpp) on arbitrary bytes: a world file is what a user
// writes, so only WorldError naming the file may come out.
#include <cstdint>
#include <string>

#include "drivers/sim/world.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto dir = [] {
    lookout::fuzz::write_fuzz_image(lookout::fuzz::scratch_dir());
    return lookout::fuzz::scratch_dir();
  }();
  const auto file = dir / "world.yaml";
  try {
    lookout::sim::parse_world(std::string(reinterpret_cast<const char*>(data), size), file);
  } catch (const lookout::sim::WorldError& e) {
    lookout::fuzz::expect_names(e.what(), file.string());
  }
  return 0;
}
