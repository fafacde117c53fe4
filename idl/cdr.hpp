// CDR straight into the C++ messages and out of them: reads a serialized sample (XCDR1, either
// byte order, as ROS 2 and Cyclone write a final type) into the generated struct with no C sample
// in between, so a received image is copied once, from Cyclone's buffer into the message's vector;
// and writes one (XCDR1 in this machine's byte order, the bytes Cyclone writes), the image data
// referenced where the message holds it, so a published image is copied once, into Cyclone's.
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

// A sample as it is written: XCDR1 in this machine's byte order, the bytes Cyclone's own serializer
// writes for a final type (padded to 4 bytes, the padding counted in the header's options). Runs
// of numbers of at least kReferencedBytes (an image's data, a map's cells) are not copied: they
// are referenced where the message holds them, so the sample is valid only while the message
// lives; for_each_piece gives the pieces in order (as Cyclone takes them, an iovec list).
class CdrWriter {
 public:
  static constexpr std::size_t kReferencedBytes = 4096;

  CdrWriter()
      : bytes_{0x00, std::endian::native == std::endian::little ? 0x01 : 0x00, 0x00, 0x00} {}

  template <class T>
  void primitive(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    append(&v, sizeof(T));
  }
  void boolean(bool v) {
    const uint8_t b = v ? 1 : 0;
    append(&b, 1);
  }
  void string(const std::string& s) {
    primitive(static_cast<uint32_t>(s.size() + 1));  // CDR counts the terminating NUL
    append(s.data(), s.size() + 1);
  }
  template <class T>
  void numbers(const T* p, std::size_t n) {
    if (n == 0) return;
    align(sizeof(T));
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kReferencedBytes) {
      append(p, bytes);
      return;
    }
    references_.push_back({bytes_.size(), p, bytes});
    size_ += bytes;
  }
  // Ends the sample: pads it to 4 bytes, as DDSI requires. Nothing may be written after.
  void finish() {
    const auto pad = static_cast<uint8_t>((4 - size_ % 4) % 4);
    static constexpr uint8_t kZeros[4] = {};
    append(kZeros, pad);
    bytes_[3] = pad;  // the options, big-endian: the low bits count the padding
  }

  // The whole sample's size, header included.
  std::size_t size() const { return size_; }
  // f(const uint8_t* data, std::size_t size) for each piece in order; the first holds the header.
  template <class F>
  void for_each_piece(F&& f) const {
    std::size_t from = 0;
    for (const Reference& r : references_) {
      if (r.at > from) f(bytes_.data() + from, r.at - from);
      f(static_cast<const uint8_t*>(r.data), r.size);
      from = r.at;
    }
    if (bytes_.size() > from) f(bytes_.data() + from, bytes_.size() - from);
  }
  // The pieces copied into one buffer.
  std::vector<uint8_t> bytes() const {
    std::vector<uint8_t> out;
    out.reserve(size_);
    for_each_piece([&](const uint8_t* p, std::size_t n) { out.insert(out.end(), p, p + n); });
    return out;
  }

 private:
  // XCDR1 aligns every primitive to its size (at most 8), counted from the end of the header.
  void align(std::size_t alignment) {
    static constexpr uint8_t kZeros[8] = {};
    append(kZeros, (alignment - (size_ - 4) % alignment) % alignment);
  }
  void append(const void* p, std::size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
    size_ += n;
  }
  struct Reference {
    std::size_t at;  // where in bytes_ the referenced run comes
    const void* data;
    std::size_t size;
  };
  std::vector<uint8_t> bytes_;
  std::vector<Reference> references_;
  std::size_t size_ = 4;
};

// Writes one field of any type the generator makes, in the order read_cdr_field reads it.
template <class T>
void write_cdr_field(CdrWriter& w, const T& v) {
  if constexpr (Message<T>) {
    TypeSupport<T>::visit(v, [&](const char*, const auto& member) { write_cdr_field(w, member); });
  } else if constexpr (std::is_same_v<T, bool>) {
    w.boolean(v);
  } else if constexpr (std::is_arithmetic_v<T>) {
    w.primitive(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    w.string(v);
  } else {
    using E = typename T::value_type;
    if constexpr (!IsStdArray<T>::value) w.primitive(static_cast<uint32_t>(v.size()));
    if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
      w.numbers(v.data(), v.size());
    } else {
      for (const auto& e : v) write_cdr_field(w, e);
    }
  }
}

// The whole sample of `m`, finished; it references `m`'s large runs of numbers.
template <Message T>
void write_cdr(const T& m, CdrWriter& w) {
  write_cdr_field(w, m);
  w.finish();
}

}  // namespace lookout::idl
