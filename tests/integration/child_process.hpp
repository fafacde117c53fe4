// A child process for integration tests: started with posix_spawn (safe in a process that
// already runs DDS threads), its stdout and stderr captured to files, stopped and waited for
// with timeouts so a hung child fails the test instead of hanging it.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace lookout::testing {

inline std::filesystem::path make_temp_dir(const std::string& stem) {
  std::string pattern = (std::filesystem::temp_directory_path() / (stem + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

// A fresh directory under the temporary directory, removed with its files when it goes out of
// scope, so that test runs leave nothing behind.
class TempDir {
 public:
  explicit TempDir(const std::string& stem) : path_(make_temp_dir(stem)) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }  // NOLINT: used as its path
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> args) {
    static int counter = 0;
    dir_ = make_temp_dir("lookout-child");
    out_ = dir_ / ("out" + std::to_string(counter) + ".txt");
    err_ = dir_ / ("err" + std::to_string(counter++) + ".txt");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  }
  ~ChildProcess() {
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      int status;
      waitpid(pid_, &status, 0);
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The exit code (128 + signal if killed), or nothing if it is still running at the timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (exit_code_) return exit_code_;
    const auto until = std::chrono::steady_clock::now() + timeout;
    do {
      int status = 0;
      struct rusage usage {};
      const pid_t r = wait4(pid_, &status, WNOHANG, &usage);
      if (r == pid_) {
        peak_rss_kb_ = usage.ru_maxrss;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (std::chrono::steady_clock::now() < until);
    return std::nullopt;
  }
  void signal(int sig) { kill(pid_, sig); }
  // Asks it to stop (SIGINT) and waits; kills it if it does not.
  std::optional<int> stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
    signal(SIGINT);
    auto code = wait(timeout);
    if (!code) {
      signal(SIGKILL);
      wait(std::chrono::milliseconds(5000));
    }
    return code;
  }
  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }
  pid_t pid() const { return pid_; }
  // Its peak resident memory (the process itself, not its children), once it has ended.
  long peak_rss_kb() const { return peak_rss_kb_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  long peak_rss_kb_ = 0;
  std::filesystem::path dir_, out_, err_;
};

}  // namespace lookout::testing
