// The trajectory map of a run: agents' paths over the field's contour map, sources, requests,
// cooperation starts and ends, formations and the formation centre's path (Fig. 20's black line).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "run_figures.hpp"

namespace swarm::report {
namespace {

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

}  // namespace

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

}  // namespace swarm::report
