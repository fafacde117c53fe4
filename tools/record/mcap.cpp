#include "tools/record/mcap.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

namespace lookout::mcap {

namespace {

// Little-endian fields as the spec lays them out; strings and byte arrays length-prefixed.
struct Out {
  std::vector<uint8_t>& b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  // Map<uint16, uint64>: its byte length, then the pairs.
  void map16(const std::map<uint16_t, uint64_t>& m) {
    u32(static_cast<uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) {
      u16(k);
      u64(v);
    }
  }
};

// Bounded reads of one record's body; every failure names file, offset and record.
struct In {
  const uint8_t* p;
  std::size_t n;
  std::string where;  // "FILE: offset N, Chunk record"
  std::size_t pos = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw McapError(where + ": " + what + " (at byte " + std::to_string(pos) + " of " +
                    std::to_string(n) + ")");
  }
  void need(std::size_t k, const char* field) const {
    if (n - pos < k) fail(std::string("cut short in its ") + field);
  }
  uint64_t le(int k, const char* field) {
    need(static_cast<std::size_t>(k), field);
    uint64_t v = 0;
    for (int i = 0; i < k; ++i) v |= static_cast<uint64_t>(p[pos + i]) << (8 * i);
    pos += static_cast<std::size_t>(k);
    return v;
  }
  uint8_t u8(const char* f) { return static_cast<uint8_t>(le(1, f)); }
  uint16_t u16(const char* f) { return static_cast<uint16_t>(le(2, f)); }
  uint32_t u32(const char* f) { return static_cast<uint32_t>(le(4, f)); }
  uint64_t u64(const char* f) { return le(8, f); }
  std::string str(const char* field) {
    const uint32_t len = u32(field);
    need(len, field);
    std::string s(reinterpret_cast<const char*>(p + pos), len);
    pos += len;
    return s;
  }
  std::map<uint16_t, uint64_t> map16(const char* field) {
    const uint32_t len = u32(field);
    need(len, field);
    if (len % 10 != 0) fail(std::string(field) + " has a length not a multiple of 10");
    std::map<uint16_t, uint64_t> m;
    const std::size_t end = pos + len;
    while (pos < end) {
      const uint16_t k = u16(field);
      m[k] = u64(field);
    }
    return m;
  }
  Metadata string_map(const char* field) {
    const uint32_t len = u32(field);
    need(len, field);
    const std::size_t end = pos + len;
    Metadata m;
    while (pos < end) {
      std::string k = str(field);
      std::string v = str(field);
      if (pos > end) fail(std::string(field) + " runs past its length");
      m.emplace_back(std::move(k), std::move(v));
    }
    return m;
  }
};

std::string where(const std::string& path, uint64_t offset, uint8_t op) {
  return path + ": offset " + std::to_string(offset) + ", " + opcode_name(op) + " record";
}

Schema parse_schema(In& in) {
  Schema s;
  s.id = in.u16("id");
  s.name = in.str("name");
  s.encoding = in.str("encoding");
  s.data = in.str("data");
  if (s.id == 0) in.fail("schema id 0 is reserved");
  return s;
}

Channel parse_channel(In& in) {
  Channel c;
  c.id = in.u16("id");
  c.schema_id = in.u16("schema_id");
  c.topic = in.str("topic");
  c.message_encoding = in.str("message_encoding");
  c.metadata = in.string_map("metadata");
  return c;
}

Message parse_message(In& in) {
  Message m;
  m.channel_id = in.u16("channel_id");
  m.sequence = in.u32("sequence");
  m.log_time = in.u64("log_time");
  m.publish_time = in.u64("publish_time");
  m.data = in.p + in.pos;
  m.size = in.n - in.pos;
  in.pos = in.n;
  return m;
}

ChunkIndex parse_chunk_index(In& in) {
  ChunkIndex c;
  c.message_start_time = in.u64("message_start_time");
  c.message_end_time = in.u64("message_end_time");
  c.chunk_start_offset = in.u64("chunk_start_offset");
  c.chunk_length = in.u64("chunk_length");
  c.message_index_offsets = in.map16("message_index_offsets");
  c.message_index_length = in.u64("message_index_length");
  c.compression = in.str("compression");
  c.compressed_size = in.u64("compressed_size");
  c.uncompressed_size = in.u64("uncompressed_size");
  return c;
}

Statistics parse_statistics(In& in) {
  Statistics s;
  s.message_count = in.u64("message_count");
  s.schema_count = in.u16("schema_count");
  s.channel_count = in.u32("channel_count");
  s.attachment_count = in.u32("attachment_count");
  s.metadata_count = in.u32("metadata_count");
  s.chunk_count = in.u32("chunk_count");
  s.message_start_time = in.u64("message_start_time");
  s.message_end_time = in.u64("message_end_time");
  s.channel_message_counts = in.map16("channel_message_counts");
  return s;
}

// Slicing by 8: table k gives the CRC of a byte followed by k zero bytes, so eight bytes are
// folded in with eight lookups instead of one byte per lookup (the chunk CRC and the data
// section CRC each pass over every recorded byte: byte by byte they were most of the recorder's
// time on camera frames).
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;
const CrcTables& crc_tables() {
  static const CrcTables tables = [] {
    CrcTables t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (std::size_t k = 1; k < 8; ++k) {
      for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFF];
    }
    return t;
  }();
  return tables;
}

}  // namespace

const char* opcode_name(uint8_t op) {
  static const char* const names[] = {
      "unknown",          "Header",     "Footer",        "Schema",         "Channel",
      "Message",          "Chunk",      "Message Index", "Chunk Index",    "Attachment",
      "Attachment Index", "Statistics", "Metadata",      "Metadata Index", "Summary Offset",
      "Data End"};
  return op < sizeof(names) / sizeof(names[0]) ? names[op] : "unknown";
}

uint32_t crc32(const void* data, std::size_t size, uint32_t previous) {
  const auto& t = crc_tables();
  uint32_t c = previous ^ 0xFFFFFFFFu;
  const auto* p = static_cast<const uint8_t*>(data);
  auto word = [](const uint8_t* q) {
    return static_cast<uint32_t>(q[0]) | static_cast<uint32_t>(q[1]) << 8 |
           static_cast<uint32_t>(q[2]) << 16 | static_cast<uint32_t>(q[3]) << 24;
  };
  for (; size >= 8; size -= 8, p += 8) {
    const uint32_t lo = c ^ word(p);
    const uint32_t hi = word(p + 4);
    c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
  }
  for (; size > 0; --size, ++p) c = t[0][(c ^ *p) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string Channel::metadata_value(const std::string& key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return v;
  }
  return {};
}

// ---- Writer ----

Writer::Writer(std::string path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw McapError("cannot create " + path_ + ": " + std::strerror(errno));
  std::vector<uint8_t> head(std::begin(kMagic), std::end(kMagic));
  std::vector<uint8_t> body;
  Out o{body};
  o.str(options_.profile);
  o.str(options_.library);
  append_record(head, kHeader, body);
  put(head);
  std::fflush(file_);
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  if (file_) std::fclose(file_);
}

void Writer::append_record(std::vector<uint8_t>& out, uint8_t op,
                           const std::vector<uint8_t>& body) {
  Out o{out};
  o.u8(op);
  o.u64(body.size());
  out.insert(out.end(), body.begin(), body.end());
}

void Writer::put(const std::vector<uint8_t>& bytes) {
  if (!file_) throw McapError(path_ + ": written after close");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw McapError("cannot write " + path_ + " at offset " + std::to_string(offset_) + ": " +
                    std::strerror(errno));
  }
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const std::string& data) {
  if (schemas_.size() >= 0xFFFE) throw McapError(path_ + ": too many schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  std::vector<uint8_t> body, rec;
  Out o{body};
  o.u16(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.str(s.data);
  append_record(rec, kSchema, body);
  put(rec);
  std::fflush(file_);
  schemas_.push_back(std::move(s));
  ++stats_.schema_count;
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding, const Metadata& metadata) {
  if (channels_.size() >= 0xFFFF) throw McapError(path_ + ": too many channels");
  if (schema_id > schemas_.size()) {
    throw McapError(path_ + ": channel " + topic + " names schema " + std::to_string(schema_id) +
                    ", which was not added");
  }
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  std::vector<uint8_t> body, rec;
  Out o{body};
  o.u16(c.id);
  o.u16(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  std::vector<uint8_t> map;
  Out m{map};
  for (const auto& [k, v] : c.metadata) {
    m.str(k);
    m.str(v);
  }
  o.u32(static_cast<uint32_t>(map.size()));
  body.insert(body.end(), map.begin(), map.end());
  append_record(rec, kChannel, body);
  put(rec);
  std::fflush(file_);
  stats_.channel_message_counts[c.id];  // listed even when it gets no message
  channels_.push_back(std::move(c));
  sequences_.push_back(0);
  ++stats_.channel_count;
  return channels_.back().id;
}

void Writer::write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time,
                   const uint8_t* data, std::size_t size) {
  if (channel_id >= channels_.size()) {
    throw McapError(path_ + ": message on channel " + std::to_string(channel_id) +
                    ", which was not added");
  }
  if (chunk_.empty()) {
    chunk_start_ = chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_messages_[channel_id].emplace_back(log_time, chunk_.size());
  Out o{chunk_};
  o.u8(kMessage);
  o.u64(2 + 4 + 8 + 8 + size);
  o.u16(channel_id);
  o.u32(sequences_[channel_id]++);
  o.u64(log_time);
  o.u64(publish_time);
  chunk_.insert(chunk_.end(), data, data + size);

  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time;
  }
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.message_start_time = chunk_start_;
  index.message_end_time = chunk_end_;
  index.chunk_start_offset = offset_;
  index.compressed_size = index.uncompressed_size = chunk_.size();

  std::vector<uint8_t> body;
  Out o{body};
  o.u64(chunk_start_);
  o.u64(chunk_end_);
  o.u64(chunk_.size());
  o.u32(crc32(chunk_.data(), chunk_.size()));
  o.str("");  // compression: none
  o.u64(chunk_.size());
  body.insert(body.end(), chunk_.begin(), chunk_.end());
  std::vector<uint8_t> out;
  append_record(out, kChunk, body);
  index.chunk_length = out.size();

  // The chunk and its message indexes go out in one write.
  for (auto& [channel, entries] : chunk_messages_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    index.message_index_offsets[channel] = offset_ + out.size();
    std::vector<uint8_t> mi;
    Out m{mi};
    m.u16(channel);
    m.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      m.u64(time);
      m.u64(at);
    }
    append_record(out, kMessageIndex, mi);
  }
  index.message_index_length = offset_ + out.size() - index.chunk_start_offset - index.chunk_length;
  put(out);
  if (std::fflush(file_) != 0) {
    throw McapError("cannot write " + path_ + ": " + std::strerror(errno));
  }
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_messages_.clear();
}

void Writer::close() {
  if (!file_) return;
  flush_chunk();
  std::vector<uint8_t> out, body;
  Out{body}.u32(data_crc_);
  append_record(out, kDataEnd, body);
  const uint64_t summary_start = offset_ + out.size();

  std::vector<SummaryOffset> groups;
  auto group = [&](uint8_t op, const std::function<void()>& emit) {
    const uint64_t start = offset_ + out.size();
    emit();
    const uint64_t end = offset_ + out.size();
    if (end > start) groups.push_back({op, start, end - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) {
      std::vector<uint8_t> b;
      Out o{b};
      o.u16(s.id);
      o.str(s.name);
      o.str(s.encoding);
      o.str(s.data);
      append_record(out, kSchema, b);
    }
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) {
      std::vector<uint8_t> b, map;
      Out o{b};
      o.u16(c.id);
      o.u16(c.schema_id);
      o.str(c.topic);
      o.str(c.message_encoding);
      Out m{map};
      for (const auto& [k, v] : c.metadata) {
        m.str(k);
        m.str(v);
      }
      o.u32(static_cast<uint32_t>(map.size()));
      b.insert(b.end(), map.begin(), map.end());
      append_record(out, kChannel, b);
    }
  });
  group(kStatistics, [&] {
    std::vector<uint8_t> b;
    Out o{b};
    o.u64(stats_.message_count);
    o.u16(stats_.schema_count);
    o.u32(stats_.channel_count);
    o.u32(stats_.attachment_count);
    o.u32(stats_.metadata_count);
    o.u32(stats_.chunk_count);
    o.u64(stats_.message_start_time);
    o.u64(stats_.message_end_time);
    o.map16(stats_.channel_message_counts);
    append_record(out, kStatistics, b);
  });
  group(kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      std::vector<uint8_t> b;
      Out o{b};
      o.u64(c.message_start_time);
      o.u64(c.message_end_time);
      o.u64(c.chunk_start_offset);
      o.u64(c.chunk_length);
      o.map16(c.message_index_offsets);
      o.u64(c.message_index_length);
      o.str(c.compression);
      o.u64(c.compressed_size);
      o.u64(c.uncompressed_size);
      append_record(out, kChunkIndex, b);
    }
  });
  const uint64_t summary_offset_start = offset_ + out.size();
  for (const auto& g : groups) {
    std::vector<uint8_t> b;
    Out o{b};
    o.u8(g.group_opcode);
    o.u64(g.group_start);
    o.u64(g.group_length);
    append_record(out, kSummaryOffset, b);
  }
  // The summary CRC covers the summary, the offsets and the footer up to the CRC itself.
  Out o{out};
  o.u8(kFooter);
  o.u64(8 + 8 + 4);
  o.u64(summary_start);
  o.u64(summary_offset_start);
  const std::size_t summary_in_out = static_cast<std::size_t>(summary_start - offset_);
  o.u32(crc32(out.data() + summary_in_out, out.size() - summary_in_out));
  out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
  put(out);
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) throw McapError("cannot write " + path_ + ": " + std::strerror(errno));
}

// ---- Reader ----

Reader::Reader(std::string path, ReaderOptions options)
    : path_(std::move(path)), options_(options) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) throw McapError("cannot open " + path_ + ": " + std::strerror(errno));
  if (fseeko(file_, 0, SEEK_END) != 0) throw McapError("cannot seek in " + path_);
  file_size_ = static_cast<uint64_t>(ftello(file_));
  const auto magic = read_at(0, sizeof(kMagic), "magic");
  if (!std::equal(magic.begin(), magic.end(), std::begin(kMagic))) {
    throw McapError(path_ + ": offset 0: not an MCAP file (no MCAP magic)");
  }
  // The header: the first record.
  const auto head = read_at(8, 9, "Header record");
  if (head[0] != kHeader) {
    throw McapError(path_ + ": offset 8: the first record is a " + opcode_name(head[0]) +
                    " record, not a Header");
  }
  In h{head.data() + 1, 8, where(path_, 8, kHeader)};
  const uint64_t len = h.u64("length");
  const auto body = read_at(17, len, "Header record");
  In hb{body.data(), body.size(), where(path_, 8, kHeader)};
  header_.profile = hb.str("profile");
  header_.library = hb.str("library");
  if (!load_summary()) scan(nullptr);
}

Reader::~Reader() {
  if (file_) std::fclose(file_);
}

std::vector<uint8_t> Reader::read_at(uint64_t offset, uint64_t size, const char* what) {
  if (offset > file_size_ || size > file_size_ - offset) {
    throw McapError(path_ + ": offset " + std::to_string(offset) + ": the " + what + " of " +
                    std::to_string(size) + " bytes runs past the end of the file (" +
                    std::to_string(file_size_) + " bytes)");
  }
  std::vector<uint8_t> out(static_cast<std::size_t>(size));
  if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fread(out.data(), 1, out.size(), file_) != out.size()) {
    throw McapError(path_ + ": offset " + std::to_string(offset) + ": cannot read the " + what);
  }
  return out;
}

// A footer at the end and a summary it points to; false (scan instead) when the file has none.
bool Reader::load_summary() {
  const uint64_t footer_size = 1 + 8 + 20;
  if (file_size_ < 8 + footer_size + 8) return false;
  const uint64_t footer_at = file_size_ - 8 - footer_size;
  const auto tail = read_at(footer_at, footer_size + 8, "Footer record");
  if (!std::equal(tail.end() - 8, tail.end(), std::begin(kMagic)) || tail[0] != kFooter) {
    return false;  // no trailing magic and footer: a file cut short
  }
  In f{tail.data() + 1, footer_size - 1, where(path_, footer_at, kFooter)};
  if (f.u64("length") != 20) f.fail("a Footer record's length is 20");
  const uint64_t summary_start = f.u64("summary_start");
  const uint64_t summary_offset_start = f.u64("summary_offset_start");
  const uint32_t summary_crc = f.u32("summary_crc");
  if (summary_start == 0) return false;
  if (summary_start > footer_at || summary_start < 8) {
    f.fail("summary_start " + std::to_string(summary_start) + " is outside the file");
  }
  if (summary_offset_start != 0 &&
      (summary_offset_start < summary_start || summary_offset_start > footer_at)) {
    f.fail("summary_offset_start " + std::to_string(summary_offset_start) +
           " is outside the summary");
  }
  const auto summary = read_at(summary_start, footer_at - summary_start, "summary");
  if (options_.validate_crcs && summary_crc != 0) {
    uint32_t crc = crc32(summary.data(), summary.size());
    crc = crc32(tail.data(), 1 + 8 + 16, crc);
    if (crc != summary_crc) {
      throw McapError(path_ + ": offset " + std::to_string(footer_at) +
                      ", Footer record: the summary CRC does not match (file corrupt)");
    }
  }
  const uint64_t end = summary_offset_start ? summary_offset_start - summary_start : summary.size();
  std::size_t pos = 0;
  while (pos < end) {
    const uint64_t at = summary_start + pos;
    In r{summary.data() + pos, static_cast<std::size_t>(end - pos),
         path_ + ": offset " + std::to_string(at) + ", summary record"};
    const uint8_t op = r.u8("opcode");
    const uint64_t len = r.u64("length");
    r.need(static_cast<std::size_t>(std::min<uint64_t>(len, SIZE_MAX)), "body");
    In body{summary.data() + pos + 9, static_cast<std::size_t>(len), where(path_, at, op)};
    if (op == kSchema) {
      Schema s = parse_schema(body);
      schemas_[s.id] = s;
    } else if (op == kChannel) {
      Channel c = parse_channel(body);
      channels_[c.id] = c;
    } else if (op == kChunkIndex) {
      chunk_indexes_.push_back(parse_chunk_index(body));
    } else if (op == kStatistics) {
      statistics_ = parse_statistics(body);
    }
    pos += 9 + static_cast<std::size_t>(len);
  }
  for (const auto& [id, c] : channels_) {
    if (c.schema_id != 0 && !schemas_.count(c.schema_id)) {
      throw McapError(path_ + ": summary: channel " + std::to_string(id) + " (" + c.topic +
                      ") names schema " + std::to_string(c.schema_id) + ", which it lacks");
    }
  }
  std::stable_sort(chunk_indexes_.begin(), chunk_indexes_.end(), [](const auto& a, const auto& b) {
    return a.message_start_time < b.message_start_time;
  });
  has_summary_ = true;
  return true;
}

void Reader::parse_chunk(uint64_t offset, const std::vector<uint8_t>& body,
                         const std::function<bool(const Message&)>* f, bool* go_on) {
  In c{body.data(), body.size(), where(path_, offset, kChunk)};
  c.u64("message_start_time");
  c.u64("message_end_time");
  const uint64_t uncompressed_size = c.u64("uncompressed_size");
  const uint32_t crc = c.u32("uncompressed_crc");
  const std::string compression = c.str("compression");
  const uint64_t size = c.u64("records length");
  if (!compression.empty()) c.fail("compression '" + compression + "' is not supported");
  c.need(static_cast<std::size_t>(std::min<uint64_t>(size, SIZE_MAX)), "records");
  if (size != uncompressed_size) c.fail("uncompressed_size differs from the records' length");
  const uint8_t* records = body.data() + c.pos;
  if (options_.validate_crcs && crc != 0 && crc32(records, size) != crc) {
    c.fail("the chunk CRC does not match its records (file corrupt)");
  }
  std::vector<Message> messages;
  std::size_t pos = 0;
  while (pos < size) {
    In r{records + pos, static_cast<std::size_t>(size - pos),
         where(path_, offset, kChunk) + ", record at byte " + std::to_string(pos)};
    const uint8_t op = r.u8("opcode");
    const uint64_t len = r.u64("length");
    r.need(static_cast<std::size_t>(std::min<uint64_t>(len, SIZE_MAX)), "body");
    In b{records + pos + 9, static_cast<std::size_t>(len),
         where(path_, offset, kChunk) + ", " + opcode_name(op) + " record at byte " +
             std::to_string(pos)};
    if (op == kSchema) {
      Schema s = parse_schema(b);
      schemas_[s.id] = s;
    } else if (op == kChannel) {
      Channel ch = parse_channel(b);
      channels_[ch.id] = ch;
    } else if (op == kMessage) {
      Message m = parse_message(b);
      if (!channels_.count(m.channel_id)) {
        b.fail("a message on channel " + std::to_string(m.channel_id) +
               ", which no Channel record before it defines");
      }
      if (f) messages.push_back(m);
    }
    pos += 9 + static_cast<std::size_t>(len);
  }
  if (!f) return;
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
  for (const auto& m : messages) {
    if (!(*go_on = (*f)(m))) return;
  }
}

void Reader::scan(const std::function<bool(const Message&)>* f) {
  uint64_t at = 8;
  bool go_on = true;
  truncation_.clear();
  while (at < file_size_ && go_on) {
    if (file_size_ - at < 9) {
      truncation_ = "offset " + std::to_string(at) +
                    ": the file ends inside a record's opcode "
                    "and length";
      break;
    }
    const auto head = read_at(at, 9, "record");
    In h{head.data() + 1, 8, where(path_, at, head[0])};
    const uint64_t len = h.u64("length");
    if (len > file_size_ - at - 9) {
      truncation_ = "offset " + std::to_string(at) + ": a " + opcode_name(head[0]) + " record of " +
                    std::to_string(len) +
                    " bytes is cut short by the end of the "
                    "file (" +
                    std::to_string(file_size_) + " bytes)";
      break;
    }
    const uint8_t op = head[0];
    if (op == kFooter) break;
    if (op == kDataEnd && !f) break;  // the summary after it repeats what the scan found
    if (op == kSchema || op == kChannel || op == kChunk || op == kMessage) {
      const auto body = read_at(at + 9, len, opcode_name(op));
      In b{body.data(), body.size(), where(path_, at, op)};
      if (op == kSchema) {
        Schema s = parse_schema(b);
        schemas_[s.id] = s;
      } else if (op == kChannel) {
        Channel c = parse_channel(b);
        channels_[c.id] = c;
      } else if (op == kChunk) {
        parse_chunk(at, body, f, &go_on);
      } else if (f) {
        Message m = parse_message(b);
        if (!channels_.count(m.channel_id)) {
          b.fail("a message on channel " + std::to_string(m.channel_id) +
                 ", which no Channel record before it defines");
        }
        go_on = (*f)(m);
      }
    }
    at += 9 + len;
  }
}

void Reader::read_messages(const std::function<bool(const Message&)>& f) {
  // A summary without chunk indexes (a writer that does not chunk) says nothing of where the
  // messages are: scan for them.
  if (!has_summary_ || chunk_indexes_.empty()) {
    scan(&f);
    return;
  }
  bool go_on = true;
  for (const auto& c : chunk_indexes_) {
    if (c.chunk_length < 9) {
      throw McapError(path_ + ": summary: the chunk index at offset " +
                      std::to_string(c.chunk_start_offset) + " gives a length under 9 bytes");
    }
    const auto head = read_at(c.chunk_start_offset, 9, "Chunk record");
    if (head[0] != kChunk) {
      throw McapError(path_ + ": offset " + std::to_string(c.chunk_start_offset) +
                      ": a chunk index points at a " + opcode_name(head[0]) + " record");
    }
    const auto body = read_at(c.chunk_start_offset + 9, c.chunk_length - 9, "Chunk record");
    parse_chunk(c.chunk_start_offset, body, &f, &go_on);
    if (!go_on) return;
  }
}

}  // namespace lookout::mcap
