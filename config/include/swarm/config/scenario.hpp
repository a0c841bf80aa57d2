#pragma once
// A scenario's configuration, typed: what world to simulate, how many agents start where, which
// strategy they run, the clock, and when the run stops (docs/SCENARIOS.md). Plain data and
// header-only (swarm_config): every kind is an enum here, converted once where the YAML is read
// (swarm_scenario, the only code that knows YAML), so the libraries that run a scenario depend
// on this and not on the parser. Namespace swarm::scenario, as before the split
// (docs/ARCHITECTURE.md, "Layout").
#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "swarm/config/names.hpp"
#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"
#include "swarm/faults/fault.hpp"
#include "swarm/field/world.hpp"

namespace swarm::scenario {

// The ranges a run can execute: a value outside them is rejected when the file is parsed (exit 2
// before anything starts), not found out by a process mid-run. docs/SCENARIOS.md, "Ranges".
// * Agents: one DDS participant each, beside the field service, the recorder and the launcher's
//   observer, in a domain of the shipped config's 250 participant indices
//   (deploy/cyclonedds.xml MaxAutoParticipantIndex; dds::sizing_fragment never raises it).
inline constexpr int kMaxParticipantsPerDomain = 250;
inline constexpr int kProcessesBesideAgents = 3;
inline constexpr int kMaxAgents = kMaxParticipantsPerDomain - kProcessesBesideAgents;
// Pack mode (`agents.per_process`, swarm run --agents-per-process): the domain bounds the
// processes, not the agents; at most this many agents in all, and in one process.
inline constexpr int kMaxPackedAgents = 10000;
inline constexpr int kMaxAgentsPerProcess = 1000;
// Where a scenario runs: as processes over DDS (swarm run, swarm sweep --mode dds), where the
// domain bounds the agents, or in process (swarm sweep's default: the same drivers on an
// in-memory bus, no participant at all), where only memory and time do: at most
// kMaxInProcessAgents agents (through --agents; a file's agents.count is a run's).
enum class Deployment { Processes, InProcess };
inline constexpr int kMaxInProcessAgents = kMaxPackedAgents;
// The agent processes of `count` agents packed `per_process` to a process (the last may hold fewer).
inline constexpr int agent_processes(int count, int per_process) { return (count + per_process - 1) / per_process; }
// * Steps: 10^7 steps are 11 hours at the 258 steps/s measured for 16 agents (README,
//   Performance), and k * dt stays exact to a micro-second (dt <= kMaxDt).
inline constexpr std::uint64_t kMaxSteps = 10'000'000;
// * Windows and delays counted in steps (memory, r_c, snr_memory, request_delay, latency steps).
inline constexpr std::uint64_t kMaxWindowSteps = 100'000;
// * Seconds per step: the in-process protocol clock ticks every 0.05 s of virtual time, so a
//   step of 60 s is 1,200 ticks (1e300 s was a loop that never ended).
inline constexpr double kMaxDt = 60.0;
inline constexpr double kMinRateHz = 0.01, kMaxRateHz = 1000.0;  // wall-clock mode
inline constexpr double kMinStepTimeoutS = 0.1, kMaxStepTimeoutS = 3600.0;
inline constexpr double kMaxLatencyMs = 60'000.0;  // every latency parameter

// `agents.motion`: how a step moves an agent.
enum class Motion { single_integrator, unicycle };
inline constexpr Named<Motion> kMotionNames[] = {{Motion::single_integrator, "single_integrator"},
                                                 {Motion::unicycle, "unicycle"}};
constexpr std::span<const Named<Motion>> names_of(Motion) { return kMotionNames; }

struct AgentsSpec {
  int count = 3;
  std::vector<Vec3> positions;     // explicit starts, or
  Vec3 region_min = Vec3::Zero();  // a start region (a box; z = 0 for 2D fields)
  Vec3 region_max = Vec3::Zero();
  double max_step = 0.5;  // maximum step length per step
  Motion motion = Motion::single_integrator;
  double max_turn_rate = 0.0;  // rad/step, unicycle only; 0 = unlimited
  // `external: [ids]`: agents that `swarm run` does not start (a robot, a ROS 2 node, another
  // DDS program takes their place; docs/INTEROP.md, "An external agent"). The world waits for
  // them as for any agent. Sorted, each in [0, count).
  std::vector<int> external;
  bool is_external(int id) const { return std::binary_search(external.begin(), external.end(), id); }
  // `per_process: K` (pack mode, docs/ARCHITECTURE.md "Pack mode"): K agents in each agent process,
  // on one DDS participant; 1 (the default): one process per agent. swarm run
  // --agents-per-process overrides it.
  int per_process = 1;
};

struct GradientParams {
  double step = 0.5;           // delta_1, eq. (49)
  double perturbation = 0.01;  // std of delta, eq. (52)
};

// `switching` (individual gradient -> cooperative on the Razumikhin condition, Alg. 6.1.4; back on
// the SNR, Alg. 6.2.1) and `cooperative` (cooperative from the start). The individual phase uses
// GradientParams. Keys in docs/SCENARIOS.md.
// The `nmin` keys, typed once parsed (docs/SCENARIOS.md).
enum class NminVariant { all, thesis, exact };  // every agent joins | eq. (102) as printed | corrected eq. (43)
enum class NminNoise { detrended, sample };     // sigma_3: residuals of a local fit | eq. (101) as printed
// |z(r_k+1) - z(r_k)|: step x estimated |grad z| | |y(r_k+1) - y(r_k)| | RMS of the window's differences
enum class NminDeltaZ { step_gradient, reading_difference, difference_rms };
inline constexpr Named<NminVariant> kNminVariantNames[] = {
    {NminVariant::all, "all"}, {NminVariant::thesis, "thesis"}, {NminVariant::exact, "exact"}};
inline constexpr Named<NminNoise> kNminNoiseNames[] = {{NminNoise::detrended, "detrended"},
                                                       {NminNoise::sample, "sample"}};
inline constexpr Named<NminDeltaZ> kNminDeltaZNames[] = {{NminDeltaZ::step_gradient, "step_gradient"},
                                                         {NminDeltaZ::reading_difference, "reading_difference"},
                                                         {NminDeltaZ::difference_rms, "difference_rms"}};
constexpr std::span<const Named<NminVariant>> names_of(NminVariant) { return kNminVariantNames; }
constexpr std::span<const Named<NminNoise>> names_of(NminNoise) { return kNminNoiseNames; }
constexpr std::span<const Named<NminDeltaZ>> names_of(NminDeltaZ) { return kNminDeltaZNames; }

struct NminSpec {
  NminVariant variant = NminVariant::all;
  double p = 0.9;       // explorable probability
  double epsilon = 50;  // resolution of eq. (102)
  double m = 1.5;       // sigma_2 = sigma_3 / m
  NminNoise estimator = NminNoise::detrended;
  NminDeltaZ delta_z = NminDeltaZ::step_gradient;
};

// `strategy.groups:` how many groups a switching swarm holds at once. many (the default): any
// agent whose switching condition fires asks its free neighbours, so several groups can run side
// by side (Alg. 6.3.1), each dissolving on its own SNR condition; one: no agent asks while a peer
// cooperates, the thesis's runs of Sec. 6.3 (one group per trial), kept selectable.
enum class Groups { one, many };
inline constexpr Named<Groups> kGroupsNames[] = {{Groups::one, "one"}, {Groups::many, "many"}};
constexpr std::span<const Named<Groups>> names_of(Groups) { return kGroupsNames; }

// `filter:` the cooperative group's filter (eq. (53)): Kalman, or H-infinity with `gamma`.
enum class Filter { kalman, hinf };
inline constexpr Named<Filter> kFilterNames[] = {{Filter::kalman, "kalman"}, {Filter::hinf, "hinf"}};
constexpr std::span<const Named<Filter>> names_of(Filter) { return kFilterNames; }

struct SwitchingParams {
  // Razumikhin switch (Alg. 6.1.4); simplified = the rho = epsilon = 0 form of Sec. 6.3.1.
  int memory = 20;  // r
  double rho = 0.0;
  double epsilon = 0.0;
  double z_min = 0.0;
  bool simplified = true;
  int request_delay = 0;  // steps from the request to the first cooperative step
  Groups groups = Groups::many;
  // SNR back-switch (Alg. 6.2.1).
  bool switch_back = true;
  double mu = 1.3;
  int r_c = 20;         // reference at T_s + r_c
  int snr_memory = 20;  // r of eq. (99)
  // Cooperative filter and formation (eq. (53), Ch. IV).
  Filter filter = Filter::kalman;
  double gamma = 3.0;
  double q = 1.0, w = 0.01, v = 0.01, p0 = 1.0;  // Q = q I, W = w I, V = v I, P_0 = p0 I
  double radius = 0.2;                           // a
  double step = 0.5;                             // delta_1 of the group centre
  double formation_gain = 1.0;
  NminSpec nmin;  // Alg. 6.3.1: who answers the call
};

// Fish-school gradient-free seeking (Sec. 5.3): fish_two, fish_nonrigid, fish_rigid.
struct FishSpec {
  double k = 1e-4;        // eq. (54)
  double c = 0.02;        // C of eq. (54)
  double kp = 1.0;        // eq. (55)-(56), (77)
  double kd = 1.0;        // eq. (85), rigid only
  double spacing = 0.2;   // a
  double epsilon1 = 0.0;  // circular motion below this perpendicular speed (fish_two)
  double epsilon_back = 0.0;
  double y_offset = 0.0;
  double max_speed = 0.0;  // 0 = unlimited (agents.max_step still applies per step)
};

// Bearings-only target tracking (Sec. 6.4, swarm_tracking): `track_bearing`. The target is not
// a field: it is given here; the bearing noise is sigma_w (the scenario's `noise:` is unused).
struct TargetSpec {
  Vec3 position = Vec3(3.0, 3.0, 0.0);
  Vec3 velocity = Vec3(0.1, 0.0, 0.0);  // per second; the thesis's target speed is 0.1
  double turn_rate = 0.0;               // rad/s (0 = constant velocity, Sec. 6.4.1)
};
struct TrackSpec {
  // One or more targets (`target:`, or `targets:` as a list). Group g (agents g*group_size ..)
  // tracks target g mod targets.size(); groups merge only with groups of the same target.
  std::vector<TargetSpec> targets{TargetSpec{}};
  // The target that agent `agent`'s group tracks (from the start of the run).
  int target_of_agent(int agent) const { return (agent / group_size) % static_cast<int>(targets.size()); }
  double sigma_w = 0.4;  // bearing noise std, rad (Sec. 6.4.5)
  double sigma_v = 0.2;  // process noise of the filter's constant-velocity model (Sec. 6.4.5)
  int group_size = 2;    // agents per group at k = 0 (Alg. 6.4.1: pairs)
  bool merge = false;    // Alg. 6.4.1: groups merge into one when the cost condition fails
  int memory = 10;       // r of Alg. 6.4.1
  double k1 = 0.0, k2 = 1.0;
  bool as_printed = false;                       // S5 as printed (see swarm/tracking/tracking.hpp)
  double speed = 0.0;                            // group speed v of eq. (119), per second; 0 = the target's speed
  double cost_weight = 1.0;                      // M = cost_weight I of eq. (117)
  double p0_position = 4.0, p0_velocity = 0.04;  // initial EKF covariance (diagonal)
};

// 3D level-surface curve tracking (Ch. VII, swarm_surface): `surface_curve`.
struct SurfaceCurveSpec {
  double level = 20.0;                       // C
  double speed = 0.05;                       // length per step of the formation centre (unit speed x dt)
  double mu = 1.0;                           // mu of eq. (130)
  double level_gain = 0.05;                  // f(z) = level_gain (z - C) (assumptions B1-B2)
  double side = 0.6;                         // distance between the in-plane agents (Sec. 7.4)
  double normal_offset = 0.3;                // distance of agents N-2, N-1 from the centre along n
  double orientation = 0.39269908169872414;  // pi/8 off the principal direction (Sec. 7.4)
  double smoothing = 0.02;                   // weight of a new relative reading in each agent's running mean
  double q = 1e-4, w = 0.0;                  // Kalman V = q I; W = w I (0 = from the noise model)
  double p0 = 1.0;
  bool symmetric = true;            // in-plane agents equally spaced (Fig. 38)
  double start_direction_deg = 30;  // initial heading: degrees above the horizontal in the tangent plane
};

// `strategy.type`, in the order the docs list them. A new type adds an enumerator and its name
// here, a member to StrategySpec, a row to the parsers' table (scenario/src/strategy_section.cpp)
// and its class to the agent's registry.
enum class StrategyType {
  gradient,
  switching,
  cooperative,
  fish_two,
  fish_nonrigid,
  fish_rigid,
  track_bearing,
  surface_curve
};
inline constexpr Named<StrategyType> kStrategyTypeNames[] = {
    {StrategyType::gradient, "gradient"},           {StrategyType::switching, "switching"},
    {StrategyType::cooperative, "cooperative"},     {StrategyType::fish_two, "fish_two"},
    {StrategyType::fish_nonrigid, "fish_nonrigid"}, {StrategyType::fish_rigid, "fish_rigid"},
    {StrategyType::track_bearing, "track_bearing"}, {StrategyType::surface_curve, "surface_curve"},
};
constexpr std::span<const Named<StrategyType>> names_of(StrategyType) { return kStrategyTypeNames; }
// The fish schools of Sec. 5.3.
constexpr bool is_fish(StrategyType t) {
  return t == StrategyType::fish_two || t == StrategyType::fish_nonrigid || t == StrategyType::fish_rigid;
}
// A mission of its own (Sec. 6.4, Ch. VII) rather than source seeking: its figures are not the
// steps to a source.
constexpr bool is_mission(StrategyType t) {
  return t == StrategyType::track_bearing || t == StrategyType::surface_curve;
}

// One struct per strategy type.
struct StrategySpec {
  StrategyType type = StrategyType::gradient;
  GradientParams gradient;    // gradient, and the individual phase of switching
  SwitchingParams switching;  // switching, cooperative
  FishSpec fish;              // fish_*
  TrackSpec track;            // track_bearing
  SurfaceCurveSpec surface;   // surface_curve
};
// The strategy types' names, in the order the docs list them.
inline std::vector<std::string> strategy_types() { return enum_names<StrategyType>(); }

// `clock.start`: what the world's first step waits for, besides the gates every run has (the
// recorder's, the outside observers'). present: every agent's first pose. met: also every
// agent's word that it has seen every other agent's pose (its agent_ready event), up to the start
// timeout, so that no discovery traffic is left for the stepping (swarm bench (c) and (e)).
enum class StartWhen { present, met };
inline constexpr Named<StartWhen> kStartWhenNames[] = {{StartWhen::present, "present"}, {StartWhen::met, "met"}};
constexpr std::span<const Named<StartWhen>> names_of(StartWhen) { return kStartWhenNames; }

struct ClockSpec {
  bool lockstep = true;
  StartWhen start = StartWhen::present;
  double dt = 0.1;            // s per step
  double rate_hz = 10;        // wall-clock mode
  double step_timeout_s = 5;  // lock-step: a silent agent is declared dead after this
};

struct StopSpec {
  std::uint64_t max_steps = 500;
  std::optional<double> value_tolerance;     // |z(r) - z_min| < eta
  std::optional<double> distance_tolerance;  // distance to nearest source
  bool require_all = false;                  // any agent (false) or every agent (true)
};

// `observers:` the world's first step waits until `count` DDS participants from outside the run
// (not its agents, field service, recorder or launcher) read its poses and are matched by the
// world's own writers, at most `timeout_s` (docs/INTEROP.md, "Joining from the start";
// `swarm run --observers N` sets count).
struct ObserversSpec {
  int count = 0;
  double timeout_s = 30.0;
};
inline constexpr int kMaxObservers = 64;
inline constexpr double kMaxObserverTimeoutS = 3600.0;

// `security:` the run's DDS wire: plain, or DDS Security with a run CA and per-process
// permissions (docs/SECURITY.md, "Secure mode"; `swarm run --secure` sets it too).
enum class Security { plain, secure };
inline constexpr Named<Security> kSecurityNames[] = {{Security::plain, "plain"}, {Security::secure, "secure"}};
constexpr std::span<const Named<Security>> names_of(Security) { return kSecurityNames; }

// `dds: {naming: ros2}`: the names of the run's topics and types on the wire. swarm: "swarm/pose",
// "swarm::msg::Pose". ros2: ROS 2's ("rt/swarm/pose", "swarm_msgs::msg::dds_::Pose_"), with ROS 2
// standard-message mirrors, so that ROS 2 tools see the run (docs/INTEROP.md, "ROS 2";
// `swarm run --ros2` sets it too).
enum class DdsNaming { swarm, ros2 };
inline constexpr Named<DdsNaming> kDdsNamingNames[] = {{DdsNaming::swarm, "swarm"}, {DdsNaming::ros2, "ros2"}};
constexpr std::span<const Named<DdsNaming>> names_of(DdsNaming) { return kDdsNamingNames; }
struct DdsSpec {
  DdsNaming naming = DdsNaming::swarm;
};

// `on_agent_exit:` what the run does when an agent process exits before the end: go on without
// it ("continue") or stop the run ("abort").
enum class OnAgentExit { keep_running, abort };
inline constexpr Named<OnAgentExit> kOnAgentExitNames[] = {{OnAgentExit::keep_running, "continue"},
                                                           {OnAgentExit::abort, "abort"}};
constexpr std::span<const Named<OnAgentExit>> names_of(OnAgentExit) { return kOnAgentExitNames; }

struct Scenario {
  std::string name, description, source_path, text;
  std::uint64_t seed = 1;
  field::WorldSpec world;
  AgentsSpec agents;
  StrategySpec strategy;
  ClockSpec clock;
  StopSpec stop;
  OnAgentExit on_agent_exit = OnAgentExit::keep_running;
  Security security = Security::plain;
  ObserversSpec observers;
  DdsSpec dds;
  std::vector<faults::Fault> faults;         // `faults:` (docs/FAULTS.md)
  std::vector<faults::ScriptedHelp> script;  // `script:` scripted requests for help
};

// A rejected scenario. what() = "FILE:LINE: KEY: MESSAGE" (line 1-based; ":LINE" left out when
// line == 0, "KEY: " left out when key is empty). A file with several errors gives one
// ScenarioError holding them all: what() has one line each, file() .. message() are the first's.
// Here, not in the parser, because the libraries that run a scenario reject what they cannot
// run with it too (agent::config_from_scenario), and every process's main catches it (exit 2).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string message)
      : std::runtime_error(format(file, line, key, message)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)),
        message_(std::move(message)) {}
  explicit ScenarioError(const std::vector<ScenarioError>& errors)  // at least one
      : std::runtime_error(joined(errors)),
        file_(errors.at(0).file()),
        line_(errors.at(0).line()),
        key_(errors.at(0).key()),
        message_(errors.at(0).message()),
        all_(errors) {}
  // Every error, in the file's order (this one alone when it holds no list).
  std::vector<ScenarioError> errors() const { return all_.empty() ? std::vector<ScenarioError>{*this} : all_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key, const std::string& message) {
    std::string out = file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!key.empty()) out += key + ": ";
    return out + message;
  }
  static std::string joined(const std::vector<ScenarioError>& errors) {
    std::string out;
    for (const auto& e : errors) out += (out.empty() ? "" : "\n") + std::string(e.what());
    return out;
  }

  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
  std::vector<ScenarioError> all_;  // empty for a single error
};

// Start positions of `count` agents: the first `count` explicit positions (ScenarioError if
// there are fewer), else uniform in the region, deterministic from the scenario's seed (agent
// i's start depends only on (seed, i)).
inline std::vector<Vec3> start_positions(const Scenario& s, int count) {
  if (count < 1) throw ScenarioError(s.source_path, 0, "agents.count", "need at least one agent");
  std::vector<Vec3> out;
  if (!s.agents.positions.empty()) {
    if (static_cast<std::size_t>(count) > s.agents.positions.size())
      throw ScenarioError(
          s.source_path, 0, "agents.positions",
          std::to_string(count) + " agents but only " + std::to_string(s.agents.positions.size()) + " positions given");
    out.assign(s.agents.positions.begin(), s.agents.positions.begin() + count);
    return out;
  }
  constexpr std::uint64_t kStartStream = 0x5354415254ULL;  // "START"
  for (int i = 0; i < count; ++i) {
    Rng rng(derive_seed(s.seed, {kStartStream, static_cast<std::uint64_t>(i)}));
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(s.agents.region_min[k], s.agents.region_max[k]);
    out.push_back(p);
  }
  return out;
}

}  // namespace swarm::scenario
