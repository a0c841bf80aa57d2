#include "swarm/export/mcap_writer.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

namespace swarm::exporter::mcap {
namespace {

// The 256 CRCs of one byte, for the table-driven CRC-32.
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

std::uint32_t checked_u32(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw McapError(std::string(what) + " longer than 4 GiB");
  return static_cast<std::uint32_t>(n);
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = kCrcTable[(crc ^ p[i]) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

void Buffer::string(std::string_view v) {
  u32(checked_u32(v.size(), "a string or byte array"));
  raw(v);
}

void Buffer::bytes64(std::string_view v) {
  u64(v.size());
  raw(v);
}

void Buffer::string_map(const std::map<std::string, std::string>& m) {
  Buffer entries;
  for (const auto& [k, v] : m) {
    entries.string(k);
    entries.string(v);
  }
  string(entries.str());  // uint32 byte length + the entries
}

void Buffer::u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(checked_u32(m.size() * 10, "a map"));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

void Buffer::record(Opcode op, const Buffer& content) {
  u8(static_cast<std::uint8_t>(op));
  u64(content.size());
  raw(content.str());
}

Writer::Writer(std::ostream& out, Options opts) : out_(out), opts_(std::move(opts)) {
  if (opts_.chunk_size == 0) opts_.chunk_size = 1;
  Buffer b;
  b.raw(std::string_view(reinterpret_cast<const char*>(kMagic.data()), kMagic.size()));
  Buffer header;
  header.string(opts_.profile);
  header.string(opts_.library);
  b.record(Opcode::Header, header);
  emit(b);
}

void Writer::check_open() const {
  if (finished_) throw McapError("MCAP writer: written to after finish()");
}

void Writer::emit(const Buffer& b) {
  out_.write(b.str().data(), static_cast<std::streamsize>(b.size()));
  offset_ += b.size();
  crc_ = crc32(b.str().data(), b.size(), crc_);
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  check_open();
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw McapError("MCAP writer: more than 65,535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  Buffer content;
  content.u16(id);
  content.string(name);
  content.string(encoding);
  content.bytes32(data);
  Buffer rec;
  rec.record(Opcode::Schema, content);
  emit(rec);
  schemas_.push_back(std::move(rec));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  check_open();
  if (schema_id > schemas_.size())
    throw McapError("MCAP writer: channel " + topic + " names unknown schema " + std::to_string(schema_id));
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw McapError("MCAP writer: more than 65,535 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  Buffer content;
  content.u16(id);
  content.u16(schema_id);
  content.string(topic);
  content.string(message_encoding);
  content.string_map(metadata);
  Buffer rec;
  rec.record(Opcode::Channel, content);
  emit(rec);
  channels_.push_back(std::move(rec));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.channel_message_counts[id] = 0;
  return id;
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  check_open();
  Buffer content;
  content.string(name);
  content.string_map(metadata);
  Buffer rec;
  rec.record(Opcode::Metadata, content);
  metadata_indexes_.push_back({offset_, rec.size(), name});
  emit(rec);
  ++stats_.metadata_count;
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                           std::uint64_t publish_time, std::string_view data) {
  check_open();
  if (channel_id == 0 || channel_id > channels_.size())
    throw McapError("MCAP writer: message on unknown channel " + std::to_string(channel_id));
  if (chunk_index_.empty()) {
    chunk_start_ = chunk_end_ = log_time;
  } else {
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
  }
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Buffer content;
  content.u16(channel_id);
  content.u32(sequence);
  content.u64(log_time);
  content.u64(publish_time);
  content.raw(data);
  chunk_.record(Opcode::Message, content);

  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= opts_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_index_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = offset_;
  ci.size = chunk_.size();
  Buffer content;
  content.u64(chunk_start_);
  content.u64(chunk_end_);
  content.u64(chunk_.size());                              // uncompressed_size
  content.u32(crc32(chunk_.str().data(), chunk_.size()));  // uncompressed_crc
  content.string("");                                      // compression: none
  content.bytes64(chunk_.str());                           // records
  Buffer rec;
  rec.record(Opcode::Chunk, content);
  ci.length = rec.size();
  emit(rec);
  // One Message Index per channel of the chunk, right after it (in channel order).
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Buffer mi;
    mi.u16(channel);
    mi.u32(checked_u32(entries.size() * 16, "a message index"));
    for (const auto& [time, off] : entries) {
      mi.u64(time);
      mi.u64(off);
    }
    Buffer r;
    r.record(Opcode::MessageIndex, mi);
    ci.message_index_offsets[channel] = offset_;
    emit(r);
  }
  ci.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::finish() {
  check_open();
  flush_chunk();
  // Data End: the CRC of every byte before it.
  {
    Buffer content;
    content.u32(crc_);
    Buffer rec;
    rec.record(Opcode::DataEnd, content);
    emit(rec);
  }
  // Summary: records grouped by opcode; Channels before Statistics (the specification requires
  // them there when channel_message_counts is not empty).
  const std::uint64_t summary_start = offset_;
  crc_ = 0;
  std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;  // opcode, start, length
  const auto group = [&](Opcode op, const std::vector<Buffer>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) emit(r);
    groups.emplace_back(op, start, offset_ - start);
  };
  group(Opcode::Schema, schemas_);
  group(Opcode::Channel, channels_);
  {
    Buffer s;
    s.u64(stats_.message_count);
    s.u16(stats_.schema_count);
    s.u32(stats_.channel_count);
    s.u32(0);  // attachment_count
    s.u32(stats_.metadata_count);
    s.u32(stats_.chunk_count);
    s.u64(stats_.message_start_time);
    s.u64(stats_.message_end_time);
    s.u16_u64_map(stats_.channel_message_counts);
    Buffer rec;
    rec.record(Opcode::Statistics, s);
    group(Opcode::Statistics, {rec});
  }
  {
    std::vector<Buffer> recs;
    for (const auto& ci : chunk_indexes_) {
      Buffer c;
      c.u64(ci.start_time);
      c.u64(ci.end_time);
      c.u64(ci.offset);
      c.u64(ci.length);
      c.u16_u64_map(ci.message_index_offsets);
      c.u64(ci.message_index_length);
      c.string("");    // compression
      c.u64(ci.size);  // compressed_size (= uncompressed: no compression)
      c.u64(ci.size);  // uncompressed_size
      Buffer rec;
      rec.record(Opcode::ChunkIndex, c);
      recs.push_back(std::move(rec));
    }
    group(Opcode::ChunkIndex, recs);
  }
  {
    std::vector<Buffer> recs;
    for (const auto& mi : metadata_indexes_) {
      Buffer c;
      c.u64(mi.offset);
      c.u64(mi.length);
      c.string(mi.name);
      Buffer rec;
      rec.record(Opcode::MetadataIndex, c);
      recs.push_back(std::move(rec));
    }
    group(Opcode::MetadataIndex, recs);
  }
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, start, length] : groups) {
    Buffer c;
    c.u8(static_cast<std::uint8_t>(op));
    c.u64(start);
    c.u64(length);
    Buffer rec;
    rec.record(Opcode::SummaryOffset, c);
    emit(rec);
  }
  // Footer: its summary_crc covers the summary, the summary offsets and the footer up to itself.
  Buffer footer;
  footer.u8(static_cast<std::uint8_t>(Opcode::Footer));
  footer.u64(8 + 8 + 4);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  const std::uint32_t summary_crc = crc32(footer.str().data(), footer.size(), crc_);
  footer.u32(summary_crc);
  footer.raw(std::string_view(reinterpret_cast<const char*>(kMagic.data()), kMagic.size()));
  emit(footer);
  out_.flush();
  finished_ = true;
  if (!out_) throw McapError("MCAP writer: the output stream failed");
}

}  // namespace swarm::exporter::mcap
