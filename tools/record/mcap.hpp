// MCAP files (https://mcap.dev/spec), the subset Lookout writes and reads: the record layouts,
// a chunked and indexed writer, and a reader for `lookout play` and the tests. Pure C++: no DDS.
//
// Layout written: magic, Header, then in the data section Schema and Channel records (outside
// chunks, written as they are added) and Chunks (compression none, CRC on) each followed by its
// Message Index records; at close DataEnd, the summary (Schemas, Channels, Statistics, Chunk
// Indexes), Summary Offsets, Footer, magic. Every record reaches the file whole and is flushed,
// so a writer killed at any point leaves a file readable up to its last chunk.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lookout::mcap {

// What is wrong and where: "FILE: offset N, Chunk record: ...".
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
const char* opcode_name(uint8_t op);

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// CRC-32 (IEEE, zlib's); pass the previous value to continue over more bytes.
uint32_t crc32(const void* data, std::size_t size, uint32_t previous = 0);

struct Header {
  std::string profile;
  std::string library;
};
struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};
using Metadata = std::vector<std::pair<std::string, std::string>>;
struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  Metadata metadata;
  std::string metadata_value(const std::string& key) const;
};
struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  const uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
};
struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};
struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};
struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "lookout";
  // A chunk is written once its records reach this size (a single larger message makes a chunk
  // of its own).
  std::size_t chunk_size = 4 << 20;
};

class Writer {
 public:
  // Creates (truncates) the file and writes magic and Header. Throws McapError.
  Writer(std::string path, WriterOptions options = {});
  ~Writer();  // closes, logging (never throwing) a failure
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding, const Metadata& metadata);
  // Appends a message to the open chunk (the channel's next sequence number); writes the chunk
  // when it is full.
  void write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data,
             std::size_t size);
  // Writes the open chunk, if any, with its message indexes, and flushes the file.
  void flush_chunk();
  bool chunk_open() const { return !chunk_.empty(); }
  // The file's size once the open chunk is written.
  uint64_t size() const { return offset_ + chunk_.size(); }
  const Statistics& statistics() const { return stats_; }
  // Writes the open chunk, DataEnd, the summary and the footer. Idempotent.
  void close();

 private:
  void put(const std::vector<uint8_t>& bytes);  // to the file, into the data CRC
  void append_record(std::vector<uint8_t>& out, uint8_t op, const std::vector<uint8_t>& body);

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<uint32_t> sequences_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;
  // The open chunk: its records, and per channel (log time, offset in the records).
  std::vector<uint8_t> chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_messages_;
};

struct ReaderOptions {
  bool validate_crcs = true;
};

// Reads a file written by any MCAP writer with uncompressed chunks. With a valid footer and
// summary it takes schemas, channels and chunk indexes from the summary; without (a recorder
// killed mid-way) it scans the records from the start, and a record cut short at the end of the
// file ends the file there (truncation() says where). Anything malformed is a McapError naming
// the file, offset and record.
class Reader {
 public:
  explicit Reader(std::string path, ReaderOptions options = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const Header& header() const { return header_; }
  bool has_summary() const { return has_summary_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const std::optional<Statistics>& statistics() const { return statistics_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  // Empty, or where a truncated file ends ("offset N: a Chunk record of M bytes is cut short").
  const std::string& truncation() const { return truncation_; }

  // Every message in log-time order (by chunk, then within a chunk) until f returns false.
  void read_messages(const std::function<bool(const Message&)>& f);

 private:
  std::vector<uint8_t> read_at(uint64_t offset, uint64_t size, const char* what);
  bool load_summary();
  void scan(const std::function<bool(const Message&)>* f);
  void parse_chunk(uint64_t offset, const std::vector<uint8_t>& body,
                   const std::function<bool(const Message&)>* f, bool* go_on);

  std::string path_;
  ReaderOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t file_size_ = 0;
  Header header_;
  bool has_summary_ = false;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::string truncation_;
};

}  // namespace lookout::mcap
