// What every harness shares: the input written to a file (the loaders read files, as a user's
// input arrives), and the one accepted way to fail, the loader's documented error naming the
// file. Anything else (another exception type, an error that does not name the file, a crash,
// a sanitizer report, a hang) reaches libFuzzer and is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace lookout::fuzz {

// This process's scratch folder (libFuzzer's -fork and -jobs workers each get their own).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    // In memory where there is a tmpfs: rewriting a file on ext4 flushes it to disk at close.
    std::error_code ec;
    const auto base = std::filesystem::is_directory("/dev/shm", ec)
                          ? std::filesystem::path("/dev/shm")
                          : std::filesystem::temp_directory_path();
    auto d = base / ("lookout_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::string& name, const uint8_t* data,
                                         size_t size) {
  const auto path = scratch_dir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// The documented error must say where: a message without the file's name is a finding too.
inline void expect_names(const std::string& message, const std::string& what) {
  // LOOKOUT_FUZZ_VERBOSE=1 shows every error (to see how far a seed gets).
  if (std::getenv("LOOKOUT_FUZZ_VERBOSE") != nullptr) std::fprintf(stderr, "%s\n", message.c_str());
  if (message.find(what) == std::string::npos) {
    std::fprintf(stderr, "error does not name '%s': %s\n", what.c_str(), message.c_str());
    std::abort();
  }
}

// A small image the harnesses' inputs can name as a photo or texture ("fuzz.png", 16 x 16), so
// that inputs get past the file checks without a slow decode of a real photograph.
std::filesystem::path write_fuzz_image(const std::filesystem::path& dir);

}  // namespace lookout::fuzz
