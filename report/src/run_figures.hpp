#pragma once
// The pictures of a recorded run that make_report draws (report.hpp lists them), one file per
// figure family: trajectories.cpp (the trajectory map), step_series.cpp (readings, covariance, SNR
// and a school's spacing over steps), group_timeline.cpp (who was in which group); run_marks.cpp
// holds what they share (the plot area, the group colours, the marks of switches, cooperation and
// faults on every plot over steps); summary.cpp the summary of the run.
#include <cairo.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "plot.hpp"
#include "run_data.hpp"
#include "swarm/field/field.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::report {

// The plot area of a w x h picture (margins for the title, the ticks and the axis labels).
Box plot_area(int w, int h);

// Where each group's cooperation started (its centre at its first estimate) and ended (at its
// last, when it dissolved or the run ended in cooperation).
struct CoopPoint {
  double x, y;
  std::int64_t step;
};
std::pair<std::vector<CoopPoint>, std::vector<CoopPoint>> coop_points(const RunData& r);

inline constexpr Rgb kRequest{0.1, 0.1, 0.1}, kCoop{0.05, 0.45, 0.1}, kBack{0.75, 0.1, 0.55}, kSource{0.85, 0.05, 0.05};
// Individual exploration on the trajectory map of a run with groups.
inline constexpr Rgb kIndividual{0.6, 0.6, 0.6};
// A switch (request to cooperate) on a plot over steps.
inline constexpr Rgb kSwitch{0.8, 0.1, 0.1};

// One colour per group, in the groups' id order, never the grey of individual exploration: the
// same in the trajectory map, the group timeline and the SNR and covariance plots.
std::map<std::int64_t, Rgb> group_colours(const RunData& r);

// The faults (shaded windows, dashed lines for instants, each labelled), the requests to
// cooperate (thin red dashes) and the switches (solid lines) of the run, over a plot whose x axis
// is the step.
void event_marks(cairo_t* cr, const Axes& ax, const RunData& r);
// The legend lines of event_marks.
void event_items(const RunData& r, Legend& items);

// A log axis when positive values span more than two decades.
bool spans_decades(double lo, double hi);

// Who was in which group from when to when: per agent, the runs of steps whose poses carry the
// same group id (Pose.group_id; 0: in no group), in step order.
struct Membership {
  std::int64_t agent = 0, group = 0, from = 0, to = 0;
};
std::vector<Membership> memberships(const RunData& r);

// Trajectories over the field's contour map (x-y plane; 3D fields drawn without the map and
// without sources: the level-surface mission has none to find).
void draw_trajectories(cairo_t* cr, int w, int h, const RunData& r, const field::Field* f);
// Each agent's readings and each group's filtered value over steps; switches and faults marked.
void draw_readings(cairo_t* cr, int w, int h, const RunData& r);
// One series per group over steps: covariance trace (trace) or SNR, with the back-switch threshold
// of a switching run (sp).
void draw_group_series(cairo_t* cr, int w, int h, const RunData& r, bool trace, const scenario::SwitchingParams* sp);
// Fig. 10: the spacing of neighbouring agents along the school's line q over steps (the agents
// stand in id order along the line, Sec. 5.3; q of a pair is the unit vector through its outer
// neighbours, as the strategy takes it locally), with the spacing a the school keeps.
void draw_spacing(cairo_t* cr, int w, int h, const RunData& r, double a);
// The group timeline: one row per agent, a bar per stretch of steps it spent in a group, in the
// group's colour (the same as in the trajectory map and the SNR and covariance plots), faults
// marked, and on the row of each group's lowest member why it formed (above its bar's start) and
// why it dissolved (below its bar's end), as the group announced it.
void draw_group_timeline(cairo_t* cr, int w, int h, const RunData& r);

// The summary of a run (summary.json; f the run's field, when it could be built) and its text
// (summary.txt, with the pictures written).
nlohmann::json summarise(const RunData& r, const field::Field* f);
std::string text_of(const nlohmann::json& s, const std::vector<std::string>& pictures);

}  // namespace swarm::report
