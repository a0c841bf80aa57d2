// What the pictures of a run share: the plot area, the group colours, where cooperation started
// and ended, and the marks of switches, cooperation and faults on every plot over steps.
#include <algorithm>
#include <set>

#include "run_figures.hpp"

namespace swarm::report {

namespace {
constexpr double kLeft = 80, kRight = 30, kTop = 50, kBottom = 60;
}  // namespace

Box plot_area(int w, int h) { return {kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom}; }

std::pair<std::vector<CoopPoint>, std::vector<CoopPoint>> coop_points(const RunData& r) {
  std::vector<CoopPoint> start, back;
  for (const auto& [g, es] : r.estimates) {
    if (es.empty()) continue;
    start.push_back({es.front().cx, es.front().cy, es.front().step});
    const auto it = r.group_info.find(g);
    if (it != r.group_info.end() && it->second.dissolved_step >= 0)
      back.push_back({es.back().cx, es.back().cy, es.back().step});
  }
  return {start, back};
}

std::map<std::int64_t, Rgb> group_colours(const RunData& r) {
  std::set<std::int64_t> ids;
  for (const auto& [g, info] : r.group_info) ids.insert(g);
  for (const auto& [a, ps] : r.poses)
    for (const auto& p : ps)
      if (p.group != 0) ids.insert(p.group);
  std::map<std::int64_t, Rgb> out;
  std::size_t i = 0;
  for (const auto g : ids) {
    if (i % 10 == 7) ++i;  // the palette's grey
    out[g] = palette(i++);
  }
  return out;
}

void event_marks(cairo_t* cr, const Axes& ax, const RunData& r) {
  cairo_save(cr);
  ax.clip(cr);
  const double dash[] = {5.0, 4.0};
  std::set<std::int64_t> steps;
  for (const auto& s : r.switches) steps.insert(s.step);
  set_color(cr, kSwitch, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, dash, 2, 0);
  for (auto k : steps) {
    cairo_move_to(cr, ax.X(static_cast<double>(k)), ax.py());
    cairo_line_to(cr, ax.X(static_cast<double>(k)), ax.py() + ax.ph());
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Where cooperation started (green) and went back to individual exploration (magenta): solid,
  // unlike the dashed requests.
  const auto [coop, back] = coop_points(r);
  cairo_set_line_width(cr, 1.6);
  for (const auto& [points, colour] : {std::pair{&coop, kCoop}, std::pair{&back, kBack}}) {
    set_color(cr, colour, 0.8);
    for (const auto& c : *points) {
      cairo_move_to(cr, ax.X(static_cast<double>(c.step)), ax.py());
      cairo_line_to(cr, ax.X(static_cast<double>(c.step)), ax.py() + ax.ph());
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  fault_marks(cr, ax, r.marks, [](std::int64_t k) { return static_cast<double>(k); });
}

void event_items(const RunData& r, Legend& items) {
  if (!r.switches.empty()) items.push_back({kSwitch, "request to cooperate", Glyph::Dashed});
  const auto [coop, back] = coop_points(r);
  if (!coop.empty()) items.push_back({kCoop, "cooperation starts"});
  if (!back.empty()) items.push_back({kBack, "back to individual"});
  fault_items(r.marks, items);
}

bool spans_decades(double lo, double hi) { return lo > 0 && hi / lo > 100; }

}  // namespace swarm::report
