#include "components/runtime/serdata.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace lookout::runtime {

namespace {

struct CdrSertype : ddsi_sertype {};

// A sample: the CDR in pieces, in order. Key samples (keyless types: dispose, unregister) hold the
// encapsulation header alone.
struct CdrSerdata : ddsi_serdata {
  struct Piece {
    std::size_t at;  // offset in the sample
    const uint8_t* data;
    std::size_t size;
  };
  idl::CdrWriter cdr;
  std::shared_ptr<const void> owner;
  std::vector<Piece> pieces;
  std::size_t size = 0;
  std::vector<uint8_t> owned;  // the bytes of a sample made from bytes (from_ser_iov)

  void index() {
    pieces.clear();
    size = 0;
    cdr.for_each_piece([&](const uint8_t* p, std::size_t n) {
      pieces.push_back({size, p, n});
      size += n;
    });
  }
  void own(std::vector<uint8_t> bytes) {
    owned = std::move(bytes);
    pieces = {{0, owned.data(), owned.size()}};
    size = owned.size();
  }
  // Copies [off, off + n) into `out`.
  void copy(std::size_t off, std::size_t n, uint8_t* out) const {
    for (const Piece& p : pieces) {
      if (n == 0) break;
      if (off >= p.at + p.size) continue;
      const std::size_t from = off - p.at, k = std::min(n, p.size - from);
      std::memcpy(out, p.data + from, k);
      out += k;
      off += k;
      n -= k;
    }
    // The padding to 4 bytes past the end (to_ser may ask for it) is undefined: zeros.
    if (n > 0) std::memset(out, 0, n);
  }
};

CdrSerdata* as_cdr(ddsi_serdata* d) {
  return static_cast<CdrSerdata*>(d);
}
const CdrSerdata* as_cdr(const ddsi_serdata* d) {
  return static_cast<const CdrSerdata*>(d);
}

CdrSerdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind) {
  auto* d = new CdrSerdata();
  ddsi_serdata_init(d, type, kind);
  // Keyless: every sample is of the one instance.
  d->hash = type->serdata_basehash;
  return d;
}

// The 4 bytes of a key sample of a keyless type: the XCDR1 header of this machine's byte order.
ddsi_serdata* new_key_serdata(const ddsi_sertype* type) {
  CdrSerdata* d = new_serdata(type, SDK_KEY);
  idl::CdrWriter w;
  d->own(w.bytes());
  return d;
}

bool eqkey(const ddsi_serdata*, const ddsi_serdata*) {
  return true;
}

uint32_t get_size(const ddsi_serdata* d) {
  return static_cast<uint32_t>(as_cdr(d)->size);
}

ddsi_serdata* from_ser(const ddsi_sertype*, ddsi_serdata_kind, const nn_rdata*, std::size_t) {
  return nullptr;  // no reader takes this sertype
}

ddsi_serdata* from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind,
                           ddsrt_msg_iovlen_t niov, const ddsrt_iovec_t* iov, std::size_t size) {
  CdrSerdata* d = new_serdata(type, kind);
  std::vector<uint8_t> bytes;
  bytes.reserve(size);
  for (ddsrt_msg_iovlen_t i = 0; i < niov && bytes.size() < size; ++i) {
    const auto* p = static_cast<const uint8_t*>(iov[i].iov_base);
    bytes.insert(bytes.end(), p, p + std::min<std::size_t>(iov[i].iov_len, size - bytes.size()));
  }
  d->own(std::move(bytes));
  return d;
}

ddsi_serdata* from_keyhash(const ddsi_sertype* type, const ddsi_keyhash*) {
  return new_key_serdata(type);
}

ddsi_serdata* from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void*) {
  // There is no C sample; a key sample of a keyless type needs none (a writer's unregister).
  return kind == SDK_KEY ? new_key_serdata(type) : nullptr;
}

void to_ser(const ddsi_serdata* d, std::size_t off, std::size_t sz, void* buf) {
  as_cdr(d)->copy(off, sz, static_cast<uint8_t*>(buf));
}

ddsi_serdata* to_ser_ref(const ddsi_serdata* d, std::size_t off, std::size_t sz,
                         ddsrt_iovec_t* ref) {
  const CdrSerdata* s = as_cdr(d);
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  for (const CdrSerdata::Piece& p : s->pieces) {
    if (off >= p.at && off + sz <= p.at + p.size) {
      ref->iov_base = const_cast<uint8_t*>(p.data + (off - p.at));
      return ddsi_serdata_ref(d);
    }
  }
  // Straddles two pieces (or the padding past the end): a copy of its own, freed by unref.
  auto* copy = new uint8_t[sz];
  s->copy(off, sz, copy);
  ref->iov_base = copy;
  return ddsi_serdata_ref(d);
}

void to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t* ref) {
  const auto* base = static_cast<const uint8_t*>(ref->iov_base);
  const CdrSerdata* s = as_cdr(d);
  const bool in_a_piece = std::any_of(s->pieces.begin(), s->pieces.end(), [&](const auto& p) {
    return std::less_equal<const uint8_t*>()(p.data, base) &&
           std::less<const uint8_t*>()(base, p.data + p.size);
  });
  if (!in_a_piece) delete[] base;
  ddsi_serdata_unref(d);
}

bool to_sample(const ddsi_serdata*, void*, void**, void*) {
  return false;
}

ddsi_serdata* to_untyped(const ddsi_serdata* d) {
  return new_key_serdata(d->type);
}

bool untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) {
  return true;  // keyless: a key sample has nothing to fill in
}

void free_serdata(ddsi_serdata* d) {
  delete as_cdr(d);
}

std::size_t print(const ddsi_sertype* type, const ddsi_serdata* d, char* buf, std::size_t size) {
  const int n = std::snprintf(buf, size, "%s, %zu bytes of CDR", type->type_name, as_cdr(d)->size);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

void get_keyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) {
  std::memset(buf->value, 0, sizeof(buf->value));
}

const ddsi_serdata_ops kCdrSerdataOps = [] {
  ddsi_serdata_ops ops{};
  ops.eqkey = eqkey;
  ops.get_size = get_size;
  ops.from_ser = from_ser;
  ops.from_ser_iov = from_ser_iov;
  ops.from_keyhash = from_keyhash;
  ops.from_sample = from_sample;
  ops.to_ser = to_ser;
  ops.to_ser_ref = to_ser_ref;
  ops.to_ser_unref = to_ser_unref;
  ops.to_sample = to_sample;
  ops.to_untyped = to_untyped;
  ops.untyped_to_sample = untyped_to_sample;
  ops.free = free_serdata;
  ops.print = print;
  ops.get_keyhash = get_keyhash;
  return ops;
}();

void free_sertype(ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete static_cast<CdrSertype*>(t);
}

// No C samples: Cyclone asks for them only for dds_write, dds_read and dds_take on this sertype,
// which nothing calls; a sample it allocates anyway is an empty block.
void zero_samples(const ddsi_sertype*, void*, std::size_t) {}

void realloc_samples(void** ptrs, const ddsi_sertype*, void* old, std::size_t oldcount,
                     std::size_t count) {
  auto* samples = static_cast<char*>(std::realloc(old, std::max<std::size_t>(count, 1)));
  for (std::size_t i = 0; i < count; ++i) ptrs[i] = samples + i;
  (void)oldcount;
}

void free_samples(const ddsi_sertype*, void** ptrs, std::size_t count, dds_free_op_t op) {
  if (count > 0 && (op & DDS_FREE_ALL_BIT)) std::free(ptrs[0]);
}

bool equal(const ddsi_sertype*, const ddsi_sertype*) {
  return true;  // Cyclone has compared the type names and the ops already
}

uint32_t hash(const ddsi_sertype*) {
  return 0;
}

std::size_t get_serialized_size(const ddsi_sertype*, const void*) {
  return SIZE_MAX;
}

bool serialize_into(const ddsi_sertype*, const void*, void*, std::size_t) {
  return false;
}

const ddsi_sertype_ops kCdrSertypeOps = [] {
  ddsi_sertype_ops ops{};
  ops.version = ddsi_sertype_v0;
  ops.free = free_sertype;
  ops.zero_samples = zero_samples;
  ops.realloc_samples = realloc_samples;
  ops.free_samples = free_samples;
  ops.equal = equal;
  ops.hash = hash;
  ops.get_serialized_size = get_serialized_size;
  ops.serialize_into = serialize_into;
  return ops;
}();

}  // namespace

ddsi_sertype* new_cdr_sertype(const char* type_name) {
  auto* t = new CdrSertype();
  ddsi_sertype_init_flags(t, type_name, &kCdrSertypeOps, &kCdrSerdataOps,
                          DDSI_SERTYPE_FLAG_TOPICKIND_NO_KEY);
  // Left as Cyclone's default (XCDR1 and XCDR2), as the idlc type's is: a topic's sertypes must
  // agree on it. A writer offers the first, XCDR1, what the project writes.
  return t;
}

ddsi_serdata* new_cdr_serdata(const ddsi_sertype* type, idl::CdrWriter&& cdr,
                              std::shared_ptr<const void> owner) {
  CdrSerdata* d = new_serdata(type, SDK_DATA);
  d->cdr = std::move(cdr);
  d->owner = std::move(owner);
  d->index();
  return d;
}

bool is_cdr_sertype(const ddsi_sertype* type) {
  return type != nullptr && type->ops == &kCdrSertypeOps;
}

}  // namespace lookout::runtime
