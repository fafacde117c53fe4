// Argument parsing shared by the command-line tools.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lookout::tools {

// The number `text` spells, all of it and finite; otherwise std::invalid_argument naming `flag`.
inline double parse_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(flag + ": '" + text + "' is not a number");
  return v;
}

// A whole number (node ids, counts, seeds), within [lo, hi].
inline long long parse_integer(const std::string& flag, const std::string& text,
                               long long lo = -(1LL << 53), long long hi = 1LL << 53) {
  const double v = parse_number(flag, text);
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
    throw std::invalid_argument(flag + ": '" + text + "' is not a whole number in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<long long>(v);
}

// The items of a comma-separated list ("book,cup"), empty ones left out.
inline std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// A tool's usage: a usage error prints "<tool>: <error>" and the usage text on standard error and
// exits with status 2. The parsers end a bad value that way instead of throwing.
class Usage {
 public:
  Usage(std::string tool, std::string text) : tool_(std::move(tool)), text_(std::move(text)) {}

  [[noreturn]] void fail(const std::string& error) const {
    std::cerr << tool_ << ": " << error << "\n" << text_;
    std::exit(2);
  }
  // The value after the flag argv[i], advancing i; "FLAG needs a value" when there is none.
  std::string value(int argc, char** argv, int& i) const {
    if (i + 1 >= argc) fail(std::string(argv[i]) + " needs a value");
    return argv[++i];
  }
  double number(const std::string& flag, const std::string& text) const {
    try {
      return parse_number(flag, text);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }
  long long integer(const std::string& flag, const std::string& text, long long lo = -(1LL << 53),
                    long long hi = 1LL << 53) const {
    try {
      return parse_integer(flag, text, lo, hi);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

 private:
  std::string tool_;
  std::string text_;
};

}  // namespace lookout::tools
