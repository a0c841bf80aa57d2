#pragma once
// The table of bad scenario files: each must be rejected naming the file, the line and the key.
// tests/scenario/bad_files_test.cpp checks each; the scenario fuzzer (fuzz/) starts from them.

namespace swarm::scenario::testdata {

struct BadFile {
  const char* name;  // test name
  const char* yaml;
  int line;          // 1-based
  const char* key;   // dotted path
  const char* says;  // a fragment of the message
};

// Lines are counted from the first line of each string.
inline constexpr BadFile kBadFiles[] = {
    {"UnknownTopLevelKeySuggestsTheNearest",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 1]]}\n"
     "noize: {kind: none}\n",
     3, "noize", "did you mean 'noise'"},
    {"UnknownFieldKindListsTheValidOnes",
     "field:\n"
     "  kind: saddle\n"
     "agents: {positions: [[0, 0]]}\n",
     2, "field.kind", "valid: bowl, light, plume, cylinder3d, ellipsoid3d"},
    {"NegativeSigma",
     "field: {kind: bowl}\n"
     "noise:\n"
     "  kind: gaussian\n"
     "  sigma: -1\n"
     "agents: {positions: [[0, 0]]}\n",
     4, "noise.sigma", "must be >= 0"},
    {"NegativePercentInTheSchedule",
     "field: {kind: bowl}\n"
     "noise:\n"
     "  kind: relative\n"
     "  percent: 5\n"
     "  schedule:\n"
     "    - {from_step: 80, percent: 30}\n"
     "    - {from_step: 250, percent: -5}\n"
     "agents: {positions: [[0, 0]]}\n",
     7, "noise.schedule[1].percent", "must be >= 0"},
    {"NegativeRelativePercent",
     "field: {kind: bowl}\n"
     "noise: {kind: relative, percent: -5}\n"
     "agents: {positions: [[0, 0]]}\n",
     2, "noise.percent", "must be >= 0"},
    {"ScheduleStepsMustIncrease",
     "field: {kind: bowl}\n"
     "noise:\n"
     "  kind: relative\n"
     "  percent: 5\n"
     "  schedule:\n"
     "    - {from_step: 250, percent: 30}\n"
     "    - {from_step: 80, percent: 5}\n"
     "agents: {positions: [[0, 0]]}\n",
     7, "noise.schedule[1].from_step", "steps must increase"},
    {"ScheduleLevelKeyMustMatchTheNoiseKind",
     "field: {kind: bowl}\n"
     "noise:\n"
     "  kind: relative\n"
     "  percent: 5\n"
     "  schedule: [{from_step: 80, sigma: 30}]\n"
     "agents: {positions: [[0, 0]]}\n",
     5, "noise.schedule[0].sigma", "valid: from_step, percent"},
    {"UnknownNoiseKind",
     "field: {kind: bowl}\n"
     "noise: {kind: gauss, sigma: 1}\n"
     "agents: {positions: [[0, 0]]}\n",
     2, "noise.kind", "did you mean 'gaussian'"},
    {"RequiredNoiseLevelMissing",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "noise:\n"
     "  kind: uniform\n",
     4, "noise.half_width", "required"},
    {"NonFiniteNumber",
     "field: {kind: bowl}\n"
     "noise: {kind: gaussian, sigma: .inf}\n"
     "agents: {positions: [[0, 0]]}\n",
     2, "noise.sigma", "expected a number"},
    {"DropProbabilityAboveOne",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency:\n"
     "  kind: constant\n"
     "  ms: 2\n"
     "  drop: 1.5\n",
     6, "latency.drop", "in [0, 1]"},
    {"NegativeDropProbability",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: none, drop: -0.1}\n",
     3, "latency.drop", "in [0, 1]"},
    {"UnknownLatencyKindListsTheValidOnes",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: gaussian, ms: 3}\n",
     3, "latency.kind", "valid: none, constant, uniform, normal, lognormal, pareto"},
    {"LatencyParameterOfAnotherKind",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency:\n"
     "  kind: constant\n"
     "  ms: 1\n"
     "  median_ms: 5\n",
     6, "latency.median_ms", "valid: kind, steps, drop, cap_ms, ms"},
    {"RequiredLatencyParameterMissing",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: lognormal, sigma: 0.5}\n",
     3, "latency.median_ms", "required"},
    {"UniformLatencyMaxBelowMin",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency:\n"
     "  kind: uniform\n"
     "  min_ms: 5\n"
     "  max_ms: 1\n",
     6, "latency.max_ms", "must be >= min_ms"},
    {"NegativeLatencySteps",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: constant, ms: 1,\n"
     "          steps: -1}\n",
     4, "latency.steps", "expected a whole number"},
    {"AgentCountBelowOne",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  region: {min: [0, 0], max: [1, 1]}\n"
     "  count: 0\n",
     4, "agents.count", "must be >= 1"},
    {"AgentCountNotANumber",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: three\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count", "expected a whole number"},
    {"MoreAgentsThanPositions",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  positions: [[0, 0], [1, 1]]\n"
     "  count: 3\n",
     4, "agents.count", "only 2 positions"},
    {"AgentsWithoutStarts",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 3\n",
     3, "agents", "positions"},
    {"AgentsWithBothPositionsAndRegion",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  positions: [[0, 0]]\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     4, "agents.region", "not both"},
    {"RegionMinAboveMax",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  region:\n"
     "    min: [0, 5]\n"
     "    max: [3, 3]\n",
     5, "agents.region.max", "coordinate 1"},
    {"ThreeDimensionalPositionInATwoDimensionalField",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  positions:\n"
     "    - [0, 0]\n"
     "    - [1, 1, 1]\n",
     5, "agents.positions[1]", "expected 2 coordinates"},
    {"TwoDimensionalCenterInAThreeDimensionalField",
     "field:\n"
     "  kind: ellipsoid3d\n"
     "  center: [0, 0]\n"
     "agents: {positions: [[4.3, 0, 0]]}\n",
     3, "field.center", "expected 3 coordinates"},
    {"CoordinateNotANumber",
     "field: {kind: bowl, center: [10, ten]}\n"
     "agents: {positions: [[0, 0]]}\n",
     1, "field.center[1]", "expected a number"},
    {"NonPositiveLightScale",
     "field:\n"
     "  kind: light\n"
     "  scale: -1\n"
     "agents: {positions: [[0, 0]]}\n",
     3, "field.scale", "must be > 0"},
    {"PlumeSourceWithoutPosition",
     "field:\n"
     "  kind: plume\n"
     "  sources:\n"
     "    - {amplitude: 3}\n"
     "agents: {positions: [[0, 0]]}\n",
     4, "field.sources[0].position", "required"},
    {"BowlKeyInALightField",
     "field:\n"
     "  kind: light\n"
     "  weights: [1, 2]\n"
     "agents: {positions: [[0, 0]]}\n",
     3, "field.weights", "valid: kind, source, scale, max"},
    {"MissingFieldSection",
     "seed: 3\n"
     "agents: {positions: [[0, 0]]}\n",
     1, "field", "required section missing"},
    {"SectionThatIsNotAMapping",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "noise: 5\n",
     3, "noise", "expected a mapping"},
    {"ZeroMaxSteps",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "stop: {max_steps: 0}\n",
     3, "stop.max_steps", "must be in [1, 10000000], got 0"},
    {"NegativeDistanceTolerance",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "stop:\n"
     "  distance_tolerance: -0.5\n",
     4, "stop.distance_tolerance", "must be > 0"},
    {"UnknownStopRequirement",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "stop: {require: most}\n",
     3, "stop.require", "valid: any, all"},
    {"ZeroTimeStep",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock:\n"
     "  mode: lockstep\n"
     "  dt: 0\n",
     5, "clock.dt", "must be in (0, 60], got 0"},
    {"UnknownClockMode",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock: {mode: realtime}\n",
     3, "clock.mode", "valid: lockstep, wallclock"},
    {"UnknownStrategyType",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "strategy: {type: fish}\n",
     3, "strategy.type", "valid: gradient"},
    {"MisspelledStrategyParameter",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "strategy:\n"
     "  type: gradient\n"
     "  stepp: 0.5\n",
     5, "strategy.stepp", "did you mean 'step'"},
    {"SwitchingFilterMustBeKalmanOrHinf",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  filter: particle\n",
     5, "strategy.filter", "valid: kalman, hinf"},
    {"SwitchingMuMustExceedOne",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy: {type: switching,\n"
     "           mu: 0.9}\n",
     4, "strategy.mu", "must be > 1"},
    {"SwitchingMemoryMustBePositive",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  memory: 0\n",
     5, "strategy.memory", "must be in [1, 100000], got 0"},
    {"SimplifiedRazumikhinRefusesRho",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  rho: 0.1\n"
     "  simplified: true\n",
     6, "strategy.simplified", "rho = epsilon = 0"},
    {"NminProbabilityOutsideZeroOne",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  nmin:\n"
     "    variant: thesis\n"
     "    p: 1\n",
     7, "strategy.nmin.p", "(0, 1)"},
    {"UnknownNminVariant",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  nmin: {variant: thesys}\n",
     5, "strategy.nmin.variant", "did you mean 'thesis'"},
    {"CooperativeHasNoRazumikhinMemory",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: cooperative\n"
     "  memory: 5\n",
     5, "strategy.memory", "unknown"},
    {"CooperativeNeedsThreeAgents",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: cooperative\n",
     4, "strategy.type", "at least 3 agents"},
    {"FishPairNeedsTwoAgents",
     "field: {kind: light}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: fish_two\n",
     4, "strategy.type", "exactly 2 agents"},
    {"FishGainMustBePositive",
     "field: {kind: light}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: fish_two\n"
     "  k: -1\n",
     5, "strategy.k", "must be > 0"},
    {"RigidGainOnlyForTheRigidDesign",
     "field: {kind: light}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: fish_nonrigid\n"
     "  kd: 1\n",
     5, "strategy.kd", "unknown"},
    {"EpsilonBackBelowEpsilon1",
     "field: {kind: light}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: fish_two\n"
     "  epsilon1: 0.1\n"
     "  epsilon_back: 0.05\n",
     6, "strategy.epsilon_back", "must be >= epsilon1"},
    {"UnknownMotionModel",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  positions: [[0, 0]]\n"
     "  motion: unicycl\n",
     4, "agents.motion", "did you mean 'unicycle'"},
    {"TurnRateWithoutUnicycle",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  positions: [[0, 0]]\n"
     "  max_turn_rate: 0.3\n",
     4, "agents.max_turn_rate", "unicycle"},
    {"UnknownAgentExitPolicy",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "on_agent_exit: explode\n",
     3, "on_agent_exit", "valid: continue, abort"},
    // Every enum of swarm_config names its words when a file's word is none of them.
    {"UnknownStrategyTypeListsEveryType",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "strategy: {type: levitate}\n",
     3, "strategy.type",
     "valid: gradient, switching, cooperative, fish_two, fish_nonrigid, fish_rigid, track_bearing, surface_curve"},
    {"UnknownMotionModelListsTheModels",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]], motion: tank}\n",
     2, "agents.motion", "valid: single_integrator, unicycle"},
    {"UnknownNminEstimator",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  nmin: {estimator: median}\n",
     5, "strategy.nmin.estimator", "valid: detrended, sample"},
    {"UnknownNminDeltaZ",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  nmin: {delta_z: guess}\n",
     5, "strategy.nmin.delta_z", "valid: step_gradient, reading_difference, difference_rms"},
    {"UnknownGroupPolicy",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy: {type: switching, groups: two}\n",
     3, "strategy.groups", "valid: one, many"},
    {"UnknownSecurityMode",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "security: signed\n",
     3, "security", "valid: plain, secure"},
    {"UnknownDdsNaming",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "dds: {naming: ros1}\n",
     3, "dds.naming", "valid: swarm, ros2"},
    {"NegativeSeed",
     "seed: -3\n"
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n",
     1, "seed", "expected a whole number"},
    {"KeyGivenTwice",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "seed: 1\n"
     "seed: 2\n",
     4, "seed", "given twice"},
    {"EmptyValueIsReportedOnItsKeysLine",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "noise:\n"
     "  kind: gaussian\n"
     "  sigma:\n",
     5, "noise.sigma", "expected a number, got nothing"},
    {"EmptySection",
     "field:\n"
     "agents: {positions: [[0, 0]]}\n",
     1, "field", "expected a mapping of keys, got nothing"},
    {"FractionalAgentCount",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 2.5\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count", "expected a whole number"},
    {"TrackingWithBothTargetAndTargets",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  target: {position: [3, 4]}\n"
     "  targets: [{position: [3, 4]}]\n",
     6, "strategy.targets", "either target (one) or targets (a list), not both"},
    {"TrackingWithAnEmptyTargetList",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  targets: []\n",
     5, "strategy.targets", "a list of 1 to 16 targets"},
    {"TrackingTargetWithAnUnknownKey",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  targets:\n"
     "    - {position: [3, 4]}\n"
     "    - {position: [3, 4], speed: 2}\n",
     7, "strategy.targets[1].speed", "unknown key 'speed'"},
    {"MoreTargetsThanGroups",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  targets: [{position: [3, 4]}, {position: [-3, 4]}]\n",
     5, "strategy.targets", "2 targets for 1 groups: every target needs a group"},
    {"MergingWithOneGroupPerTarget",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [2, 0], [3, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  targets: [{position: [3, 4]}, {position: [-3, 4]}]\n"
     "  merge: true\n",
     6, "strategy.merge", "merging needs two groups on one target (2 groups for 2 targets)"},
    {"YamlSyntaxError",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]\n"
     "seed: 1\n",
     3, "(yaml)", ""},
    // Values that parse but that no run can execute (a range per key, docs/SCENARIOS.md "Ranges").
    {"MemoryOfTwoToTheSixtyFourMinusOne",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  memory: 18446744073709551615\n",
     5, "strategy.memory", "must be in [1, 100000], got 18446744073709551615"},
    {"MemoryBeyondSixtyFourBits",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  memory: 99999999999999999999999\n",
     5, "strategy.memory", "must be in [1, 100000]"},
    {"ReferenceStepBeyondTheWindowRange",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  r_c: 100001\n",
     5, "strategy.r_c", "must be in [0, 100000]"},
    {"RequestDelayOfAMillionSteps",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
     "strategy:\n"
     "  type: switching\n"
     "  request_delay: 1000000\n",
     5, "strategy.request_delay", "must be in [0, 100000]"},
    {"TrackingMemoryBeyondTheWindowRange",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0], [1, 0]]}\n"
     "strategy:\n"
     "  type: track_bearing\n"
     "  memory: 4294967297\n",
     5, "strategy.memory", "must be in [1, 100000]"},
    {"TimeStepOfTenToTheThreeHundred",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock:\n"
     "  dt: 1e300\n",
     4, "clock.dt", "must be in (0, 60], got 1e300"},
    {"WallClockRateAboveAKilohertz",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock: {mode: wallclock, rate_hz: 1e6}\n",
     3, "clock.rate_hz", "must be in [0.01, 1000]"},
    {"WallClockRateOfAStepPerCentury",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock: {mode: wallclock, rate_hz: 3e-10}\n",
     3, "clock.rate_hz", "must be in [0.01, 1000]"},
    {"StepTimeoutOfAMicrosecond",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "clock: {step_timeout_s: 1e-6}\n",
     3, "clock.step_timeout_s", "must be in [0.1, 3600]"},
    {"MaxStepsBeyondWhatARunCanTake",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "stop: {max_steps: 18446744073709551615}\n",
     3, "stop.max_steps", "must be in [1, 10000000]"},
    {"LatencyOfElevenDays",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: constant, ms: 1e9}\n",
     3, "latency.ms", "must be in [0, 60000]"},
    {"LatencyCapBeyondAMinute",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: pareto, scale_ms: 5, alpha: 2, cap_ms: 1e12}\n",
     3, "latency.cap_ms", "must be in [0, 60000]"},
    {"LatencyStepsBeyondTheWindowRange",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "latency: {kind: none, steps: 1000000}\n",
     3, "latency.steps", "must be in [0, 100000]"},
    {"MoreAgentsThanADdsDomainHolds",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 100000\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count", "at most 247 agents (a DDS domain holds 250 participants"},
    {"OneAgentMoreThanADdsDomainHolds",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 248\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count", "at most 247 agents"},
    // Pack mode (agents.per_process): K agents to a process, 1 to 1000, and the processes must fit
    // in a DDS domain.
    {"PackSizeZero",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 4\n"
     "  per_process: 0\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     4, "agents.per_process", "must be in [1, 1000], got 0"},
    {"PackSizeNegative",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 4\n"
     "  per_process: -2\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     4, "agents.per_process", "expected a whole number in [1, 1000], got '-2'"},
    {"PackSizeNotAWholeNumber",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 4\n"
     "  per_process: 2.5\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     4, "agents.per_process", "expected a whole number in [1, 1000], got '2.5'"},
    {"PackSizeAboveTheLimit",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 4\n"
     "  per_process: 1001\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     4, "agents.per_process", "must be in [1, 1000], got 1001"},
    {"MorePacksThanADdsDomainHolds",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 495\n"
     "  per_process: 2\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count",
     "at most 494 agents with agents.per_process 2 (247 processes of 2 agents: a DDS domain holds 250 "
     "participants), got 495"},
    {"MorePackedAgentsThanPackModeTakes",
     "field: {kind: bowl}\n"
     "agents:\n"
     "  count: 10001\n"
     "  per_process: 100\n"
     "  region: {min: [0, 0], max: [1, 1]}\n",
     3, "agents.count", "at most 10000 agents in pack mode (agents.per_process 100), got 10001"},
    {"ASecondYamlDocument",
     "field: {kind: bowl}\n"
     "agents: {positions: [[0, 0]]}\n"
     "---\n"
     "seed: 2\n",
     4, "(yaml)", "a scenario is one YAML document"},
    {"DocumentThatIsNotAMapping",
     "- field\n"
     "- agents\n",
     1, "(document)", "expected a mapping"},
};

}  // namespace swarm::scenario::testdata
