// lookout: the command-line front end. `lookout VERB ARGS...` runs `lookout-VERB ARGS...`
// from the folder of this executable (like git), so each tool stays a small program of its own.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::read_symlink("/proc/self/exe").parent_path();
  auto verbs = [&] {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("lookout-", 0) == 0) out.push_back(name.substr(8));
    }
    std::sort(out.begin(), out.end());
    std::string s;
    for (const auto& v : out) s += " " + v;
    return s;
  };
  const std::string first = argc > 1 ? argv[1] : "";
  if (first.empty() || first == "-h" || first == "--help") {
    std::cerr << "usage: lookout VERB [ARGS...]\nverbs:" << verbs() << "\n";
    return first.empty() ? 2 : 0;
  }
  const fs::path program = dir / ("lookout-" + first);
  if (access(program.c_str(), X_OK) != 0) {
    std::cerr << "lookout: unknown verb '" << first << "' (known:" << verbs() << ")\n";
    return 2;
  }
  std::vector<char*> args;
  std::string path = program.string();
  args.push_back(path.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(path.c_str(), args.data());
  std::perror(path.c_str());
  return 127;
}
