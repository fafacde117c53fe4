// CDR straight into the C++ messages: reads a serialized sample (XCDR1, either byte order, as
// ROS 2 and Cyclone write a final type) into the generated struct with no C sample in between,
// so a received image is copied once, from Cyclone's buffer into the message's vector.
//
// Every read is bounds-checked against the buffer; a sample that ends early, claims a sequence
// longer than what is left, a string without its terminating NUL, or a boolean that is neither 0
// nor 1 is refused with a CdrError naming the type, the field and the byte offset. Any other
// encoding (XCDR2, whose 8-byte alignment and delimiter headers differ, or a parameter list) is
// refused too, naming it: no writer of this project or of ROS 2 writes one, and Cyclone 0.10.2's
// own deserializer reads past a truncated XCDR2 sample (docs/RELIABILITY.md).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "idl/type_support.hpp"

namespace lookout::idl {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The 4-byte encapsulation header that starts every serialized sample.
enum class CdrEncoding { kXcdr1LittleEndian, kXcdr1BigEndian, kOther };
inline CdrEncoding cdr_encoding(const uint8_t* bytes, std::size_t size) {
  if (size < 4 || bytes[0] != 0) return CdrEncoding::kOther;
  if (bytes[1] == 0x01) return CdrEncoding::kXcdr1LittleEndian;  // CDR_LE
  if (bytes[1] == 0x00) return CdrEncoding::kXcdr1BigEndian;     // CDR_BE
  return CdrEncoding::kOther;
}
// The encapsulation a sample's first two bytes name (XTypes 1.3, 7.6.3.1.2), as errors give it.
inline std::string cdr_encoding_name(const uint8_t* bytes, std::size_t size) {
  if (size < 2) return "no encapsulation (" + std::to_string(size) + " byte(s))";
  static const char* const kNames[] = {"XCDR1 big-endian",
                                       "XCDR1 little-endian",
                                       "XCDR1 parameter list big-endian",
                                       "XCDR1 parameter list little-endian",
                                       nullptr,
                                       nullptr,
                                       "XCDR2 big-endian",
                                       "XCDR2 little-endian",
                                       "XCDR2 delimited big-endian",
                                       "XCDR2 delimited little-endian",
                                       "XCDR2 parameter list big-endian",
                                       "XCDR2 parameter list little-endian"};
  char id[8];
  std::snprintf(id, sizeof(id), "%02x %02x", bytes[0], bytes[1]);
  const char* name = bytes[0] == 0 && bytes[1] < std::size(kNames) ? kNames[bytes[1]] : nullptr;
  return std::string(name ? name : "an unknown encapsulation") + " (" + id + ")";
}

class CdrReader {
 public:
  // `bytes` holds the whole sample, encapsulation header first; `type` names it in errors.
  CdrReader(const uint8_t* bytes, std::size_t size, const char* type) : type_(type) {
    const CdrEncoding e = cdr_encoding(bytes, size);
    if (e == CdrEncoding::kOther) {
      fail_header(bytes, size);
    }
    swap_ = (e == CdrEncoding::kXcdr1BigEndian) == (std::endian::native == std::endian::little);
    data_ = bytes + 4;
    size_ = size - 4;
  }

  template <class T>
  void primitive(const char* field, T& v) {
    static_assert(std::is_arithmetic_v<T>);
    const uint8_t* p = take(field, sizeof(T), sizeof(T));
    std::memcpy(&v, p, sizeof(T));
    if (swap_) v = byteswap_value(v);
  }
  void boolean(const char* field, bool& v) {
    const uint8_t b = *take(field, 1, 1);
    if (b > 1) {
      fail(field, "a boolean of " + std::to_string(b) + " (0 or 1)");
    }
    v = b == 1;
  }
  void string(const char* field, std::string& s) {
    uint32_t n = 0;
    primitive(field, n);
    if (n == 0) fail(field, "a string of length 0 (CDR counts the terminating NUL)");
    const uint8_t* p = take(field, n, 1);
    if (p[n - 1] != 0) fail(field, "a string without its terminating NUL");
    s.assign(reinterpret_cast<const char*>(p), n - 1);
  }
  // A sequence's element count, refused when it cannot fit in what is left of the sample (every
  // element takes at least `min_element_bytes`), so a garbage length never allocates.
  uint32_t length(const char* field, std::size_t min_element_bytes) {
    uint32_t n = 0;
    primitive(field, n);
    if (min_element_bytes > 0 && n > remaining() / min_element_bytes) {
      fail(field, "a sequence of " + std::to_string(n) + " elements where " +
                      std::to_string(remaining()) + " bytes are left");
    }
    return n;
  }
  // n numbers in a row, as sequences and arrays of primitives hold them.
  template <class T>
  void numbers(const char* field, T* out, std::size_t n) {
    if (n == 0) return;
    const uint8_t* p = take(field, n * sizeof(T), sizeof(T));
    std::memcpy(static_cast<void*>(out), p, n * sizeof(T));
    if (swap_ && sizeof(T) > 1) {
      for (std::size_t i = 0; i < n; ++i) out[i] = byteswap_value(out[i]);
    }
  }
  template <class T>
  void number_vector(const char* field, std::vector<T>& v, std::size_t n) {
    if constexpr (sizeof(T) == 1) {
      // One pass: a 6 MB image is copied once, never zero-filled first.
      const uint8_t* p = take(field, n, 1);
      v.assign(reinterpret_cast<const T*>(p), reinterpret_cast<const T*>(p) + n);
    } else {
      v.resize(n);
      numbers(field, v.data(), n);
    }
  }

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  const char* type() const { return type_; }

 private:
  // Aligns to `alignment` (at most 8 in XCDR1) and takes `n` bytes, or fails naming the field.
  const uint8_t* take(const char* field, std::size_t n, std::size_t alignment) {
    const std::size_t a = alignment > 8 ? 8 : alignment;
    const std::size_t pad = (a - pos_ % a) % a;
    if (pad > remaining() || n > remaining() - pad) {
      throw CdrError(std::string(type_) + ": the CDR ends at byte " + std::to_string(size_ + 4) +
                     " where field '" + field + "' needs " + std::to_string(n) +
                     " byte(s) at byte " + std::to_string(pos_ + pad + 4));
    }
    const uint8_t* p = data_ + pos_ + pad;
    pos_ += pad + n;
    return p;
  }
  [[noreturn]] void fail(const char* field, const std::string& what) const {
    throw CdrError(std::string(type_) + ": field '" + field + "' before byte " +
                   std::to_string(pos_ + 4) + " holds " + what);
  }
  [[noreturn]] void fail_header(const uint8_t* bytes, std::size_t size) const {
    if (size < 4) {
      throw CdrError(std::string(type_) + ": " + std::to_string(size) +
                     " byte(s), fewer than the 4 of the CDR encapsulation header");
    }
    throw CdrError(std::string(type_) + ": encapsulation " + cdr_encoding_name(bytes, size) +
                   " is not XCDR1 (00 00 big-endian or 00 01 little-endian), the only one read");
  }
  template <class T>
  static T byteswap_value(T v) {
    if constexpr (sizeof(T) == 1) {
      return v;
    } else {
      using U = std::conditional_t<sizeof(T) == 2, uint16_t,
                                   std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>;
      U u;
      std::memcpy(&u, &v, sizeof(T));
      if constexpr (sizeof(T) == 2) {
        u = __builtin_bswap16(u);
      } else if constexpr (sizeof(T) == 4) {
        u = __builtin_bswap32(u);
      } else {
        u = __builtin_bswap64(u);
      }
      std::memcpy(&v, &u, sizeof(T));
      return v;
    }
  }

  const char* type_;
  const uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t pos_ = 0;  // from the end of the encapsulation header, where alignment counts from
  bool swap_ = false;
};

template <class T>
struct IsStdArray : std::false_type {};
template <class E, std::size_t N>
struct IsStdArray<std::array<E, N>> : std::true_type {};

// Reads one field of any type the generator makes (TypeSupport<T>::visit lists a struct's).
template <class T>
void read_cdr_field(CdrReader& r, const char* field, T& v) {
  if constexpr (Message<T>) {
    TypeSupport<T>::visit(v,
                          [&](const char* name, auto& member) { read_cdr_field(r, name, member); });
  } else if constexpr (std::is_same_v<T, bool>) {
    r.boolean(field, v);
  } else if constexpr (std::is_arithmetic_v<T>) {
    r.primitive(field, v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    r.string(field, v);
  } else if constexpr (IsStdArray<T>::value) {
    using E = typename T::value_type;
    if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
      r.numbers(field, v.data(), v.size());
    } else {
      for (auto& e : v) read_cdr_field(r, field, e);
    }
  } else {
    using E = typename T::value_type;
    if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
      r.number_vector(field, v, r.length(field, sizeof(E)));
    } else {
      // Every element of a struct or string takes at least one byte (a ROS 2 struct has a field).
      const uint32_t n = r.length(field, 1);
      v.clear();
      v.resize(n);
      for (auto& e : v) read_cdr_field(r, field, e);
    }
  }
}

// The whole sample `bytes` (encapsulation header first) into `m`; throws CdrError.
template <Message T>
void read_cdr(const uint8_t* bytes, std::size_t size, T& m) {
  CdrReader r(bytes, size, TypeSupport<T>::kRosName);
  read_cdr_field(r, TypeSupport<T>::kRosName, m);
}

}  // namespace lookout::idl
