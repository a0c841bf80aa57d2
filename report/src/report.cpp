// make_report: the pictures of a recorded run (the thesis's Fig. 12-27 kinds) and its summary.
#include "swarm/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "plot.hpp"
#include "run_data.hpp"
#include "surface_run.hpp"
#include "swarm/field/field.hpp"
#include "swarm/recorder/integrity.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/scenario/scenario.hpp"
#include "tracking_run.hpp"

namespace swarm::report {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kLeft = 80, kRight = 30, kTop = 50, kBottom = 60;

Box plot_area(int w, int h) { return {kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom}; }

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  bool empty() const { return !(x1 >= x0); }
};

std::unique_ptr<field::Field> field_of(const RunData& r, std::string& why) {
  if (r.scenario_text.empty()) {
    why = "no scenario text in the database";
    return nullptr;
  }
  try {
    return field::make_field(scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml").world.field);
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

// Equal scales over the bounds (padded 8%) in a pixel rectangle.
Axes equal_axes(const Box& a, const Bounds& b) {
  const double cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2;
  double sx = std::max(1e-6, (b.x1 - b.x0) * 1.16), sy = std::max(1e-6, (b.y1 - b.y0) * 1.16);
  if (sx / sy > a.w / a.h)
    sy = sx * a.h / a.w;
  else
    sx = sy * a.w / a.h;
  return Axes(a.x, a.y, a.w, a.h, cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2);
}

// Where each group's cooperation started (its centre at its first estimate) and ended (at its
// last, when it dissolved or the run ended in cooperation).
struct CoopPoint {
  double x, y;
  std::int64_t step;
};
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

constexpr Rgb kRequest{0.1, 0.1, 0.1}, kCoop{0.05, 0.45, 0.1}, kBack{0.75, 0.1, 0.55}, kSource{0.85, 0.05, 0.05};
// Individual exploration on the trajectory map of a run with groups.
constexpr Rgb kIndividual{0.6, 0.6, 0.6};

// One colour per group, in the groups' id order, never the grey of individual exploration: the
// same in the trajectory map, the group timeline and the SNR and covariance plots.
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

// An agent's path cut where its group changes: (group, points), in step order; a segment takes
// the group of the step it ends at.
std::vector<std::pair<std::int64_t, std::vector<std::pair<double, double>>>> group_runs(
    const std::vector<PosePoint>& ps) {
  std::vector<PosePoint> by_step(ps.begin(), ps.end());
  std::stable_sort(by_step.begin(), by_step.end(),
                   [](const PosePoint& a, const PosePoint& b) { return a.step < b.step; });
  std::vector<std::pair<std::int64_t, std::vector<std::pair<double, double>>>> out;
  for (std::size_t i = 0; i < by_step.size(); ++i) {
    const auto& p = by_step[i];
    if (out.empty() || out.back().first != p.group) {
      out.push_back({p.group, {}});
      if (i > 0) out.back().second.push_back({by_step[i - 1].x, by_step[i - 1].y});
    }
    out.back().second.push_back({p.x, p.y});
  }
  return out;
}

// Trajectories over the field's contour map (x-y plane; 3D fields drawn without the map and
// without sources: the level-surface mission has none to find).
void draw_trajectories(cairo_t* cr, int w, int h, const RunData& r, const field::Field* f) {
  const bool map = f && f->dims() == 2;
  Bounds b;
  Shapes data;
  for (const auto& [a, ps] : r.poses) {
    std::vector<double> xs, ys;
    for (const auto& p : ps) b.add(p.x, p.y), xs.push_back(p.x), ys.push_back(p.y);
    data.line(xs, ys);
    if (!ps.empty()) data.point(xs.front(), ys.front()), data.point(xs.back(), ys.back());
  }
  std::vector<field::Source> sources;
  if (map) sources = f->minima();
  for (const auto& s : sources) b.add(s.position.x(), s.position.y()), data.point(s.position.x(), s.position.y());
  for (const auto& s : r.switches) data.point(s.x, s.y);
  const auto [coop, back] = coop_points(r);
  for (const auto& c : coop) data.point(c.x, c.y);
  for (const auto& c : back) data.point(c.x, c.y);
  bool centres = false;
  for (const auto& [g, es] : r.estimates) {
    std::vector<double> xs, ys;
    for (const auto& e : es) xs.push_back(e.cx), ys.push_back(e.cy);
    data.line(xs, ys);
    centres = centres || es.size() > 1;
  }
  if (b.empty()) b = Bounds{0, 1, 0, 1};
  // Formations at intervals: members of a group at the same step joined in angular order.
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::pair<double, double>>> formation;  // (step, group)
  const std::int64_t every = std::max<std::int64_t>(1, r.max_step / 8);
  for (const auto& [a, ps] : r.poses)
    for (const auto& p : ps)
      if (p.group != 0 && p.step % every == 0) formation[{p.step, p.group}].push_back({p.x, p.y});
  std::erase_if(formation, [](const auto& kv) { return kv.second.size() < 2; });

  // A run with groups: each agent's path in the colour of the group it was in at each step, grey
  // while it explored alone; otherwise one colour per agent.
  const bool by_group = std::any_of(r.poses.begin(), r.poses.end(), [](const auto& kv) {
    return std::any_of(kv.second.begin(), kv.second.end(), [](const PosePoint& p) { return p.group != 0; });
  });
  const std::map<std::int64_t, Rgb> gc = by_group ? group_colours(r) : std::map<std::int64_t, Rgb>{};
  Legend items;
  std::size_t ci = 0;
  if (by_group) {
    std::set<std::int64_t> drawn;
    for (const auto& [a, ps] : r.poses)
      for (const auto& p : ps)
        if (p.group != 0) drawn.insert(p.group);
    constexpr std::size_t kMaxGroupItems = 8;
    std::size_t n = 0;
    for (const auto g : drawn)
      if (n++ < kMaxGroupItems) items.push_back({gc.at(g), r.group_name(g)});
    if (drawn.size() > kMaxGroupItems)
      items.push_back({{0.3, 0.3, 0.3}, "+" + std::to_string(drawn.size() - kMaxGroupItems) + " more groups"});
    items.push_back({kIndividual, "individual exploration"});
  } else {
    for (const auto& [a, ps] : r.poses) items.push_back({palette(ci++), "agent " + std::to_string(a)});
  }
  items.push_back({{0.1, 0.1, 0.1}, "start", Glyph::Circle});
  items.push_back({{0.1, 0.1, 0.1}, "end", Glyph::Dot});
  if (!sources.empty()) items.push_back({kSource, sources.size() == 1 ? "source" : "sources", Glyph::Star});
  if (!r.switches.empty()) items.push_back({kRequest, "request to cooperate", Glyph::Triangle});
  if (!coop.empty()) items.push_back({kCoop, "cooperation starts", Glyph::Square});
  if (!back.empty()) items.push_back({kBack, "back to individual", Glyph::Diamond});
  if (centres) items.push_back({{0, 0, 0}, "formation centre"});
  if (!formation.empty()) items.push_back({{0.1, 0.1, 0.1}, "formation", Glyph::Dashed});

  Box area = plot_area(w, h);
  Box bar{};
  if (map) {  // the colour bar at the right
    bar = {area.x + area.w - 16, area.y, 16, area.h};
    area.w -= 90;
  }
  const Placement pl = place_legend(cr, area, items, data, [&](const Box& a) { return equal_axes(a, b); });
  const Axes& ax = pl.axes;
  if (!map) ax.grid(cr);                                        // with a map, over the map
  if (map) bar = {area.x + area.w + 24, ax.py(), 16, ax.ph()};  // beside the plot, as tall as it
  cairo_save(cr);
  ax.clip(cr);
  if (map) {
    const int nx = 160, ny = std::max(20, static_cast<int>(160 * ax.ph() / ax.pw()));
    std::vector<double> g(static_cast<std::size_t>(nx) * ny);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = ax.x0() + (ax.x1() - ax.x0()) * i / (nx - 1), y = ax.y0() + (ax.y1() - ax.y0()) * j / (ny - 1);
        const double v = f->value(Vec3(x, y, 0.0));
        g[static_cast<std::size_t>(j) * nx + i] = v;
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    // Colour and contour levels on a log scale above the minimum (bowls and wells both read well).
    const double span = std::log1p(std::max(1e-12, hi - lo));
    const auto scaled = [lo, span](double v) { return std::log1p(std::max(0.0, v - lo)) / span; };
    const auto pale = [](double t) {
      const Rgb c = colormap(t);
      return Rgb{0.55 + 0.45 * c.r, 0.55 + 0.45 * c.g, 0.55 + 0.45 * c.b};  // pale, so paths stand out
    };
    std::vector<Rgb> cells(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) cells[i] = pale(scaled(g[i]));
    raster(cr, ax, cells, nx, ny);
    ax.grid(cr);
    cairo_set_source_rgba(cr, 0.25, 0.25, 0.25, 0.6);
    cairo_set_line_width(cr, 0.8);
    for (int k = 1; k <= 12; ++k) contour(cr, ax, g, nx, ny, lo + std::expm1(k / 13.0 * span), k % 2 == 0);
    cairo_restore(cr);
    colour_bar(cr, bar, lo, hi, scaled, "field value z", pale);
    cairo_save(cr);
    ax.clip(cr);
  }
  cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.8);
  cairo_set_line_width(cr, 1.2);
  const double dash[] = {4.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0);
  for (auto& [key, pts] : formation) {
    double mx = 0, my = 0;
    for (auto& [x, y] : pts) mx += x, my += y;
    mx /= static_cast<double>(pts.size());
    my /= static_cast<double>(pts.size());
    std::sort(pts.begin(), pts.end(), [&](auto& p, auto& q) {
      return std::atan2(p.second - my, p.first - mx) < std::atan2(q.second - my, q.first - mx);
    });
    cairo_move_to(cr, ax.X(pts[0].first), ax.Y(pts[0].second));
    for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, ax.X(pts[i].first), ax.Y(pts[i].second));
    cairo_close_path(cr);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  // Paths, start (open circle) and end (dot) of each agent.
  ci = 0;
  for (const auto& [a, ps] : r.poses) {
    const Rgb c = by_group ? Rgb{0.1, 0.1, 0.1} : palette(ci++);
    std::vector<double> xs, ys;
    for (const auto& p : ps) xs.push_back(p.x), ys.push_back(p.y);
    cairo_set_line_width(cr, 1.8);
    if (by_group) {
      for (const auto& [g, pts] : group_runs(ps)) {
        std::vector<double> gx, gy;
        for (const auto& [x, y] : pts) gx.push_back(x), gy.push_back(y);
        set_color(cr, g == 0 ? kIndividual : gc.at(g));
        polyline(cr, ax, gx, gy);
      }
    } else {
      set_color(cr, c);
      polyline(cr, ax, xs, ys);
    }
    set_color(cr, c);
    if (!ps.empty()) {
      cairo_set_line_width(cr, 1.5);
      marker_circle(cr, ax.X(xs.front()), ax.Y(ys.front()), 5, false);
      marker_circle(cr, ax.X(xs.back()), ax.Y(ys.back()), 4, true);
    }
  }
  // The formation centre's path while cooperating (Fig. 20's black line).
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.2);
  for (const auto& [g, es] : r.estimates) {
    std::vector<double> xs, ys;
    for (const auto& e : es) xs.push_back(e.cx), ys.push_back(e.cy);
    polyline(cr, ax, xs, ys);
  }
  // Requests (open triangles), cooperation starts (green squares) and ends (magenta diamonds),
  // sources (red stars).
  const auto outlined = [&](Rgb fill) {
    set_color(cr, fill);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
  };
  for (const auto& s : r.switches) {
    marker_triangle(cr, ax.X(s.x), ax.Y(s.y), 8);
    outlined({1, 1, 1});
  }
  for (const auto& c : coop) marker_square(cr, ax.X(c.x), ax.Y(c.y), 6), outlined(kCoop);
  for (const auto& c : back) marker_diamond(cr, ax.X(c.x), ax.Y(c.y), 8), outlined(kBack);
  for (const auto& s : sources) marker_star(cr, ax.X(s.position.x()), ax.Y(s.position.y()), 10), outlined(kSource);
  cairo_restore(cr);
  legend(cr, pl, items);
  ax.frame(cr, "Trajectories: " + r.scenario_name + " (seed " + std::to_string(r.seed) + ")", "x", "y");
}

// The faults (shaded windows, dashed lines for instants, each labelled), the requests to
// cooperate (thin red dashes) and the switches (solid lines) of the run, over a plot whose x axis
// is the step.
constexpr Rgb kSwitch{0.8, 0.1, 0.1};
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

// The legend lines of event_marks.
void event_items(const RunData& r, Legend& items) {
  if (!r.switches.empty()) items.push_back({kSwitch, "request to cooperate", Glyph::Dashed});
  const auto [coop, back] = coop_points(r);
  if (!coop.empty()) items.push_back({kCoop, "cooperation starts"});
  if (!back.empty()) items.push_back({kBack, "back to individual"});
  fault_items(r.marks, items);
}

// A log axis when positive values span more than two decades.
bool spans_decades(double lo, double hi) { return lo > 0 && hi / lo > 100; }

// Each agent's readings and each group's filtered value over steps; switches and faults marked.
void draw_readings(cairo_t* cr, int w, int h, const RunData& r) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, lo_pos = lo;
  std::int64_t s0 = std::numeric_limits<std::int64_t>::max(), s1 = 0;
  Shapes data;
  const auto span = [&](std::int64_t s, double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v), hi = std::max(hi, v), s0 = std::min(s0, s), s1 = std::max(s1, s);
    if (v > 0) lo_pos = std::min(lo_pos, v);
  };
  for (const auto& [a, rs] : r.readings) {
    std::vector<double> xs, ys;
    for (const auto& x : rs) span(x.step, x.value), xs.push_back(static_cast<double>(x.step)), ys.push_back(x.value);
    data.line(xs, ys);
  }
  for (const auto& [g, es] : r.estimates) {
    std::vector<double> xs, ys;
    for (const auto& e : es) span(e.step, e.value), xs.push_back(static_cast<double>(e.step)), ys.push_back(e.value);
    data.line(xs, ys);
  }
  if (s0 > s1) s0 = 0, s1 = 1, lo = 0, hi = 1;
  const bool log_y = spans_decades(lo, hi);
  Legend items;
  std::size_t ci = 0;
  for (const auto& [a, rs] : r.readings) items.push_back({palette(ci++), "agent " + std::to_string(a)});
  for (const auto& [g, es] : r.estimates) items.push_back({{0, 0, 0}, r.group_name(g) + " (filtered)"});
  const bool many = r.readings.size() > 4;
  constexpr std::size_t kMean = 9;
  if (many) items.push_back({{0.5, 0.5, 0.5}, "faint: readings; bold: 9-step mean", Glyph::Band});
  event_items(r, items);
  const auto make = [&](const Box& a) {
    if (log_y)
      return Axes(a.x, a.y, a.w, a.h, static_cast<double>(s0), static_cast<double>(s1), lo_pos / 1.5, hi * 1.5, true);
    return Axes(a.x, a.y, a.w, a.h, static_cast<double>(s0), static_cast<double>(s1), lo - 0.03 * (hi - lo),
                hi + 0.03 * (hi - lo));
  };
  const Placement pl = place_legend(cr, plot_area(w, h), items, data, make);
  const Axes& ax = pl.axes;
  ax.grid(cr);
  event_marks(cr, ax, r);
  cairo_save(cr);
  ax.clip(cr);
  // Many agents: the raw readings faint, each agent's running mean over kMean steps on top, so
  // six noisy lines do not hide one another.
  ci = 0;
  for (const auto& [a, rs] : r.readings) {
    std::vector<double> xs, ys;
    for (const auto& x : rs) xs.push_back(static_cast<double>(x.step)), ys.push_back(x.value);
    set_color(cr, palette(ci), many ? 0.25 : 0.85);
    cairo_set_line_width(cr, many ? 0.8 : 1.2);
    polyline(cr, ax, xs, ys);
    if (many) {
      std::vector<double> mean(ys.size());
      double sum = 0;
      for (std::size_t i = 0; i < ys.size(); ++i) {
        sum += ys[i];
        if (i >= kMean) sum -= ys[i - kMean];
        mean[i] = sum / static_cast<double>(std::min(i + 1, kMean));
      }
      set_color(cr, palette(ci));
      cairo_set_line_width(cr, 1.8);
      polyline(cr, ax, xs, mean);
    }
    ++ci;
  }
  for (const auto& [g, es] : r.estimates) {
    std::vector<double> xs, ys;
    for (const auto& e : es) xs.push_back(static_cast<double>(e.step)), ys.push_back(e.value);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2.5);
    polyline(cr, ax, xs, ys);
  }
  cairo_restore(cr);
  legend(cr, pl, items);
  ax.frame(cr, "Readings over steps: " + r.scenario_name + (log_y ? " (log scale)" : ""), "step", "reading z");
}

// The SNR back-switch threshold of a group: mu times its SNR at T_s + r_c (Alg. 6.2.1), T_s its
// first estimate's step. Nothing before that step was reached.
std::optional<double> snr_threshold(const std::vector<EstimatePoint>& es, const scenario::SwitchingParams& sp) {
  if (es.empty()) return std::nullopt;
  const std::int64_t ref_step = es.front().step + sp.r_c;
  for (const auto& e : es)
    if (e.step >= ref_step && std::isfinite(e.snr)) return sp.mu * e.snr;
  return std::nullopt;
}

// One series per group over steps: covariance trace or SNR.
void draw_group_series(cairo_t* cr, int w, int h, const RunData& r, bool trace, const scenario::SwitchingParams* sp) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::int64_t s0 = std::numeric_limits<std::int64_t>::max(), s1 = 0;
  Shapes data;
  std::map<std::int64_t, double> thresholds;
  for (const auto& [g, es] : r.estimates) {
    std::vector<double> xs, ys;
    for (const auto& e : es) {
      const double v = trace ? e.trace : e.snr;
      if (!std::isfinite(v) || (trace && !e.has_trace)) continue;
      lo = std::min(lo, v), hi = std::max(hi, v), s0 = std::min(s0, e.step), s1 = std::max(s1, e.step);
      xs.push_back(static_cast<double>(e.step)), ys.push_back(v);
    }
    data.line(xs, ys);
    if (!trace && sp && sp->switch_back)
      if (const auto t = snr_threshold(es, *sp)) thresholds[g] = *t, lo = std::min(lo, *t), hi = std::max(hi, *t);
  }
  if (s0 > s1) s0 = 0, s1 = 1, lo = 0, hi = 1;
  const bool log_y = trace && spans_decades(lo, hi);
  const std::map<std::int64_t, Rgb> gc = group_colours(r);
  Legend items;
  for (const auto& [g, es] : r.estimates) {
    items.push_back({gc.at(g), r.group_name(g)});
    if (thresholds.count(g)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "threshold %.2g x SNR(T_s + %d)", sp->mu, sp->r_c);
      items.push_back({gc.at(g), buf, Glyph::Dashed});
    }
  }
  for (const auto& [g, t] : thresholds) data.line({static_cast<double>(s0), static_cast<double>(s1)}, {t, t});
  event_items(r, items);
  // The data's own range (an SNR in dB may be negative; its axis does not start at a false 0).
  const double pad = 0.06 * std::max(hi - lo, 1e-9);
  const auto make = [&](const Box& a) {
    if (log_y)
      return Axes(a.x, a.y, a.w, a.h, static_cast<double>(s0), static_cast<double>(s1), lo / 1.5, hi * 1.5, true);
    return Axes(a.x, a.y, a.w, a.h, static_cast<double>(s0), static_cast<double>(s1),
                trace ? std::min(0.0, lo) : lo - pad, hi + pad);
  };
  const Placement pl = place_legend(cr, plot_area(w, h), items, data, make);
  const Axes& ax = pl.axes;
  ax.grid(cr);
  event_marks(cr, ax, r);
  cairo_save(cr);
  ax.clip(cr);
  for (const auto& [g, es] : r.estimates) {
    const Rgb c = gc.at(g);
    std::vector<double> xs, ys;
    for (const auto& e : es) {
      xs.push_back(static_cast<double>(e.step));
      ys.push_back(trace ? (e.has_trace ? e.trace : std::nan("")) : e.snr);
    }
    set_color(cr, c);
    cairo_set_line_width(cr, 2);
    polyline(cr, ax, xs, ys);
    if (const auto t = thresholds.find(g); t != thresholds.end()) {
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.5);
      // From the reference step on: the back-switch is checked only after it.
      polyline(cr, ax, {static_cast<double>(es.front().step + sp->r_c), static_cast<double>(s1)},
               {t->second, t->second});
      cairo_set_dash(cr, nullptr, 0, 0);
    }
  }
  cairo_restore(cr);
  legend(cr, pl, items);
  ax.frame(cr,
           trace ? "Trace of the group filter's covariance P_k" + std::string(log_y ? " (log scale)" : "")
                 : "Average SNR of each group (eq. 99-100) and the back-switch threshold (Alg. 6.2.1)",
           "step", trace ? "trace P" : "average SNR (dB)");
}

// Who was in which group from when to when: per agent, the runs of steps whose poses carry the
// same group id (Pose.group_id; 0: in no group), in step order.
struct Membership {
  std::int64_t agent = 0, group = 0, from = 0, to = 0;
};
std::vector<Membership> memberships(const RunData& r) {
  std::vector<Membership> out;
  for (const auto& [agent, ps] : r.poses) {
    std::vector<PosePoint> by_step(ps.begin(), ps.end());
    std::stable_sort(by_step.begin(), by_step.end(),
                     [](const PosePoint& a, const PosePoint& b) { return a.step < b.step; });
    std::optional<Membership> open;
    for (const auto& p : by_step) {
      if (open && p.group == open->group) {
        open->to = p.step;
        continue;
      }
      if (open) out.push_back(*open);
      open.reset();
      if (p.group != 0) open = Membership{agent, p.group, p.step, p.step};
    }
    if (open) out.push_back(*open);
  }
  return out;
}

// A group change's label: "formed: REASON" / "dissolved: REASON", at most max_chars long.
std::string change_label(const GroupChange& c, std::size_t max_chars) {
  std::string s = (c.formed ? (c.change == "formed_below_n_min" ? "formed below N_min" : "formed") : "dissolved") +
                  std::string(c.reason.empty() ? "" : ": ") + c.reason;
  if (s.size() > max_chars) s = s.substr(0, max_chars > 3 ? max_chars - 3 : 0) + "...";
  return s;
}

// The group timeline: one row per agent, a bar per stretch of steps it spent in a group, in the
// group's colour (the same as in the trajectory map and the SNR and covariance plots), faults
// marked, and on the row of each group's lowest member why it formed (above its bar's start) and
// why it dissolved (below its bar's end), as the group announced it.
void draw_group_timeline(cairo_t* cr, int w, int h, const RunData& r) {
  const std::vector<Membership> ms = memberships(r);
  const std::map<std::int64_t, Rgb> colour = group_colours(r);
  std::int64_t s0 = std::numeric_limits<std::int64_t>::max(), s1 = 0, a0 = std::numeric_limits<std::int64_t>::max(),
               a1 = 0;
  for (const auto& [agent, ps] : r.poses) {
    a0 = std::min(a0, agent), a1 = std::max(a1, agent);
    for (const auto& p : ps) s0 = std::min(s0, p.step), s1 = std::max(s1, p.step);
  }
  if (s0 > s1) s0 = 0, s1 = 1;
  if (a0 > a1) a0 = 0, a1 = 0;
  Shapes data;
  for (const auto& m : ms)
    data.line({static_cast<double>(m.from) - 0.5, static_cast<double>(m.to) + 0.5},
              {static_cast<double>(m.agent), static_cast<double>(m.agent)});
  Legend items;
  for (const auto& [g, c] : colour)
    if (std::any_of(ms.begin(), ms.end(), [g = g](const Membership& m) { return m.group == g; }))
      items.push_back({c, r.group_name(g)});
  event_items(r, items);
  const Placement pl = place_legend(cr, plot_area(w, h), items, data, [&](const Box& b) {
    return Axes(b.x, b.y, b.w, b.h, static_cast<double>(s0) - 0.5, static_cast<double>(s1) + 0.5,
                static_cast<double>(a0) - 0.6, static_cast<double>(a1) + 0.6);
  });
  const Axes& ax = pl.axes;
  ax.grid(cr);
  event_marks(cr, ax, r);
  cairo_save(cr);
  ax.clip(cr);
  for (const auto& m : ms) {
    set_color(cr, colour.at(m.group));
    const double x0 = ax.X(static_cast<double>(m.from) - 0.5), x1 = ax.X(static_cast<double>(m.to) + 0.5);
    const double y0 = ax.Y(static_cast<double>(m.agent) + 0.3), y1 = ax.Y(static_cast<double>(m.agent) - 0.3);
    cairo_rectangle(cr, x0, std::min(y0, y1), std::max(1.0, x1 - x0), std::abs(y1 - y0));
    cairo_fill(cr);
  }
  cairo_restore(cr);
  // The reasons, kept inside the plot (a label that would run off its right edge ends there).
  std::map<std::int64_t, std::int64_t> lowest;  // group -> its lowest member
  for (const auto& m : ms) {
    auto [it, fresh] = lowest.emplace(m.group, m.agent);
    if (!fresh) it->second = std::min(it->second, m.agent);
  }
  const double size = 9, left = ax.px(), right = ax.px() + ax.pw();
  const auto max_chars = static_cast<std::size_t>(std::max(8.0, ax.pw() / (0.55 * size)));
  for (const auto& c : r.group_changes) {
    const auto row = lowest.find(c.group);
    if (row == lowest.end()) continue;
    const std::string label = change_label(c, max_chars);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    const double agent = static_cast<double>(row->second);
    double x =
        c.formed ? ax.X(static_cast<double>(c.step) - 0.5) : ax.X(static_cast<double>(c.step) + 0.5) - e.x_advance;
    x = std::clamp(x, left + 2, std::max(left + 2, right - 2 - e.x_advance));
    const double y = c.formed ? ax.Y(agent + 0.32) - 1 : ax.Y(agent - 0.32) + size;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x, y, label, size);
  }
  legend(cr, pl, items);
  ax.frame(cr, "Who was in which group, from when to when: " + r.scenario_name, "step", "agent");
}

// Fig. 10: the spacing of neighbouring agents along the school's line q over steps (the agents
// stand in id order along the line, Sec. 5.3; q of a pair is the unit vector through its outer
// neighbours, as the strategy takes it locally), with the spacing a the school keeps.
void draw_spacing(cairo_t* cr, int w, int h, const RunData& r, double a) {
  std::vector<std::int64_t> ids;
  std::map<std::int64_t, std::map<std::int64_t, std::pair<double, double>>> at;  // step -> agent -> (x, y), last life
  for (const auto& [id, ps] : r.poses) {
    ids.push_back(id);
    for (const auto& p : ps) at[p.step][id] = {p.x, p.y};
  }
  const std::size_t n = ids.size();
  std::vector<std::vector<double>> xs(n > 1 ? n - 1 : 0), ys(xs.size());
  for (const auto& [step, pos] : at) {
    if (pos.size() != n) continue;  // a step without every agent's pose
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // q locally: through the pair's outer neighbours (the line may bend).
      const auto& from = pos.at(ids[i > 0 ? i - 1 : 0]);
      const auto& to = pos.at(ids[std::min(i + 2, n - 1)]);
      const double qx = to.first - from.first, qy = to.second - from.second, len = std::hypot(qx, qy);
      if (!(len > 1e-12)) continue;
      const auto& p = pos.at(ids[i]);
      const auto& q = pos.at(ids[i + 1]);
      xs[i].push_back(static_cast<double>(step));
      ys[i].push_back(((q.first - p.first) * qx + (q.second - p.second) * qy) / len);
    }
  }
  Shapes data;
  Range y;
  double s0 = std::numeric_limits<double>::infinity(), s1 = -s0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    data.line(xs[i], ys[i]);
    for (double v : ys[i]) y.add(v);
    if (!xs[i].empty()) s0 = std::min(s0, xs[i].front()), s1 = std::max(s1, xs[i].back());
  }
  y.add(a);
  y.pad(0.05);
  Legend items;
  for (std::size_t i = 0; i + 1 < n; ++i)
    items.push_back({palette(i), "agents " + std::to_string(ids[i]) + "-" + std::to_string(ids[i + 1])});
  items.push_back({{0, 0, 0}, "spacing a", Glyph::Dashed});
  event_items(r, items);
  const Placement pl = place_legend(cr, plot_area(w, h), items, data, [&](const Box& b) {
    return Axes(b.x, b.y, b.w, b.h, std::isfinite(s0) ? s0 : 0, std::isfinite(s1) ? s1 : 1, y.lo, y.hi);
  });
  const Axes& ax = pl.axes;
  ax.grid(cr);
  event_marks(cr, ax, r);
  cairo_save(cr);
  ax.clip(cr);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    set_color(cr, palette(i));
    cairo_set_line_width(cr, 1.6);
    polyline(cr, ax, xs[i], ys[i]);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.2);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  polyline(cr, ax, {ax.x0(), ax.x1()}, {a, a});
  cairo_restore(cr);
  legend(cr, pl, items);
  ax.frame(cr, "Spacing of neighbouring agents along the school's line q (Fig. 10): " + r.scenario_name, "step",
           "(r_j+1 - r_j) . q");
}

json summarise(const RunData& r, const field::Field* f) {
  json agents = json::array();
  for (const auto& [a, ps] : r.poses) {
    double path = 0;
    for (std::size_t i = 1; i < ps.size(); ++i)
      path += std::hypot(ps[i].x - ps[i - 1].x, ps[i].y - ps[i - 1].y, ps[i].z - ps[i - 1].z);
    json j = {{"agent", a}, {"poses", ps.size()}, {"path_length", path}};
    if (!ps.empty()) {
      const auto& p = ps.back();
      j["last_step"] = p.step;
      j["final_position"] = {p.x, p.y, p.z};
      j["final_mode"] = p.mode;
      if (f) j["distance_to_source"] = f->distance_to_minimum(Vec3(p.x, p.y, p.z));
    }
    if (auto it = r.readings.find(a); it != r.readings.end()) {
      j["readings"] = it->second.size();
      double best = std::numeric_limits<double>::infinity();
      for (const auto& x : it->second) best = std::min(best, x.value);
      if (std::isfinite(best)) j["min_reading"] = best;
    }
    agents.push_back(j);
  }
  json switches = json::array();
  for (const auto& s : r.switches)
    switches.push_back({{"agent", s.agent}, {"step", s.step}, {"from", s.from}, {"to", s.to}, {"reason", s.reason}});
  json groups = json::array();
  for (const auto& [g, es] : r.estimates) {
    const GroupInfo* gi = r.group_info.count(g) ? &r.group_info.at(g) : nullptr;
    json j = {{"group", g}, {"name", r.group_name(g)}, {"estimates", es.size()}};
    if (gi && gi->leader >= 0) j["leader"] = gi->leader;
    if (gi && gi->formed_step >= 0) j["formed_step"] = gi->formed_step;
    if (!es.empty()) {
      j["first_step"] = es.front().step;
      j["last_step"] = es.back().step;
      if (es.back().has_trace) j["final_covariance_trace"] = es.back().trace;
      j["final_snr"] = es.back().snr;
    }
    groups.push_back(j);
  }
  json timeline = json::array();
  for (const auto& m : memberships(r))
    timeline.push_back({{"agent", m.agent},
                        {"group", m.group},
                        {"name", r.group_name(m.group)},
                        {"from_step", m.from},
                        {"to_step", m.to}});
  // Why each group formed and dissolved (the groups' announcements), as groups.png labels them.
  json changes = json::array();
  for (const auto& c : r.group_changes)
    changes.push_back({{"group", c.group},
                       {"name", r.group_name(c.group)},
                       {"step", c.step},
                       {"change", c.formed ? c.change : std::string("dissolved")},
                       {"reason", c.reason}});
  return {
      {"group_timeline", timeline},
      {"group_changes", changes},
      {"scenario", r.scenario_name},
      {"seed", r.seed},
      {"command_line", r.command_line},
      {"versions", {{"swarm", r.swarm_version}, {"dds", r.dds_version}}},
      {"steps", r.max_step},
      {"duration_s", r.ended_wall_s > r.started_wall_s ? json(r.ended_wall_s - r.started_wall_s) : json(nullptr)},
      {"agents", agents},
      {"switches", switches},
      {"groups", r.groups},
      {"estimates", groups},
      {"events", r.events},
      {"faults", r.faults},
      {"dropped_readings", r.dropped_readings},
      {"recording", r.has_completeness ? json{{"recorded_everything", r.recorded_everything}, {"missing", r.missing}}
                                       : json{{"recorded_everything", nullptr}, {"missing", json::array()}}}};
}

std::string text_of(const json& s, const std::vector<std::string>& pictures) {
  std::ostringstream o;
  char buf[200];
  o << "run of " << s["scenario"].get<std::string>() << " (seed " << s["seed"] << "): " << s["steps"] << " steps, "
    << s["agents"].size() << " agents, " << s["switches"].size() << " switches, " << s["groups"] << " groups, "
    << s["faults"] << " faults\n";
  for (const auto& a : s["agents"]) {
    std::snprintf(buf, sizeof buf, "  agent %-4lld path %8.3f", static_cast<long long>(a["agent"].get<std::int64_t>()),
                  a["path_length"].get<double>());
    o << buf;
    if (a.contains("distance_to_source")) {
      std::snprintf(buf, sizeof buf, "  final distance to source %.3f", a["distance_to_source"].get<double>());
      o << buf;
    }
    if (a.contains("min_reading")) {
      std::snprintf(buf, sizeof buf, "  best reading %.4g", a["min_reading"].get<double>());
      o << buf;
    }
    o << "\n";
  }
  o << mission_text(s);
  const auto& rec = s["recording"];
  if (rec["recorded_everything"].is_null())
    o << "  recording: not checked (the recorder did not finish)\n";
  else if (rec["recorded_everything"].get<bool>())
    o << "  recording: recorded everything\n";
  else
    for (const auto& m : rec["missing"]) o << "  recording: missing " << m.get<std::string>() << "\n";
  for (const auto& p : pictures) o << "  picture: " << p << "\n";
  return o.str();
}

}  // namespace

std::string mission_text(const nlohmann::json& s) {
  std::ostringstream o;
  char buf[240];
  if (s.contains("tracking") && s["tracking"].is_object()) {
    const auto& t = s["tracking"];
    const auto& fe = t["final_estimate"];
    const auto& ft = t["final_target"];
    std::snprintf(buf, sizeof buf, "  tracking: target at (%.3f, %.3f), estimated (%.3f, %.3f) moving (%.3f, %.3f)\n",
                  ft[0].get<double>(), ft[1].get<double>(), fe[0].get<double>(), fe[1].get<double>(),
                  fe[2].get<double>(), fe[3].get<double>());
    o << buf;
    std::snprintf(buf, sizeof buf,
                  "            group-target distance %.3f, estimate error %.3f (second half's mean), %.3f at the end; "
                  "merges: ",
                  t["final_distance"].get<double>(), t["estimate_error_second_half"].get<double>(),
                  t["final_estimate_error"].get<double>());
    o << buf << (t["merge_steps"].empty() ? std::string("none") : "at steps " + t["merge_steps"].dump()) << "\n";
  } else if (s.contains("tracking")) {
    o << "  tracking: no figures (the recording has no target or no group estimate)\n";
  }
  if (s.contains("surface") && s["surface"].is_object()) {
    const auto& t = s["surface"];
    std::snprintf(buf, sizeof buf,
                  "  level surface C = %g, from step %lld: |z(r_c) - C| median %.3f (max %.3f); principal direction "
                  "off by %.1f deg (median), %.0f%% of steps within 20 deg\n",
                  t["level"].get<double>(), static_cast<long long>(t["from_step"].get<std::int64_t>()),
                  t["level_error_median"].get<double>(), t["level_error_max"].get<double>(),
                  t["direction_error_deg_median"].get<double>(), 100.0 * t["fraction_within_20deg"].get<double>());
    o << buf;
  } else if (s.contains("surface")) {
    o << "  level surface: no figures (the recording has no surface estimate)\n";
  }
  return o.str();
}

ReportResult make_report(const std::string& run_db_or_dir, const std::string& out_dir, const ReportOptions& opts) {
  const std::string db_path = recorder::resolve_run_db(run_db_or_dir);
  RunData r;
  std::optional<tracking::TrackEpisode> track;
  std::optional<surface::SurfaceEpisode> surf;
  std::optional<scenario::Scenario> surf_scenario;
  std::optional<scenario::SwitchingParams> switching;  // a switching run's back-switch (the SNR threshold)
  std::optional<double> school_spacing;                // a fish school's spacing a (Fig. 10)
  std::string why;
  std::unique_ptr<field::Field> f;
  recorder::Integrity integrity;
  {
    recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
    integrity = recorder::inspect(db.handle());
    if (!integrity.readable) {
      std::string why;
      for (const auto& p : integrity.problems) why += (why.empty() ? "" : "; ") + p;
      throw recorder::DatabaseError(db_path + ": cannot be reported: " + why);
    }
    r = load_run(db.handle());
    f = field_of(r, why);
    // The run's scenario, when it still parses (it says which target a tracking group tracks,
    // and a level-surface run's level).
    std::optional<scenario::Scenario> sc;
    try {
      if (!r.scenario_text.empty()) sc = scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml");
    } catch (const std::exception&) {}
    if (sc && sc->strategy.type == scenario::StrategyType::switching) switching = sc->strategy.switching;
    if (sc && scenario::is_fish(sc->strategy.type)) school_spacing = sc->strategy.fish.spacing;
    track = tracking_run(
        db.handle(), sc && sc->strategy.type == scenario::StrategyType::track_bearing ? &sc->strategy.track : nullptr);
    if (!track && f && f->dims() == 3) {
      surf = surface_run(db.handle(), *f);
      if (surf && sc)
        surf_scenario = std::move(sc);
      else if (surf)
        surf_scenario =
            scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml");  // says why it does not parse
    }
  }
  ReportResult out;
  out.out_dir = out_dir.empty() ? (fs::path(db_path).parent_path() / "report").string() : out_dir;
  std::error_code ec;
  fs::create_directories(out.out_dir, ec);
  if (ec) throw std::runtime_error(out.out_dir + ": " + ec.message());
  const auto base = [&](const char* name) { return (fs::path(out.out_dir) / name).string(); };
  const int w = opts.width, h = opts.height;
  const MissionPictureOptions mo{w, h, opts.svg, opts.pdf, &out.layouts, r.marks};
  const auto picture = [&](const char* name, const std::function<void(cairo_t*, int, int)>& draw) {
    render(base(name), w, h, opts.svg, draw, out.files, opts.pdf, &out.layouts);
  };
  if (!track) {  // a tracking run's readings carry bearings; its field is not read
    picture("trajectories", [&](cairo_t* cr, int W, int H) { draw_trajectories(cr, W, H, r, f.get()); });
    picture("readings", [&](cairo_t* cr, int W, int H) { draw_readings(cr, W, H, r); });
    if (school_spacing && r.poses.size() >= 2)
      picture("spacing", [&](cairo_t* cr, int W, int H) { draw_spacing(cr, W, H, r, *school_spacing); });
  }
  if (!track && std::any_of(r.poses.begin(), r.poses.end(), [](const auto& kv) {
        return std::any_of(kv.second.begin(), kv.second.end(), [](const PosePoint& p) { return p.group != 0; });
      }))
    picture("groups", [&](cairo_t* cr, int W, int H) { draw_group_timeline(cr, W, H, r); });
  if (!r.estimates.empty()) {
    picture("covariance", [&](cairo_t* cr, int W, int H) { draw_group_series(cr, W, H, r, true, nullptr); });
    if (!track && !surf)
      picture("snr", [&](cairo_t* cr, int W, int H) {
        draw_group_series(cr, W, H, r, false, switching ? &*switching : nullptr);
      });
  }
  if (surf) {  // a 3D level-surface run (Ch. VII): the pictures and figures of an in-process episode
    for (auto& file : surface_pictures(*surf, *surf_scenario, out.out_dir,
                                       r.scenario_name + " (seed " + std::to_string(r.seed) + ")", mo))
      out.files.push_back(std::move(file));
  }
  if (track) {  // a tracking run (Sec. 6.4): the pictures and figures of an in-process episode
    for (auto& file :
         tracking_pictures(*track, out.out_dir, r.scenario_name + " (seed " + std::to_string(r.seed) + ")", mo))
      out.files.push_back(std::move(file));
  }
  out.summary = summarise(r, f.get());
  if (track) out.summary["tracking"] = tracking_summary(*track);
  if (surf) out.summary["surface"] = surface_summary(*surf, surf_scenario->strategy.surface.level);
  if (!f) out.summary["field"] = "not drawn: " + why;
  std::vector<std::string> pictures = out.files;
  out.summary["pictures"] = pictures;
  out.summary["database"] = recorder::to_json(integrity);
  out.text = text_of(out.summary, pictures);
  for (const auto& p : integrity.problems) out.text += "  ! database: " + p + "\n";
  const std::string sj = base("summary.json"), st = base("summary.txt");
  std::ofstream(sj) << out.summary.dump(2) << "\n";
  std::ofstream(st) << out.text;
  out.files.push_back(sj);
  out.files.push_back(st);
  return out;
}

}  // namespace swarm::report
