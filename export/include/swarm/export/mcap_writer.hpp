#pragma once
// A writer of MCAP files (https://mcap.dev/spec, major version 0), written from the public
// specification: magic, Header, Schema and Channel records in the data section, Message records in
// uncompressed Chunks each followed by its Message Index records, Metadata records, Data End, and a
// Summary section (Schema and Channel copies, Statistics, Chunk Index and Metadata Index records)
// with its Summary Offset records, the Footer and the trailing magic. Every CRC the format has is
// written (chunk uncompressed_crc, data_section_crc, summary_crc).
//
// Pure: it writes bytes to a std::ostream and keeps the file offset itself, so the stream need not
// seek; no clock reads (every timestamp comes from the caller).
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarm::exporter::mcap {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The opcodes of the specification's records.
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// The 8 bytes an MCAP file begins and ends with: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, the one of zlib and of MCAP). `crc` is the
// value of the bytes before (0 for none), so a long input can be fed in pieces.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);
inline std::uint32_t crc32(std::string_view s, std::uint32_t crc = 0) { return crc32(s.data(), s.size(), crc); }

// Little-endian serialisation of the specification's types into a byte buffer.
class Buffer {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(std::string_view v) { bytes_.append(v.data(), v.size()); }
  void string(std::string_view v);                                    // uint32 byte length + UTF-8 bytes
  void bytes32(std::string_view v) { string(v); }                     // uint32 length-prefixed Bytes
  void bytes64(std::string_view v);                                   // uint64 length-prefixed Bytes
  void string_map(const std::map<std::string, std::string>& m);       // Map<string, string>
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m);  // Map<uint16, uint64>
  // One record: opcode, uint64 content length, content.
  void record(Opcode op, const Buffer& content);
  const std::string& str() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }
  void clear() { bytes_.clear(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  std::string bytes_;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;                           // earliest log_time (0 without messages)
  std::uint64_t message_end_time = 0;                             // latest log_time
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;  // every channel, 0 included
};

class Writer {
 public:
  struct Options {
    std::string profile;            // the Header's profile ("" for none of the well-known ones)
    std::string library = "swarm";  // the Header's library (name and version of the writer)
    // A chunk is closed once its records reach this many bytes (the last one may be smaller).
    std::size_t chunk_size = 1 << 20;
  };

  // Writes the magic and the Header.
  Writer(std::ostream& out, Options opts);
  ~Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // A Schema record (into the data section, copied into the summary); returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  // A Channel record (schema_id 0: no schema); returns its id (1, 2, ...). Throws McapError when
  // the schema is unknown or the 65,535 ids are used up.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // A Metadata record (into the data section, indexed in the summary).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  // A Message record in the current chunk. Throws McapError on an unknown channel.
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::string_view data);
  // Closes the last chunk and writes Data End, the summary, the summary offsets, the Footer and
  // the magic. Throws McapError if the stream failed at any point. No call may follow.
  void finish();

  const Statistics& statistics() const { return stats_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0, size = 0;
  };
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };
  void emit(const Buffer& b);  // to the stream; advances offset_ and the running CRC
  void flush_chunk();
  void check_open() const;

  std::ostream& out_;
  Options opts_;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  // of the data section until Data End, then of the summary
  bool finished_ = false;
  Statistics stats_;
  std::vector<Buffer> schemas_, channels_;  // their records, for the summary
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  // The open chunk: its records, times and per-channel (log_time, offset in the records).
  Buffer chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
};

}  // namespace swarm::exporter::mcap
