// Type support for the generated C++ messages: conversion to the idlc C types that go on the
// wire and back, and a readable printer (as `lookout topic echo` shows a sample).
//
// to_c borrows: strings and sequence buffers of the C sample point into the C++ message, so
// writing a large image to DDS serializes straight from the message with no intermediate
// copy. The C sample is valid only while the message and the arena live.
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace lookout::idl {

// Specialized by the generated headers for every message type.
template <class T>
struct TypeSupport;

template <class T>
concept Message = requires {
  typename TypeSupport<T>::CType;
};

// Holds the temporary C arrays a borrowed C sample needs (sequences of structs or strings).
class BorrowArena {
 public:
  template <class E>
  E* allocate(std::size_t n) {
    auto block = std::make_unique<E[]>(n);  // value-initialized: zeroed C structs
    E* p = block.get();
    blocks_.push_back(
        std::shared_ptr<void>(block.release(), [](void* q) { delete[] static_cast<E*>(q); }));
    return p;
  }

 private:
  std::deque<std::shared_ptr<void>> blocks_;
};

inline char* borrow_string(const std::string& s) {
  return const_cast<char*>(s.c_str());
}
inline std::string copy_string(const char* s) {
  return s ? std::string(s) : std::string();
}

template <class T, class CSeq>
void borrow_sequence(const std::vector<T>& v, CSeq& seq, BorrowArena& arena) {
  using CElem = std::remove_pointer_t<decltype(seq._buffer)>;
  seq._length = seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = false;
  if (v.empty()) {
    seq._buffer = nullptr;
  } else if constexpr (std::is_arithmetic_v<T>) {
    static_assert(std::is_same_v<std::remove_cv_t<CElem>, T>, "C and C++ element types differ");
    seq._buffer = const_cast<CElem*>(v.data());
  } else if constexpr (std::is_same_v<T, std::string>) {
    seq._buffer = arena.allocate<CElem>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) seq._buffer[i] = borrow_string(v[i]);
  } else {
    seq._buffer = arena.allocate<CElem>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) TypeSupport<T>::to_c(v[i], seq._buffer[i], arena);
  }
}

template <class CSeq, class T>
void copy_sequence(const CSeq& seq, std::vector<T>& v) {
  if (seq._length == 0 || seq._buffer == nullptr) {
    v.clear();
    return;
  }
  if constexpr (std::is_arithmetic_v<T>) {
    v.assign(seq._buffer, seq._buffer + seq._length);
  } else if constexpr (std::is_same_v<T, std::string>) {
    v.resize(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) v[i] = copy_string(seq._buffer[i]);
  } else {
    v.resize(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) TypeSupport<T>::from_c(seq._buffer[i], v[i]);
  }
}

// Printing, in the YAML-like layout of `ros2 topic echo`. Long sequences of numbers (image
// data, laser ranges) are summarised, never dumped.
inline constexpr std::size_t kPrintedElements = 16;

inline void print_indent(std::ostream& os, int indent) {
  for (int i = 0; i < indent; ++i) os << ' ';
}

template <class T>
void print_scalar(std::ostream& os, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    os << (v ? "true" : "false");
  } else if constexpr (std::is_same_v<T, std::string>) {
    os << '\'' << v << '\'';
  } else if constexpr (sizeof(T) == 1) {
    os << static_cast<int>(v);
  } else {
    os << v;
  }
}

template <class T>
void print_field(std::ostream& os, int indent, const char* name, const T& v);

template <class Range>
void print_range(std::ostream& os, int indent, const char* name, const Range& r) {
  using T = std::remove_cvref_t<decltype(*std::begin(r))>;
  const std::size_t n = static_cast<std::size_t>(std::distance(std::begin(r), std::end(r)));
  print_indent(os, indent);
  os << name << ':';
  if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    os << " [";
    std::size_t shown = std::min(n, kPrintedElements);
    auto it = std::begin(r);
    for (std::size_t i = 0; i < shown; ++i, ++it) {
      if (i) os << ", ";
      print_scalar(os, *it);
    }
    if (shown < n) os << ", ... (" << n << " elements)";
    os << "]\n";
  } else {
    if (n == 0) {
      os << " []\n";
      return;
    }
    os << '\n';
    for (const auto& e : r) {
      print_indent(os, indent);
      os << "-\n";
      TypeSupport<T>::print(os, e, indent + 2);
    }
  }
}

template <class T>
void print_field(std::ostream& os, int indent, const char* name, const T& v) {
  if constexpr (Message<T>) {
    print_indent(os, indent);
    os << name << ":\n";
    TypeSupport<T>::print(os, v, indent + 2);
  } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    print_indent(os, indent);
    os << name << ": ";
    print_scalar(os, v);
    os << '\n';
  } else {
    print_range(os, indent, name, v);
  }
}

}  // namespace lookout::idl
