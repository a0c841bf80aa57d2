// The pure parts of `swarm view`: the frames of a run, the page's JSON, and the Foxglove
// WebSocket protocol's messages (docs/VIEW.md). The sockets are tested in real clients
// (view_clients.sh: headless Chromium and Foxglove's own Node client).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <variant>

#include <unistd.h>

#include "swarm/field/field.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/view/foxglove.hpp"
#include "swarm/view/model.hpp"
#include "swarm/view/page.hpp"
#include "swarm/view/run_source.hpp"

namespace swarm::view {
namespace {

using json = nlohmann::json;

PoseRow pose(std::int64_t agent, std::int64_t step, double x, double y, std::int64_t group = 0) {
  PoseRow p;
  p.agent = agent, p.step = step, p.x = x, p.y = y, p.group = group, p.mode = group ? "cooperative" : "individual";
  p.log_s = 1000.0 + static_cast<double>(step) * 0.1;
  return p;
}

EstimateRow estimate(std::int64_t group, std::int64_t step, double snr) {
  EstimateRow e;
  e.group = group, e.step = step, e.snr = snr;
  return e;
}

TEST(ViewMessageData, IsOpcodeOneThenLittleEndianSubscriptionAndLogTimeThenThePayload) {
  const std::string f = foxglove::message_data(0x04030201u, 0x0807060504030201ull, "{\"a\":1}");
  ASSERT_EQ(f.size(), 1u + 4u + 8u + 7u);
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(static_cast<unsigned char>(f[1 + i]), i + 1) << i;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<unsigned char>(f[5 + i]), i + 1) << i;
  EXPECT_EQ(f.substr(13), "{\"a\":1}");
}

TEST(ViewFoxglove, ServerInfoAndAdvertiseAreTheSpecsJsonWithEveryChannelsSchema) {
  const json info = json::parse(foxglove::server_info("swarm view: bowl", "7", {{"agents", "3"}, {"seed", 42}}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "swarm view: bowl");
  EXPECT_EQ(info["sessionId"], "7");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_EQ(info["metadata"]["seed"], "42");  // the spec's metadata is a map of strings

  const json ad = json::parse(foxglove::advertise(foxglove::channels()));
  EXPECT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 9u);
  std::set<std::string> topics;
  for (const auto& c : ad["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    const json schema = json::parse(c["schema"].get<std::string>());  // a JSON schema, as text
    EXPECT_EQ(schema["type"], "object") << c["topic"];
    topics.insert(c["topic"].get<std::string>());
  }
  EXPECT_TRUE(topics.count("/swarm/pose") && topics.count("/swarm/scene") && topics.count("/swarm/group/estimate"));
  EXPECT_EQ(ad["channels"][8]["schemaName"], "foxglove.SceneUpdate");
}

TEST(ViewFoxglove, ParsesSubscribeAndUnsubscribeAndNamesWhatIsWrongWithABadMessage) {
  const auto s =
      foxglove::parse_client(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":5,"channelId":9}]})");
  ASSERT_TRUE(std::holds_alternative<foxglove::Subscribe>(s));
  const auto& subs = std::get<foxglove::Subscribe>(s).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[1], (std::pair<std::uint32_t, std::uint32_t>{5, 9}));

  const auto u = foxglove::parse_client(R"({"op":"unsubscribe","subscriptionIds":[5]})");
  ASSERT_TRUE(std::holds_alternative<foxglove::Unsubscribe>(u));
  EXPECT_EQ(std::get<foxglove::Unsubscribe>(u).subscription_ids, std::vector<std::uint32_t>{5});

  EXPECT_EQ(std::get<foxglove::Other>(foxglove::parse_client(R"({"op":"getParameters"})")).op, "getParameters");
  EXPECT_NE(std::get<foxglove::Malformed>(foxglove::parse_client("not json")).why.find("op"), std::string::npos);
  EXPECT_NE(std::get<foxglove::Malformed>(
                foxglove::parse_client(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"))
                .why.find("unsigned"),
            std::string::npos);
}

TEST(ViewFoxglove, AnswersTheFirstOfferedSubprotocolItSpeaksUnderEitherOfItsNamesAndNothingElse) {
  EXPECT_EQ(foxglove::choose_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(foxglove::choose_subprotocol("foxglove.sdk.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(foxglove::choose_subprotocol("foxglove.sdk.v1, foxglove.websocket.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(foxglove::choose_subprotocol("mqtt,\tfoxglove.websocket.v1 "), "foxglove.websocket.v1");
  EXPECT_EQ(foxglove::choose_subprotocol("xfoxglove.websocket.v1"), "");
  EXPECT_EQ(foxglove::choose_subprotocol("foxglove.websocket.v10,foxglove.sdk"), "");
  EXPECT_EQ(foxglove::choose_subprotocol(""), "");
}

TEST(ViewTimeline, SetsAGroupsSwitchBackThresholdToMuTimesItsSnrRcStepsAfterItsFirstEstimate) {
  Timeline t;
  t.set_switching(1.3, 2);
  t.add(estimate(7, 10, 4.0));
  t.add(estimate(7, 11, 5.0));
  t.add(estimate(7, 12, 6.0));  // T_s + r_c = 12: the reference
  t.add(estimate(7, 13, 9.0));
  EXPECT_FALSE(t.frames().at(11).estimates[0].threshold);
  ASSERT_TRUE(t.frames().at(12).estimates[0].threshold);
  EXPECT_DOUBLE_EQ(*t.frames().at(12).estimates[0].threshold, 1.3 * 6.0);
  EXPECT_DOUBLE_EQ(*t.frames().at(13).estimates[0].threshold, 1.3 * 6.0);
}

TEST(ViewTimeline, AStrategyWithoutTheBackSwitchHasNoThreshold) {
  Timeline t;
  t.add(estimate(1, 0, 3.0));
  t.add(estimate(1, 50, 3.0));
  EXPECT_FALSE(t.frames().at(50).estimates[0].threshold);
}

TEST(ViewFrames, ALiveRunsNewestStepsWaitUntilTheyHaveSettledAndAFinishedRunGivesEverything) {
  Timeline t;
  for (int s = 0; s <= 5; ++s) t.add(pose(0, s, s, 0));
  const json live = frames_json(t, 0, 100, false);
  EXPECT_EQ(live["frames"].size(), 6u - kSettleSteps);
  EXPECT_EQ(live["next"], 6 - kSettleSteps);
  const json done = frames_json(t, 2, 100, true);
  ASSERT_EQ(done["frames"].size(), 4u);
  EXPECT_EQ(done["frames"][0]["s"], 2);
  EXPECT_EQ(done["next"], 6);
  EXPECT_EQ(frames_json(t, 0, 2, true)["next"], 2);  // at most `max`
}

TEST(ViewFrames, AFrameCarriesPosesReadingsButNotDroppedOnesAndNonFiniteNumbersAsNull) {
  Timeline t;
  t.add(pose(3, 4, 1.5, std::nan("")));
  ReadingRow r;
  r.agent = 3, r.step = 4, r.value = 2.5;
  t.add(r);
  r.value = 99, r.dropped = true;
  t.add(r);
  const json f = frame_json(t.frames().at(4));
  ASSERT_EQ(f["p"].size(), 1u);
  EXPECT_EQ(f["p"][0][0], 3);
  EXPECT_EQ(f["p"][0][1], 1.5);
  EXPECT_TRUE(f["p"][0][2].is_null());
  ASSERT_EQ(f["r"].size(), 1u);
  EXPECT_EQ(f["r"][0][1], 2.5);
}

TEST(ViewFoxglove, TheMessagesOfAStepCarryItsRowsWithTheirLogTimesAndASceneOfItsAgents) {
  Timeline t;
  RunInfo info;
  info.sources.push_back({10, 10, 0, 0});
  t.add(pose(0, 0, 1, 2));
  t.add(pose(1, 0, 3, 4, 77));
  t.add(pose(2, 0, 5, 4, 77));
  t.add(estimate(77, 0, 2.0));
  const auto ms = foxglove::messages_at(t, 0, info);
  ASSERT_EQ(ms.size(), 5u);  // 3 poses, 1 estimate, the scene
  EXPECT_EQ(ms[0].channel, foxglove::ChannelId::Poses);
  EXPECT_EQ(ms[0].log_time_ns, 1000000000000ull);
  const json p = json::parse(ms[1].payload);
  EXPECT_EQ(p["agent_id"], 1);
  EXPECT_EQ(p["x"], 3.0);
  EXPECT_EQ(p["group_id"], 77);
  EXPECT_EQ(p["timestamp"]["sec"], 1000);
  EXPECT_EQ(ms[3].channel, foxglove::ChannelId::Estimates);
  ASSERT_EQ(ms[4].channel, foxglove::ChannelId::Scene);
  const json scene = json::parse(ms[4].payload);
  std::map<std::string, json> by_id;
  for (const auto& e : scene["entities"]) by_id[e["id"].get<std::string>()] = e;
  EXPECT_EQ(by_id["agents"]["spheres"].size(), 3u);
  EXPECT_EQ(by_id["agents"]["frame_id"], "world");
  EXPECT_EQ(by_id["groups"]["lines"].size(), 1u);    // agents 1 and 2 in group 77
  EXPECT_EQ(by_id["groups"]["spheres"].size(), 1u);  // its estimate
  EXPECT_EQ(by_id["sources"]["cubes"].size(), 1u);
  EXPECT_TRUE(foxglove::messages_at(t, 1, info).empty());
}

TEST(ViewField, TheGridSamplesTheFieldAndKeepsItsExtremes) {
  const auto f = field::make_field(field::FieldSpec{});  // the thesis's bowl, minimum 0 at (10, 10)
  const FieldGrid g = sample_field(*f, Bounds{0, 20, 0, 20}, 21, 21);
  ASSERT_EQ(g.values.size(), 441u);
  EXPECT_DOUBLE_EQ(g.values[10 * 21 + 10], 0.0);
  EXPECT_DOUBLE_EQ(g.lo, 0.0);
  EXPECT_DOUBLE_EQ(g.hi, f->value(Vec3(0, 0, 0)));
}

TEST(ViewPage, IsOneDocumentThatFetchesNothingFromAnotherHost) {
  const std::string& p = page_html();
  EXPECT_EQ(p.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(p.find("/api/frames"), std::string::npos);
  EXPECT_EQ(p.find("http://"), std::string::npos);
  EXPECT_EQ(p.find("https://"), std::string::npos);
  EXPECT_EQ(p.find("<script src"), std::string::npos);
}

TEST(ViewRunSource, ReadsARunDatabaseRowByRowAsItGrowsAndSeesItsEnd) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-view-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.db").string();
  RunSource source(path);
  Timeline t;
  EXPECT_FALSE(source.open());  // not there yet: a live run starting
  recorder::RunDatabase db(path, recorder::RunDatabase::Mode::Create);
  recorder::RunInfo ri;
  ri.scenario_name = "tiny";
  ri.scenario_text =
      "name: tiny\nfield: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
      "agents: {count: 2, region: {min: [0, 0], max: [1, 1]}}\n";
  db.begin_run(ri);
  msg::Pose p;
  p.agent_id = 1, p.step = 0, p.position = Vec3(1, 1, 0);
  db.add(p, 5.0);
  db.flush();
  ASSERT_TRUE(source.open());
  EXPECT_EQ(source.poll(t), 1u);
  EXPECT_FALSE(source.finished());
  p.step = 1, p.position = Vec3(2, 1, 0);
  db.add(p, 5.1);
  db.end_run(6.0, "done");
  db.flush();
  EXPECT_EQ(source.poll(t), 1u);  // only the new row
  EXPECT_TRUE(source.finished());
  ASSERT_EQ(t.frames().size(), 2u);
  EXPECT_DOUBLE_EQ(t.frames().at(1).poses[0].x, 2.0);
  EXPECT_DOUBLE_EQ(t.frames().at(1).poses[0].log_s, 5.1);
  const RunInfo& info = source.info(t);
  EXPECT_EQ(info.name, "tiny");
  EXPECT_EQ(info.agents, 2);
  ASSERT_TRUE(info.grid);
  ASSERT_EQ(info.sources.size(), 1u);  // the bowl's minimum
  EXPECT_LE(info.bounds.x0, 0.0);
  EXPECT_GE(info.bounds.x1, 10.0);
  std::filesystem::remove_all(dir);
}

TEST(ViewRunSource, AStartingRunsFileWithoutItsSchemaYetIsWaitedForAndOtherwiseRefused) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-view-empty-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.db").string();
  { std::ofstream(path) << ""; }  // the recorder has created the file, nothing more
  RunSource starting(path, /*starting=*/true);
  EXPECT_FALSE(starting.open());
  RunSource finished(path);
  EXPECT_THROW(finished.open(), recorder::DatabaseError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace swarm::view
