// The ingress checks (swarm_wire): each rule accepts the sample a swarm process really writes and
// rejects the forged one, with the reason that names what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swarm/wire/ingress.hpp"

using namespace swarm;
using wire::Reason;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

wire::Publication from(const std::string& identity) {
  wire::Publication p;
  p.writer = wire::parse_identity(identity);
  return p;
}

// A run of 4 agents, 500 steps, at lock-step 10.
wire::Context run_at(msg::Step step = 10) {
  wire::Context c(4, 500);
  c.advance(step, true);
  return c;
}

msg::Pose pose_of(msg::AgentId a, msg::Step step = 10, std::uint32_t incarnation = 0) {
  msg::Pose p;
  p.agent_id = a;
  p.step = step;
  p.incarnation = incarnation;
  p.position = Vec3(1, 2, 0);
  p.mode = msg::Mode::Individual;
  return p;
}

msg::Clock clock_at(msg::Step step) {
  msg::Clock c;
  c.step = step;
  c.dt = 0.1;
  c.time_s = 0.1 * static_cast<double>(step);
  c.live_agents = 4;
  return c;
}

msg::GroupMessage group_msg(msg::AgentId sender, std::uint64_t seq) {
  msg::GroupMessage m;
  m.sender = sender;
  m.seq = seq;
  m.kind = msg::GroupMsgKind::Request;
  m.request_id = (static_cast<std::uint64_t>(sender) << 32) | 1;
  m.members = {sender};
  m.n_min = 3;
  m.step = 10;
  return m;
}

msg::GroupEstimate estimate_by(msg::AgentId estimator) {
  msg::GroupEstimate e;
  e.group_id = 7;
  e.step = 10;
  e.estimator_id = estimator;
  e.state = {1, 0.5, -0.5};
  e.covariance = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  e.targets = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(0, 1, 0)}};
  e.filter = "kalman";
  return e;
}

msg::Event event_from(std::uint32_t source, std::uint64_t seq = 1) {
  msg::Event e;
  e.source_id = source;
  e.seq = seq;
  e.step = 10;
  e.component = "agent";
  e.kind = "group_formed";
  e.detail = "{}";
  return e;
}
}  // namespace

// ---- identities ----------------------------------------------------------------------------------
TEST(WireIdentity, ParsesEveryProcessNameASwarmRunAnnounces) {
  EXPECT_EQ(wire::parse_identity("agent-3"), (wire::Writer{wire::Role::agent, 3}));
  EXPECT_EQ(wire::parse_identity("coordinator-12"), (wire::Writer{wire::Role::coordinator, 12}));
  EXPECT_EQ(wire::parse_identity("field_service").role, wire::Role::field_service);
  EXPECT_EQ(wire::parse_identity("recorder").role, wire::Role::recorder);
  EXPECT_EQ(wire::parse_identity("launcher").role, wire::Role::launcher);
  EXPECT_EQ(wire::parse_identity("tool-bench").role, wire::Role::tool);
  EXPECT_EQ(wire::parse_identity("agent-4294967295").agent, 4294967295u);
}

TEST(WireIdentity, AnEmptyOrMalformedIdentityIsAnOutsider) {
  for (const char* id : {"", "agent-", "agent-x", "agent--1", "agent-01", "agent-4294967296", "agent-3 ", "Agent-3",
                         "field-service", "rogue", "tool-"})
    EXPECT_EQ(wire::parse_identity(id).role, wire::Role::outsider) << id;
}

TEST(WireIdentity, IdentityOfIsTheInverseOfParsing) {
  for (const char* id : {"agent-0", "coordinator-7", "field_service", "recorder", "launcher"})
    EXPECT_EQ(wire::identity_of(wire::parse_identity(id)), id);
}

// ---- Pose ----------------------------------------------------------------------------------------
TEST(WirePose, AnAgentsOwnPoseIsAccepted) {
  EXPECT_EQ(wire::check(pose_of(1), from("agent-1"), run_at()), Reason::accepted);
}

TEST(WirePose, APoseOfAnotherAgentIsAWrongWriter) {
  EXPECT_EQ(wire::check(pose_of(0), from("agent-1"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(pose_of(0), from("field_service"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(pose_of(0), from("coordinator-0"), run_at()), Reason::wrong_writer);  // not on swarm/pose
}

TEST(WirePose, APoseFromAWriterWithoutIdentityIsAnOutsiders) {
  EXPECT_EQ(wire::check(pose_of(0), from(""), run_at()), Reason::outsider);
}

TEST(WirePose, APresencePoseMayComeFromTheAgentsGroupService) {
  EXPECT_EQ(wire::check_presence(pose_of(2), from("coordinator-2"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check_presence(pose_of(2), from("agent-2"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check_presence(pose_of(2), from("coordinator-3"), run_at()), Reason::wrong_writer);
}

TEST(WirePose, APhantomAgentIsOutOfRange) {
  for (msg::AgentId a : {4u, 1000000000u, 4294967295u})
    EXPECT_EQ(wire::check(pose_of(a), from("agent-" + std::to_string(a)), run_at()), Reason::agent_out_of_range) << a;
}

TEST(WirePose, NonFiniteOrAbsurdCoordinatesAreRejected) {
  for (double bad : {kNaN, std::numeric_limits<double>::infinity(), 1e300}) {
    msg::Pose p = pose_of(1);
    p.position.x() = bad;
    EXPECT_EQ(wire::check(p, from("agent-1"), run_at()), Reason::non_finite) << bad;
  }
  msg::Pose p = pose_of(1);
  p.heading = kNaN;
  EXPECT_EQ(wire::check(p, from("agent-1"), run_at()), Reason::non_finite);
}

TEST(WirePose, AModeOutsideTheEnumIsRejected) {
  msg::Pose p = pose_of(1);
  p.mode = static_cast<msg::Mode>(99);
  EXPECT_EQ(wire::check(p, from("agent-1"), run_at()), Reason::bad_enum);
}

TEST(WirePose, AStepFarAheadOfTheClockIsOutOfTheWindowButOneStepAheadIsNot) {
  EXPECT_EQ(wire::check(pose_of(1, 11), from("agent-1"), run_at(10)), Reason::accepted);
  EXPECT_EQ(wire::check(pose_of(1, 1000010), from("agent-1"), run_at(10)), Reason::step_out_of_window);
}

TEST(WirePose, AnOldStepIsAcceptedTheLogicJudgesStaleness) {
  EXPECT_EQ(wire::check(pose_of(1, 0), from("agent-1"), run_at(400)), Reason::accepted);
}

TEST(WirePose, BeforeAnyClockOnlyTheRunsStepLimitBoundsTheStep) {
  const wire::Context c(4, 500);
  EXPECT_EQ(wire::check(pose_of(1, 499), from("agent-1"), c), Reason::accepted);
  EXPECT_EQ(wire::check(pose_of(1, 1000000), from("agent-1"), c), Reason::step_out_of_window);
}

TEST(WirePose, InAWallClockRunAgentsStepOnTheirOwnClocks) {
  wire::Context c(1, 1000000);
  c.advance(3, false);
  EXPECT_EQ(wire::check(pose_of(0, 5000), from("agent-0"), c), Reason::accepted);
}

TEST(WirePose, OneProcessKeepsOneIncarnation) {
  wire::Context c = run_at();
  wire::Publication pub = from("agent-1");
  ASSERT_EQ(wire::admit(pose_of(1, 10, 0), pub, c), Reason::accepted);
  EXPECT_EQ(wire::check(pose_of(1, 11, 1), pub, c), Reason::stale_or_future_incarnation);
}

TEST(WirePose, ARestartedAgentComesBackWithAHigherIncarnationFromANewProcess) {
  wire::Context c = run_at();
  wire::Publication old_life = from("agent-1"), new_life = from("agent-1");
  ASSERT_EQ(wire::admit(pose_of(1, 10, 0), old_life, c), Reason::accepted);
  EXPECT_EQ(wire::admit(pose_of(1, 12, 1), new_life, c), Reason::accepted);
  EXPECT_EQ(c.newest_incarnation(1), 1u);
  // The old process's last samples still arrive (the logic ignores an older life).
  EXPECT_EQ(wire::check(pose_of(1, 11, 0), old_life, c), Reason::accepted);
}

TEST(WirePose, ANewProcessWithAnOlderOrAbsurdIncarnationIsRejected) {
  wire::Context c = run_at();
  wire::Publication first = from("agent-1");
  ASSERT_EQ(wire::admit(pose_of(1, 10, 3), first, c), Reason::accepted);
  EXPECT_EQ(wire::check(pose_of(1, 10, 2), from("agent-1"), c), Reason::stale_or_future_incarnation);
  EXPECT_EQ(wire::check(pose_of(1, 10, 4000000000u), from("agent-1"), c), Reason::stale_or_future_incarnation);
}

TEST(WirePose, AForgedIncarnationOfAnotherAgentIsAWrongWriter) {
  // The attack that locked agent 1 out: its pose with incarnation + 1 from someone else.
  EXPECT_EQ(wire::check(pose_of(1, 10, 1), from("agent-0"), run_at()), Reason::wrong_writer);
}

// ---- Reading ---------------------------------------------------------------------------------------
TEST(WireReading, OnlyTheFieldServiceWritesReadings) {
  msg::Reading r;
  r.agent_id = 1;
  r.step = 10;
  r.deliver_step = 11;
  EXPECT_EQ(wire::check(r, from("field_service"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(r, from("agent-1"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(r, from(""), run_at()), Reason::outsider);
}

TEST(WireReading, ADeliveryBeforeTheReadingWasTakenIsOutOfTheWindow) {
  msg::Reading r;
  r.agent_id = 1;
  r.step = 10;
  r.deliver_step = 9;
  EXPECT_EQ(wire::check(r, from("field_service"), run_at()), Reason::step_out_of_window);
}

TEST(WireReading, TooManyBearingsAreOversized) {
  msg::Reading r;
  r.agent_id = 1;
  r.step = r.deliver_step = 10;
  r.bearings.assign(17, 0.0);
  EXPECT_EQ(wire::check(r, from("field_service"), run_at()), Reason::oversized);
}

// ---- Measurement -----------------------------------------------------------------------------------
TEST(WireMeasurement, AnAgentsOwnMeasurementIsAcceptedAndANaNValueIsNot) {
  msg::Measurement m;
  m.agent_id = 2;
  m.step = 9;
  m.value = 1.5;
  m.noise_variance = 0.25;
  EXPECT_EQ(wire::check(m, from("agent-2"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(m, from("agent-3"), run_at()), Reason::wrong_writer);
  m.value = kNaN;
  EXPECT_EQ(wire::check(m, from("agent-2"), run_at()), Reason::non_finite);
}

// ---- Clock -----------------------------------------------------------------------------------------
TEST(WireClock, TheFieldServicesNextClockIsAccepted) {
  EXPECT_EQ(wire::check(clock_at(11), from("field_service"), run_at(10)), Reason::accepted);
  EXPECT_EQ(wire::check(clock_at(10), from("field_service"), run_at(10)), Reason::accepted);  // a heartbeat
}

TEST(WireClock, AClockStopFromAnyoneButTheFieldServiceIsRejected) {
  msg::Clock c = clock_at(10);
  c.stop = true;
  c.reason = "converged";
  EXPECT_EQ(wire::check(c, from("agent-0"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(c, from("launcher"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(c, from(""), run_at()), Reason::outsider);
}

TEST(WireClock, AClockJumpOfAMillionStepsIsRejected) {
  EXPECT_EQ(wire::check(clock_at(1000010), from("field_service"), run_at(10)), Reason::step_out_of_window);
  EXPECT_EQ(wire::check(clock_at(40), from("field_service"), run_at(10)), Reason::step_out_of_window);
}

TEST(WireClock, ALateJoinerTakesTheCurrentClockWithinTheRunsLimit) {
  const wire::Context c(4, 500);
  EXPECT_EQ(wire::check(clock_at(300), from("field_service"), c), Reason::accepted);
  EXPECT_EQ(wire::check(clock_at(1000000), from("field_service"), c), Reason::step_out_of_window);
}

TEST(WireClock, AnAcceptedClockMovesTheWindow) {
  wire::Context c = run_at(10);
  wire::Publication fs = from("field_service");
  ASSERT_EQ(wire::admit(clock_at(11), fs, c), Reason::accepted);
  EXPECT_EQ(c.step, 11u);
  EXPECT_EQ(wire::check(clock_at(25), fs, c), Reason::accepted);
}

TEST(WireClock, AnOversizedReasonOrMoreLiveAgentsThanTheRunHasIsRejected) {
  msg::Clock c = clock_at(10);
  c.reason.assign(257, 'x');
  EXPECT_EQ(wire::check(c, from("field_service"), run_at()), Reason::oversized);
  c = clock_at(10);
  c.live_agents = 5;
  EXPECT_EQ(wire::check(c, from("field_service"), run_at()), Reason::agent_out_of_range);
  c = clock_at(10);
  c.dt = kNaN;
  EXPECT_EQ(wire::check(c, from("field_service"), run_at()), Reason::non_finite);
}

// ---- GroupMessage ----------------------------------------------------------------------------------
TEST(WireGroupMessage, TheSendersOwnMessageIsAcceptedFromItsAgentOrItsGroupService) {
  EXPECT_EQ(wire::check(group_msg(1, 1), from("agent-1"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(group_msg(1, 1), from("coordinator-1"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(group_msg(0, 1), from("agent-1"), run_at()), Reason::wrong_writer);
}

TEST(WireGroupMessage, ASequenceOfTwoToThe64MinusOneIsRejected) {
  // The attack that prevented every group: seq = 2^64 - 1 "from sender 0".
  EXPECT_EQ(wire::check(group_msg(0, ~0ULL), from("agent-0"), run_at()), Reason::sequence);
}

TEST(WireGroupMessage, TheSequenceCounterAdvancesWithinBoundsAndKeepsItsIncarnation) {
  wire::Context c = run_at();
  wire::Publication pub = from("agent-1");
  ASSERT_EQ(wire::admit(group_msg(1, 5), pub, c), Reason::accepted);
  EXPECT_EQ(wire::check(group_msg(1, 6), pub, c), Reason::accepted);
  EXPECT_EQ(wire::check(group_msg(1, 3), pub, c), Reason::accepted);  // a delayed one: the protocol drops it
  EXPECT_EQ(wire::check(group_msg(1, 5 + (1ULL << 30)), pub, c), Reason::sequence);
  EXPECT_EQ(wire::check(group_msg(1, (1ULL << 32) | 6), pub, c), Reason::sequence);  // another incarnation
}

TEST(WireGroupMessage, ARestartedSendersSequenceCarriesItsNewIncarnation) {
  wire::Context c = run_at();
  wire::Publication old_life = from("agent-1"), new_life = from("agent-1");
  ASSERT_EQ(wire::admit(group_msg(1, 40), old_life, c), Reason::accepted);
  EXPECT_EQ(wire::admit(group_msg(1, (1ULL << 32) | 1), new_life, c), Reason::accepted);
}

TEST(WireGroupMessage, MembersOrRecipientsOutsideTheRunAreRejected) {
  msg::GroupMessage m = group_msg(1, 1);
  m.members = {1, 9};
  EXPECT_EQ(wire::check(m, from("agent-1"), run_at()), Reason::agent_out_of_range);
  m = group_msg(1, 1);
  m.recipients.assign(5, 0);  // more than the run's 4 agents
  EXPECT_EQ(wire::check(m, from("agent-1"), run_at()), Reason::oversized);
  m = group_msg(1, 1);
  m.kind = static_cast<msg::GroupMsgKind>(42);
  EXPECT_EQ(wire::check(m, from("agent-1"), run_at()), Reason::bad_enum);
}

// ---- GroupState ------------------------------------------------------------------------------------
TEST(WireGroupState, AMemberAnnouncesItsGroupWithAMemberAsEstimator) {
  msg::GroupState g;
  g.group_id = 7;
  g.members = {0, 1, 2};
  g.estimator_id = 0;
  g.step = 10;
  g.change = "formed";
  EXPECT_EQ(wire::check(g, from("agent-1"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(g, from("agent-3"), run_at()), Reason::not_member);
  g.estimator_id = 3;
  EXPECT_EQ(wire::check(g, from("agent-1"), run_at()), Reason::not_member);
  EXPECT_EQ(wire::check(g, from("field_service"), run_at()), Reason::wrong_writer);
}

// ---- GroupEstimate ---------------------------------------------------------------------------------
TEST(WireGroupEstimate, TheEstimatorsOwnEstimateIsAccepted) {
  EXPECT_EQ(wire::check(estimate_by(1), from("agent-1"), run_at()), Reason::accepted);
}

TEST(WireGroupEstimate, AnEstimateOfAnUnknownEstimatorOrWithANaNCentreIsRejected) {
  // The attack that drove every member away: unknown estimator id, NaN centre.
  EXPECT_EQ(wire::check(estimate_by(9), from("agent-9"), run_at()), Reason::agent_out_of_range);
  EXPECT_EQ(wire::check(estimate_by(1), from("agent-2"), run_at()), Reason::wrong_writer);
  msg::GroupEstimate e = estimate_by(1);
  e.center.x() = kNaN;
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::non_finite);
}

TEST(WireGroupEstimate, AnEstimatorThatIsNotAmongItsTargetsIsNotAMember) {
  msg::GroupEstimate e = estimate_by(3);
  EXPECT_EQ(wire::check(e, from("agent-3"), run_at()), Reason::not_member);
}

TEST(WireGroupEstimate, TheCovarianceIsSquareOverTheState) {
  msg::GroupEstimate e = estimate_by(1);
  e.covariance.assign(8, 0.0);
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::inconsistent_sizes);
  e.covariance.assign(16, 0.0);  // 4 x 4 over a state of 3
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::inconsistent_sizes);
  // The level-surface filter: a state of 10, a 4 x 4 covariance; a hold estimate: neither.
  e.state.assign(10, 0.0);
  e.covariance.assign(16, 0.0);
  e.hessian.assign(9, 0.0);
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::accepted);
  e.state.clear();
  e.covariance.clear();
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::accepted);
  e.hessian.assign(5, 0.0);
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::inconsistent_sizes);
}

TEST(WireGroupEstimate, MoreTargetsThanAgentsAreOversized) {
  msg::GroupEstimate e = estimate_by(1);
  e.targets.assign(5, msg::FormationTarget{1, Vec3::Zero()});
  EXPECT_EQ(wire::check(e, from("agent-1"), run_at()), Reason::oversized);
}

// ---- SwitchRequest ---------------------------------------------------------------------------------
TEST(WireSwitchRequest, AnAgentsOwnSwitchIsAcceptedAndABadModeIsNot) {
  msg::SwitchRequest s;
  s.agent_id = 2;
  s.step = 10;
  s.n_min = 3;
  s.reason = "razumikhin";
  EXPECT_EQ(wire::check(s, from("agent-2"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(s, from("agent-0"), run_at()), Reason::wrong_writer);
  s.to = static_cast<msg::Mode>(-1);
  EXPECT_EQ(wire::check(s, from("agent-2"), run_at()), Reason::bad_enum);
}

// ---- Event -----------------------------------------------------------------------------------------
TEST(WireEvent, EachProcessWritesEventsUnderItsOwnSourceId) {
  EXPECT_EQ(wire::check(event_from(0), from("field_service"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(event_from(3), from("agent-2"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(event_from(wire::kLauncherSource), from("launcher"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(event_from(0), from("agent-2"), run_at()), Reason::wrong_writer);
  EXPECT_EQ(wire::check(event_from(wire::kLauncherSource), from(""), run_at()), Reason::outsider);
}

TEST(WireEvent, ADetailAbove64KiBIsOversizedAndUpTo64KiBIsNot) {
  msg::Event e = event_from(0);
  e.detail.assign(64 * 1024, 'x');
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::accepted);
  e.detail.push_back('x');
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::oversized);
  e = event_from(0);
  e.kind.assign(16 * 1024 * 1024, 'k');
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::oversized);
}

TEST(WireEvent, ASeverityOutsideInfoWarningErrorIsRejected) {
  msg::Event e = event_from(0);
  e.severity = 7;
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::bad_enum);
}

TEST(WireEvent, TheSequenceAdvancesWithinBounds) {
  wire::Context c = run_at();
  wire::Publication pub = from("field_service");
  ASSERT_EQ(wire::admit(event_from(0, 1), pub, c), Reason::accepted);
  EXPECT_EQ(wire::check(event_from(0, 2), pub, c), Reason::accepted);
  EXPECT_EQ(wire::check(event_from(0, ~0ULL), pub, c), Reason::sequence);
}

// ---- TargetState, PublisherReport ------------------------------------------------------------------
TEST(WireTargetState, OnlyTheFieldServiceReportsTargetsAndOnlyTheRunsTargets) {
  msg::TargetState t;
  t.target_id = 1;
  t.step = 10;
  EXPECT_EQ(wire::check(t, from("field_service"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(t, from("agent-1"), run_at()), Reason::wrong_writer);
  t.target_id = 16;
  EXPECT_EQ(wire::check(t, from("field_service"), run_at()), Reason::agent_out_of_range);
}

TEST(WirePublisherReport, AProcessReportsUnderItsOwnName) {
  msg::PublisherReport r;
  r.process = "agent-1";
  r.counts = {{"swarm/pose", 10, 0, 0}};
  EXPECT_EQ(wire::check(r, from("agent-1"), run_at()), Reason::accepted);
  EXPECT_EQ(wire::check(r, from("agent-2"), run_at()), Reason::wrong_writer);
  r.process = "launcher";
  EXPECT_EQ(wire::check(r, from("launcher"), run_at()), Reason::accepted);
  r.counts.assign(33, msg::TopicCount{"swarm/pose", 0, 0, 0});
  EXPECT_EQ(wire::check(r, from("launcher"), run_at()), Reason::oversized);
}

// ---- unknown run -----------------------------------------------------------------------------------
TEST(WireContext, WithoutAnAgentCountIdsAreNotBoundedButIdentitiesStillAre) {
  const wire::Context c;
  EXPECT_EQ(wire::check(pose_of(4000), from("agent-4000"), c), Reason::accepted);
  EXPECT_EQ(wire::check(pose_of(4000), from("agent-1"), c), Reason::wrong_writer);
}

// ---- counting --------------------------------------------------------------------------------------
TEST(WireRejections, TheFirstOfEachWriterAndReasonIsFreshTheRestAreCounted) {
  wire::Rejections r;
  EXPECT_TRUE(r.add("swarm/pose", "", Reason::outsider));
  EXPECT_FALSE(r.add("swarm/pose", "", Reason::outsider));
  EXPECT_FALSE(r.add("swarm/clock", "", Reason::outsider));  // same writer and reason, another topic
  EXPECT_TRUE(r.add("swarm/pose", "agent-1", Reason::non_finite));
  EXPECT_EQ(r.total(), 4u);
  ASSERT_EQ(r.counts().size(), 3u);
  EXPECT_EQ(r.counts()[0].count, 2u);
}

TEST(WireRejections, EveryReasonHasAName) {
  for (std::size_t i = 0; i < wire::kReasonCount; ++i)
    EXPECT_STRNE(wire::to_string(static_cast<Reason>(i)), "unknown") << i;
}

TEST(WireText, AStringThatIsNotUtf8IsBadTextAndUtf8IsFine) {
  msg::Event e = event_from(0);
  e.detail =
      "{\"who\": \"G\xc3\xb6"
      "del \xe2\x9c\x93 \xf0\x9f\x90\x9f\"}";
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::accepted);
  for (const char* bad : {"\xff", "\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    e.detail = std::string("{\"x\": \"") + bad + "\"}";
    EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::bad_text) << e.detail;
  }
  msg::GroupMessage m = group_msg(1, 1);
  m.reason = "\xfe";
  EXPECT_EQ(wire::check(m, from("agent-1"), run_at()), Reason::bad_text);
}

TEST(WireTime, WallClockTimesSinceTheEpochAreFineButNotNaN) {
  msg::Event e = event_from(0);
  e.time_s = 1.766e9;  // December 2025
  EXPECT_EQ(wire::check(e, from("field_service"), run_at()), Reason::accepted);
  msg::Pose p = pose_of(1);
  p.time_s = 1.766e9;
  EXPECT_EQ(wire::check(p, from("agent-1"), run_at()), Reason::accepted);
  p.time_s = kNaN;
  EXPECT_EQ(wire::check(p, from("agent-1"), run_at()), Reason::non_finite);
}
