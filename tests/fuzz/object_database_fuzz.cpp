// The object database folder (vision/object_database.hpp): an entry, "fuzz.yaml", then
// optionally a NUL byte and the index, "objects.yaml" (by default one naming the entry). The
// entry's training image is "fuzz.png", a small image beside it. Only DatabaseError naming the
// file may come out.
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_support.hpp"
#include "vision/object_database.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool image = (lookout::fuzz::write_fuzz_image(lookout::fuzz::scratch_dir()), true);
  (void)image;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string entry = input.substr(0, nul);
  const std::string index = nul == std::string::npos
                                ? "format: lookout-object-database\nversion: 3\nobjects: [fuzz]\n"
                                : input.substr(nul + 1);
  lookout::fuzz::write_input("fuzz.yaml", reinterpret_cast<const uint8_t*>(entry.data()),
                             entry.size());
  lookout::fuzz::write_input("objects.yaml", reinterpret_cast<const uint8_t*>(index.data()),
                             index.size());
  try {
    lookout::vision::ObjectDatabase::load(lookout::fuzz::scratch_dir());
  } catch (const lookout::vision::DatabaseError& e) {
    lookout::fuzz::expect_names(e.what(), lookout::fuzz::scratch_dir().string());
  }
  return 0;
}
