// The launch-file parser with `--set` values, and each component's parameters declared as the
// components declare them. Input: the launch file's text, then optionally a NUL byte and one
// `--set` argument per line (COMPONENT.KEY:=VALUE). Only LaunchError and ParameterError naming
// where may come out.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "components/runtime/launch.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using lookout::runtime::LaunchError;
using lookout::runtime::ParameterError;
using lookout::runtime::ParameterStore;

// Every value read as each type a component may declare it with.
void declare_all(const lookout::runtime::ComponentSpec& c) {
  for (const auto& parameter : c.parameters) {
    const std::string& key = parameter.first;
    const auto attempt = [&](auto default_value) {
      ParameterStore store(c.name, c.parameters, c.where);
      try {
        store.declare(key, default_value);
      } catch (const ParameterError& e) {
        lookout::fuzz::expect_names(e.what(), key);
      }
    };
    attempt(false);
    attempt(int64_t{0});
    attempt(0.0);
    attempt(std::string());
    attempt(std::vector<double>{});
    attempt(std::vector<int64_t>{});
    attempt(std::vector<std::string>{});
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  // The folder of the file is what $(dirname) gives: one a user could have.
  const std::string file = (lookout::fuzz::scratch_dir() / "fuzz.launch.yaml").string();
  try {
    auto d = lookout::runtime::parse_launch(text, file);
    if (nul != std::string::npos) {
      std::istringstream sets(input.substr(nul + 1));
      for (std::string line; std::getline(sets, line);) {
        try {
          d.set_parameter(line);
        } catch (const LaunchError& e) {
          lookout::fuzz::expect_names(e.what(), "--set");
        } catch (const ParameterError& e) {
          lookout::fuzz::expect_names(e.what(), "command line");
        }
      }
    }
    for (const auto& c : d.components) declare_all(c);
    for (const auto& p : d.processes()) (void)d.respawn_delay(p);
  } catch (const LaunchError& e) {
    lookout::fuzz::expect_names(e.what(), file);
  }
  return 0;
}
