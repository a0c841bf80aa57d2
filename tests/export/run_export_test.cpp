// swarm export over a run database written here with RunDatabase (the exporters' only input).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/export/csv.hpp"
#include "swarm/export/mcap_writer.hpp"
#include "swarm/export/run_export.hpp"
#include "swarm/recorder/run_database.hpp"

namespace fs = std::filesystem;
using namespace swarm;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("swarm-export-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

const std::string kDetail = R"({"fault":"kill","target":"agent-1","note":"a, \"quoted\"\nline"})";

// A small run: 2 agents x 3 steps of poses, readings and measurements, a clock, one estimate,
// one event whose detail has commas, quotes and a line break.
void make_run(const fs::path& dir) {
  recorder::RunDatabase db((dir / "run.db").string(), recorder::RunDatabase::Mode::Create);
  recorder::RunInfo info;
  info.scenario_name = "bowl";
  info.scenario_text = "name: bowl\nseed: 7\n";
  info.seed = 7;
  db.begin_run(info);
  double wall = 1'700'000'000.0;
  for (msg::Step s = 1; s <= 3; ++s) {
    msg::Clock c;
    c.step = s;
    c.time_s = 0.1 * static_cast<double>(s);
    c.dt = 0.1;
    db.add(c, wall += 0.01);
    for (msg::AgentId a = 0; a < 2; ++a) {
      msg::Pose p;
      p.agent_id = a;
      p.step = s;
      p.time_s = c.time_s;
      p.position = Vec3(1.0 + a, 2.0, 0.0);
      db.add(p, wall += 0.001);
      msg::Reading r;
      r.agent_id = a;
      r.step = s;
      r.value = 0.1 + static_cast<double>(s);
      r.taken_time_s = c.time_s;
      db.add(r, wall += 0.001);
      msg::Measurement m;
      m.agent_id = a;
      m.step = s;
      m.value = 3.0;
      db.add(m, wall += 0.001);
    }
  }
  msg::GroupEstimate e;
  e.group_id = 5;
  e.step = 2;
  e.state = {1.0, 2.0};
  e.covariance = {1.0, 0.0, 0.0, 1.0};
  db.add(e, wall += 0.001);
  msg::Event ev;
  ev.step = 3;
  ev.time_s = wall;  // events carry the sender's wall clock
  ev.component = "launcher";
  ev.kind = "fault_injected";
  ev.detail = kDetail;
  db.add(ev, wall += 0.001);
  db.end_run(wall + 1.0, "converged");
}

// RFC 4180 records (quoted fields may hold commas, quotes and line breaks).
std::vector<std::vector<std::string>> parse_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (quoted) {
      if (c == '"' && i + 1 < t.size() && t[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

}  // namespace

TEST(CsvField, QuotesOnlyFieldsThatNeedItAndDoublesTheirQuotes) {
  EXPECT_EQ(exporter::csv::field("plain"), "plain");
  EXPECT_EQ(exporter::csv::field(""), "");
  EXPECT_EQ(exporter::csv::field("a,b"), "\"a,b\"");
  EXPECT_EQ(exporter::csv::field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(exporter::csv::field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(exporter::csv::field(" padded"), "\" padded\"");
}

TEST(CsvNumber, IsTheShortestTextThatReadsBackExactly) {
  EXPECT_EQ(exporter::csv::number(0.1), "0.1");
  EXPECT_EQ(exporter::csv::number(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(std::stod(exporter::csv::number(1'700'000'000.123456)), 1'700'000'000.123456);
  EXPECT_EQ(exporter::csv::number(std::int64_t{-42}), "-42");
}

TEST(ExportMcap, HasOneChannelPerAgentForPerAgentTopicsAndOnePerOtherTopicWithTheDatabasesCounts) {
  TempDir tmp;
  make_run(tmp.path);
  const auto r = exporter::export_mcap(tmp.path.string());
  EXPECT_EQ(r.path, (tmp.path / "run.mcap").string());
  EXPECT_TRUE(fs::exists(r.path));
  EXPECT_FALSE(fs::exists(r.path + ".tmp"));
  EXPECT_EQ(r.bytes, fs::file_size(r.path));
  std::map<std::string, std::uint64_t> got;
  for (const auto& s : r.streams) got[s.name] = s.count;
  const std::map<std::string, std::uint64_t> expect = {
      {"/swarm/agent_0/pose", 3},    {"/swarm/agent_1/pose", 3},        {"/swarm/agent_0/reading", 3},
      {"/swarm/agent_1/reading", 3}, {"/swarm/agent_0/measurement", 3}, {"/swarm/agent_1/measurement", 3},
      {"/swarm/clock", 3},           {"/swarm/group/estimate", 1},      {"/swarm/event", 1}};
  EXPECT_EQ(got, expect);
  EXPECT_EQ(r.messages, 23U);
}

TEST(ExportMcap, MessagesAreJsonRowsInLogTimeOrderWithTheWorldsTimeAtTheirStepAsPublishTime) {
  TempDir tmp;
  make_run(tmp.path);
  const auto r = exporter::export_mcap(tmp.path.string(), {"", "swarm", 1 << 20});
  std::ifstream f(r.path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string b = ss.str();
  const auto u = [&](std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
    return v;
  };
  // Walk to the one chunk and read its messages.
  std::size_t at = 8;
  while (b.at(at) != 0x06) at += 9 + u(at + 1, 8);
  const std::size_t size = u(at + 9 + 16, 8);
  std::size_t m = at + 9 + 40;
  const std::size_t end = m + size;
  std::uint64_t last_log = 0;
  int n = 0;
  bool saw_event = false, saw_estimate = false;
  while (m < end) {
    ASSERT_EQ(b.at(m), 0x05);
    const std::uint64_t len = u(m + 1, 8);
    const std::uint64_t log = u(m + 9 + 6, 8), pub = u(m + 9 + 14, 8);
    EXPECT_GE(log, last_log) << "messages in log-time order";
    last_log = log;
    const auto j = nlohmann::json::parse(b.substr(m + 9 + 22, len - 22));
    if (j.contains("kind") && j["kind"] == "fault_injected") {
      saw_event = true;
      EXPECT_EQ(j["detail"], nlohmann::json::parse(kDetail)) << "a JSON column is a JSON value";
      EXPECT_EQ(pub, 300'000'000U) << "the world clock's time at the event's step, not its own wall time";
    }
    if (j.contains("covariance")) {
      saw_estimate = true;
      EXPECT_EQ(j["covariance"], (nlohmann::json{1.0, 0.0, 0.0, 1.0}));
      EXPECT_EQ(pub, 200'000'000U) << "an estimate has no time: the clock's at its step";
    }
    EXPECT_GT(log, 1'700'000'000'000'000'000ULL) << "log time: the recorder's wall clock";
    m += 9 + len;
    ++n;
  }
  EXPECT_EQ(n, 23);
  EXPECT_TRUE(saw_event);
  EXPECT_TRUE(saw_estimate);
}

TEST(ExportMcap, CarriesTheRunAsMetadataAndAJsonSchemaPerTable) {
  TempDir tmp;
  make_run(tmp.path);
  const auto r = exporter::export_mcap(tmp.path.string());
  std::ifstream f(r.path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string b = ss.str();
  EXPECT_NE(b.find("swarm.run"), std::string::npos);
  EXPECT_NE(b.find("name: bowl\nseed: 7\n"), std::string::npos) << "the scenario text";
  EXPECT_NE(b.find("swarm_msgs/msg/Pose"), std::string::npos);
  EXPECT_NE(b.find("jsonschema"), std::string::npos);
  EXPECT_NE(b.find(R"("covariance":{"items":{"type":"number"},"type":"array"})"), std::string::npos);
}

TEST(ExportCsv, WritesOneFilePerTopicWithAHeaderAndEveryRowQuotedWhereNeeded) {
  TempDir tmp;
  make_run(tmp.path);
  const auto r = exporter::export_csv(tmp.path.string());
  EXPECT_EQ(r.path, (tmp.path / "csv").string());
  for (const char* name : {"pose", "reading", "measurement", "clock", "group_msg", "group_state", "group_estimate",
                           "switch", "event", "target", "run", "agent", "fault", "publisher_report", "completeness"})
    EXPECT_TRUE(fs::exists(tmp.path / "csv" / (std::string(name) + ".csv"))) << name;
  const auto pose = parse_csv((tmp.path / "csv" / "pose.csv").string());
  ASSERT_EQ(pose.size(), 7U);  // header + 6
  EXPECT_EQ(pose[0][0], "id");
  EXPECT_EQ(pose[0][1], "agent_id");
  for (const auto& row : pose) EXPECT_EQ(row.size(), pose[0].size());
  const auto event = parse_csv((tmp.path / "csv" / "event.csv").string());
  ASSERT_EQ(event.size(), 2U);
  std::size_t detail = 0;
  while (detail < event[0].size() && event[0][detail] != "detail") ++detail;
  ASSERT_LT(detail, event[0].size());
  EXPECT_EQ(event[1][detail], kDetail);
  const auto run = parse_csv((tmp.path / "csv" / "run.csv").string());
  ASSERT_EQ(run.size(), 2U);
  EXPECT_EQ(parse_csv((tmp.path / "csv" / "switch.csv").string()).size(), 1U) << "an empty topic: the header only";
  EXPECT_EQ(r.messages, 23U);
}

TEST(ExportCsv, RealsReadBackExactly) {
  TempDir tmp;
  make_run(tmp.path);
  exporter::export_csv(tmp.path.string());
  const auto reading = parse_csv((tmp.path / "csv" / "reading.csv").string());
  std::size_t value = 0;
  while (reading[0][value] != "value") ++value;
  EXPECT_EQ(std::stod(reading[1][value]), 1.1);
  EXPECT_EQ(reading[1][value], "1.1");
}

TEST(Export, NamesAMissingRunAndAnOutputThatCannotBeWritten) {
  TempDir tmp;
  EXPECT_THROW(exporter::export_mcap((tmp.path / "nothing").string()), recorder::DatabaseError);
  EXPECT_THROW(exporter::export_csv(tmp.path.string()), recorder::DatabaseError) << "a folder without run.db";
  make_run(tmp.path);
  EXPECT_THROW(exporter::export_mcap(tmp.path.string(), {(tmp.path / "no" / "such" / "dir.mcap").string()}),
               exporter::ExportError);
  std::ofstream(tmp.path / "a-file") << "x";
  EXPECT_THROW(exporter::export_csv(tmp.path.string(), {(tmp.path / "a-file").string()}), exporter::ExportError);
  EXPECT_THROW(exporter::parse_format("parquet"), exporter::ExportError);
}
