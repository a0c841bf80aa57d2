// The MCAP writer, read back by a small reader of the specification's records written here (the
// official reader reads whole runs' files in export_roundtrip, tests/export/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/export/mcap_writer.hpp"

using namespace swarm::exporter::mcap;

namespace {

// Little-endian reads at an offset of a byte string.
struct Bytes {
  const std::string& b;
  std::uint64_t u(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
    return v;
  }
  std::string str(std::size_t at) const { return b.substr(at + 4, u(at, 4)); }  // a String
};

struct Record {
  std::uint8_t op = 0;
  std::size_t offset = 0;    // of the opcode
  std::size_t content = 0;   // of the content
  std::uint64_t length = 0;  // of the content
  std::size_t end() const { return content + length; }
};

// The records from `at` to `end` (e.g. a file's between its magics, or a chunk's records).
std::vector<Record> records(const std::string& b, std::size_t at, std::size_t end) {
  std::vector<Record> out;
  const Bytes r{b};
  while (at < end) {
    Record rec{static_cast<std::uint8_t>(b.at(at)), at, at + 9, r.u(at + 1, 8)};
    out.push_back(rec);
    at = rec.end();
  }
  EXPECT_EQ(at, end) << "records overrun their section";
  return out;
}

std::string magic() { return std::string(reinterpret_cast<const char*>(kMagic.data()), kMagic.size()); }

// A file of 5 messages on 2 channels in chunks of at most ~2 messages, one metadata record.
std::string sample_file(Statistics* stats = nullptr) {
  std::ostringstream out;
  Writer w(out, {"", "swarm-test", 100});
  const auto s = w.add_schema("swarm_msgs/msg/Pose", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(s, "/swarm/agent_0/pose", "json", {{"agent_id", "0"}});
  const auto c = w.add_channel(s, "/swarm/agent_1/pose", "json");
  w.add_metadata("swarm.run", {{"seed", "7"}, {"scenario_name", "bowl"}});
  w.write_message(a, 1, 1000, 10, R"({"x":1.5})");
  w.write_message(c, 1, 900, 10, R"({"x":2.5})");
  w.write_message(a, 2, 2000, 20, R"({"x":3.5,"note":"a longer message, so that the chunk fills"})");
  w.write_message(a, 3, 3000, 30, R"({"x":4.5})");
  w.write_message(c, 2, 3500, 30, R"({"x":5.5})");
  w.finish();
  if (stats) *stats = w.statistics();
  EXPECT_EQ(w.bytes_written(), out.str().size());
  return out.str();
}

}  // namespace

TEST(McapCrc32, MatchesTheStandardCheckValueAndCanBeFedInPieces) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32(""), 0U);
  EXPECT_EQ(crc32(std::string_view("56789"), crc32("1234")), 0xCBF43926U);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339U);
}

TEST(McapWriter, FileBeginsWithMagicAndHeaderAndEndsWithFooterAndMagic) {
  const std::string f = sample_file();
  ASSERT_GT(f.size(), 16U + 9U + 20U);
  EXPECT_EQ(f.substr(0, 8), magic());
  EXPECT_EQ(f.substr(f.size() - 8), magic());
  const Bytes r{f};
  EXPECT_EQ(f[8], 0x01);               // Header
  EXPECT_EQ(r.str(17), "");            // profile
  EXPECT_EQ(r.str(21), "swarm-test");  // library
  const std::size_t footer = f.size() - 8 - 29;
  EXPECT_EQ(f[footer], 0x02);
  EXPECT_EQ(r.u(footer + 1, 8), 20U);
}

TEST(McapWriter, DataSectionHasChunksEachFollowedByMessageIndexesThenDataEndWithTheCrcOfAllBytesBefore) {
  Statistics st;
  const std::string f = sample_file(&st);
  const Bytes r{f};
  const auto recs = records(f, 8, f.size() - 8);
  // Header, Schema, 2 Channels, Metadata, then chunks and their indexes, Data End, summary...
  ASSERT_GE(recs.size(), 6U);
  EXPECT_EQ(recs[1].op, 0x03);
  EXPECT_EQ(recs[2].op, 0x04);
  EXPECT_EQ(recs[3].op, 0x04);
  EXPECT_EQ(recs[4].op, 0x0C);
  std::size_t i = 5, chunks = 0, messages = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel;
  while (recs[i].op == 0x06) {
    const Record& ch = recs[i];
    const std::uint64_t start = r.u(ch.content, 8), end = r.u(ch.content + 8, 8);
    const std::uint64_t size = r.u(ch.content + 16, 8);
    const std::uint32_t crc = static_cast<std::uint32_t>(r.u(ch.content + 24, 4));
    EXPECT_EQ(r.str(ch.content + 28), "");  // no compression
    const std::size_t rec_at = ch.content + 32 + 8;
    ASSERT_EQ(r.u(ch.content + 32, 8), size);
    EXPECT_EQ(crc, crc32(f.data() + rec_at, size)) << "chunk uncompressed_crc";
    // Its messages, and one Message Index per channel right after it that points at them.
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> expect;
    for (const auto& m : records(f, rec_at, rec_at + size)) {
      ASSERT_EQ(m.op, 0x05);
      const auto channel = static_cast<std::uint16_t>(r.u(m.content, 2));
      const std::uint64_t log_time = r.u(m.content + 6, 8);
      EXPECT_GE(log_time, start);
      EXPECT_LE(log_time, end);
      expect[channel].emplace_back(log_time, m.offset - rec_at);
      ++per_channel[channel];
      ++messages;
    }
    ++i;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> got;
    while (recs[i].op == 0x07) {
      const auto channel = static_cast<std::uint16_t>(r.u(recs[i].content, 2));
      const std::uint64_t n = r.u(recs[i].content + 2, 4) / 16;
      for (std::uint64_t k = 0; k < n; ++k)
        got[channel].emplace_back(r.u(recs[i].content + 6 + 16 * k, 8), r.u(recs[i].content + 14 + 16 * k, 8));
      ++i;
    }
    EXPECT_EQ(got, expect) << "message index of chunk " << chunks;
    ++chunks;
  }
  EXPECT_GE(chunks, 2U) << "a 100-byte chunk size splits 5 messages";
  EXPECT_EQ(chunks, st.chunk_count);
  EXPECT_EQ(messages, 5U);
  EXPECT_EQ(per_channel, (std::map<std::uint16_t, std::uint64_t>{{1, 3}, {2, 2}}));
  ASSERT_EQ(recs[i].op, 0x0F) << "Data End closes the data section";
  EXPECT_EQ(recs[i].length, 4U);
  EXPECT_EQ(r.u(recs[i].content, 4), crc32(f.data(), recs[i].offset));
}

TEST(McapWriter, SummaryHasSchemasChannelsStatisticsAndIndexesThatPointAtTheirRecords) {
  Statistics st;
  const std::string f = sample_file(&st);
  const Bytes r{f};
  const std::size_t footer = f.size() - 8 - 29;
  const std::uint64_t summary_start = r.u(footer + 9, 8), offsets_start = r.u(footer + 17, 8);
  ASSERT_GT(summary_start, 0U);
  ASSERT_GT(offsets_start, summary_start);
  EXPECT_EQ(r.u(footer + 25, 4), crc32(f.data() + summary_start, footer + 25 - summary_start)) << "summary_crc";
  EXPECT_EQ(f[summary_start - 13], 0x0F) << "the summary follows Data End";

  const auto summary = records(f, summary_start, offsets_start);
  std::vector<std::uint8_t> ops;
  for (const auto& s : summary) ops.push_back(s.op);
  std::vector<std::uint8_t> expect_ops = {0x03, 0x04, 0x04, 0x0B};
  expect_ops.insert(expect_ops.end(), st.chunk_count, 0x08);
  expect_ops.push_back(0x0D);
  EXPECT_EQ(ops, expect_ops);
  // Schema and channel copies equal the data section's records byte for byte.
  const auto data = records(f, 8, summary_start);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(f.substr(summary[k].offset, summary[k].end() - summary[k].offset),
              f.substr(data[k + 1].offset, data[k + 1].end() - data[k + 1].offset));

  const Record& stats = summary[3];
  EXPECT_EQ(r.u(stats.content, 8), 5U);       // message_count
  EXPECT_EQ(r.u(stats.content + 8, 2), 1U);   // schema_count
  EXPECT_EQ(r.u(stats.content + 10, 4), 2U);  // channel_count
  EXPECT_EQ(r.u(stats.content + 14, 4), 0U);  // attachment_count
  EXPECT_EQ(r.u(stats.content + 18, 4), 1U);  // metadata_count
  EXPECT_EQ(r.u(stats.content + 22, 4), st.chunk_count);
  EXPECT_EQ(r.u(stats.content + 26, 8), 900U);   // earliest log_time
  EXPECT_EQ(r.u(stats.content + 34, 8), 3500U);  // latest
  ASSERT_EQ(r.u(stats.content + 42, 4), 20U);
  EXPECT_EQ(r.u(stats.content + 46, 2), 1U);
  EXPECT_EQ(r.u(stats.content + 48, 8), 3U);
  EXPECT_EQ(r.u(stats.content + 56, 2), 2U);
  EXPECT_EQ(r.u(stats.content + 58, 8), 2U);

  for (std::size_t k = 4; k < 4 + st.chunk_count; ++k) {
    const Record& ci = summary[k];
    const std::uint64_t chunk_at = r.u(ci.content + 16, 8), chunk_len = r.u(ci.content + 24, 8);
    ASSERT_EQ(f[chunk_at], 0x06) << "chunk_start_offset";
    EXPECT_EQ(9 + r.u(chunk_at + 1, 8), chunk_len) << "chunk_length includes opcode and length";
    EXPECT_EQ(r.u(ci.content, 8), r.u(chunk_at + 9, 8));  // message_start_time as the chunk's
    const std::uint64_t map_len = r.u(ci.content + 32, 4);
    std::uint64_t index_bytes = 0;
    for (std::uint64_t e = 0; e < map_len / 10; ++e) {
      const std::uint64_t at = r.u(ci.content + 36 + 10 * e + 2, 8);
      EXPECT_EQ(f[at], 0x07);
      EXPECT_EQ(r.u(at + 9, 2), r.u(ci.content + 36 + 10 * e, 2)) << "the index is of its channel";
      index_bytes += 9 + r.u(at + 1, 8);
    }
    const std::size_t after = ci.content + 36 + map_len;
    EXPECT_EQ(r.u(after, 8), index_bytes) << "message_index_length";
    EXPECT_EQ(r.u(after + 12, 8), r.u(after + 20, 8)) << "compressed = uncompressed size";
  }
  const Record& mi = summary.back();
  const std::uint64_t meta_at = r.u(mi.content, 8);
  EXPECT_EQ(f[meta_at], 0x0C);
  EXPECT_EQ(r.u(mi.content + 8, 8), 9 + r.u(meta_at + 1, 8));
  EXPECT_EQ(r.str(mi.content + 16), "swarm.run");

  // One Summary Offset per group, covering it exactly.
  const auto offsets = records(f, offsets_start, footer);
  std::vector<std::uint8_t> groups;
  for (const auto& o : offsets) {
    ASSERT_EQ(o.op, 0x0E);
    const auto op = static_cast<std::uint8_t>(f[o.content]);
    groups.push_back(op);
    const std::uint64_t start = r.u(o.content + 1, 8), len = r.u(o.content + 9, 8);
    for (const auto& rec : records(f, start, start + len)) EXPECT_EQ(rec.op, op);
  }
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{0x03, 0x04, 0x0B, 0x08, 0x0D}));
}

TEST(McapWriter, MessageRecordCarriesChannelSequenceTimesAndDataAsGiven) {
  std::ostringstream out;
  Writer w(out, {});
  const auto ch = w.add_channel(0, "/t", "json");
  w.write_message(ch, 42, 1'700'000'000'123'456'789ULL, 5'000'000'000ULL, "{}");
  w.finish();
  const std::string f = out.str();
  const Bytes r{f};
  for (const auto& rec : records(f, 8, f.size() - 8)) {
    if (rec.op != 0x06) continue;
    const std::size_t m = rec.content + 40;
    ASSERT_EQ(f[m], 0x05);
    EXPECT_EQ(r.u(m + 1, 8), 2U + 4 + 8 + 8 + 2);
    EXPECT_EQ(r.u(m + 9, 2), ch);
    EXPECT_EQ(r.u(m + 11, 4), 42U);
    EXPECT_EQ(r.u(m + 15, 8), 1'700'000'000'123'456'789ULL);
    EXPECT_EQ(r.u(m + 23, 8), 5'000'000'000ULL);
    EXPECT_EQ(f.substr(m + 31, 2), "{}");
    return;
  }
  FAIL() << "no chunk";
}

TEST(McapWriter, AFileWithoutMessagesHasNoChunkAndAStatisticsRecordOfZeros) {
  std::ostringstream out;
  Writer w(out, {});
  w.finish();
  const std::string f = out.str();
  std::vector<std::uint8_t> ops;
  for (const auto& rec : records(f, 8, f.size() - 8)) ops.push_back(rec.op);
  EXPECT_EQ(ops, (std::vector<std::uint8_t>{0x01, 0x0F, 0x0B, 0x0E, 0x02}));
}

TEST(McapWriter, RefusesAnUnknownChannelOrSchemaAndAnyWriteAfterFinish) {
  std::ostringstream out;
  Writer w(out, {});
  EXPECT_THROW(w.write_message(1, 0, 0, 0, "{}"), McapError);
  EXPECT_THROW(w.add_channel(3, "/t", "json"), McapError);
  const auto ch = w.add_channel(0, "/t", "json");
  w.finish();
  EXPECT_THROW(w.write_message(ch, 0, 0, 0, "{}"), McapError);
  EXPECT_THROW(w.finish(), McapError);
}

TEST(McapWriter, ReportsAFailedStream) {
  std::ostringstream out;
  Writer w(out, {});
  out.setstate(std::ios::badbit);
  EXPECT_THROW(w.finish(), McapError);
}
