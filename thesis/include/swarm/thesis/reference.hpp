#pragma once
// The thesis's reference results (its own runs, MISSION.md "reference results") and the
// tolerance each of swarm's reproductions is held to: the one place these figures live.
// `swarm reproduce` puts swarm's figures beside them; the strategy, tracking and surface tests
// take their thresholds from here. Pure data, no dependencies.
//
// An experiment is one shipped scenario (scenarios/thesis-*.yaml); each check is one figure of
// it: what the thesis reports ("k = 16"), the metric swarm computes for it over a sweep's
// episodes (the median, unless the metric is a rate) or from the one multi-process run of the
// scenario's own seed, and the range [lo, hi] that passes. Where an erratum of the thesis or a
// variant of the scenario changes the number, `note` says which.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::thesis {

enum class Metric {
  SuccessRate,          // fraction of episodes that reached the source (stop tolerance)
  StepsToSource,        // steps of the episodes that reached it
  FirstCooperation,     // step of the first switch to cooperation, over the episodes that switched
  NeverCooperates,      // fraction of episodes without a switch to cooperation
  FirstBackSwitch,      // step of the first switch back to individual, over the episodes that did
  CooperationSwitches,  // number of switches to cooperation per episode
  FirstGroupSize,       // size of the first group the group-formation service committed
  FinalDistance,        // track_bearing: group-target distance at the last step
  EstimateError,        // track_bearing: mean |estimate - target| over the second half
  MergedRate,           // track_bearing: fraction of episodes in which the pairs merged
  FirstMergeStep,       // track_bearing: step of the first merge
  EstimatedSpeed,       // track_bearing: the first group's estimated target speed, mean over the last 100 steps
  DirectionErrorDeg,    // surface_curve: a run's median |principal-direction error| (2nd half), degrees
  WithinTwentyDeg,      // surface_curve: a run's fraction of steps within +-20 degrees (2nd half)
  LevelError,           // surface_curve: a run's median |z(r_c) - C| (2nd half)
};

// Where a check's value comes from.
enum class Source {
  Sweep,  // the in-process episodes of seeds 1..N: the median (or the rate) over them
  Run,    // the one real multi-process `swarm run` of the scenario's own seed
};

struct Check {
  Metric metric = Metric::SuccessRate;
  Source source = Source::Sweep;
  std::string thesis;  // the thesis's figure as it reports it
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::string note;            // the erratum or variant that changes the number ("" if none)
  bool informational = false;  // reported beside the thesis, not held to a tolerance
  // The thesis's own number where it prints one (a step, a count, a group size), NaN otherwise:
  // the many-seed tests hold swarm's median to it (tests/sim/thesis_figures_test.cpp).
  double figure = std::numeric_limits<double>::quiet_NaN();
};

// A thesis figure and the picture of swarm's that corresponds to it: a picture of the report
// library (swarm report / swarm run), by its base name ("trajectories", "snr", "tracking_paths").
struct Figure {
  std::string thesis;   // "Fig. 8"
  std::string picture;  // report picture base name
  std::string caption;  // what the thesis's figure shows
};

struct Experiment {
  std::string id;        // "6.3.1-r5": the section and the variant
  std::string section;   // "6.3.1"
  std::string scenario;  // the shipped scenario's name
  std::string title;     // one line: what the experiment is
  std::vector<Check> checks;
  std::vector<Figure> figures;
};

// Every thesis experiment, in the thesis's order.
const std::vector<Experiment>& experiments();
// The experiment of shipped scenario `scenario` (nullptr if none).
const Experiment* by_scenario(std::string_view scenario);
// The check of `metric` (first of that source) of experiment `id`; throws std::out_of_range.
const Check& check(std::string_view id, Metric metric, Source source = Source::Sweep);
// "steps to the source", "first switch to cooperation (step)", ...
std::string metric_name(Metric metric);
// True for the metrics that are fractions of episodes (shown as k/n and a percentage).
bool is_rate(Metric metric);
// True when `value` is within the check's range.
bool passes(const Check& check, double value);

}  // namespace swarm::thesis
