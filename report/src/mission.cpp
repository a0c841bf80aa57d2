// Pictures of the in-process missions: bearings-only tracking and 3D level-surface tracking.
#include "swarm/report/mission.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "plot.hpp"
#include "swarm/field/field.hpp"

namespace swarm::report {
namespace fs = std::filesystem;

namespace {

constexpr double kLeft = 80, kRight = 30, kTop = 50, kBottom = 60;

// Equal-scale axes over the x and y ranges in the pixel rectangle.
Axes equal_axes(double px, double py, double pw, double ph, Range x, Range y) {
  x.pad(0.08);
  y.pad(0.08);
  double cx = (x.lo + x.hi) / 2, cy = (y.lo + y.hi) / 2, sx = x.hi - x.lo, sy = y.hi - y.lo;
  if (sx / sy > pw / ph)
    sy = sx * ph / pw;
  else
    sx = sy * pw / ph;
  return Axes(px, py, pw, ph, cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2);
}

void white(cairo_t* cr, int w, int h) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_fill(cr);
}

void vline(cairo_t* cr, const Axes& ax, double x) {
  cairo_move_to(cr, ax.X(x), ax.py());
  cairo_line_to(cr, ax.X(x), ax.py() + ax.ph());
  cairo_stroke(cr);
}
void hline(cairo_t* cr, const Axes& ax, double y) {
  cairo_move_to(cr, ax.px(), ax.Y(y));
  cairo_line_to(cr, ax.px() + ax.pw(), ax.Y(y));
  cairo_stroke(cr);
}

// A series over steps: values per step (NaN skipped).
Axes step_axes(const Box& a, std::size_t n, const std::vector<const std::vector<double>*>& series, double extra_lo,
               double extra_hi) {
  Range y;
  for (const auto* s : series)
    for (double v : *s) y.add(v);
  y.add(extra_lo);
  y.add(extra_hi);
  y.pad(0.05);
  return Axes(a.x, a.y, a.w, a.h, 0, static_cast<double>(std::max<std::size_t>(n, 2) - 1), y.lo, y.hi);
}

// The x of a run's step on a plot over the episode's step indices: the first index whose step is
// at or after it (NaN when the step is after the episode).
template <class Steps>
std::function<double(std::int64_t)> index_of(const Steps& steps) {
  return [&steps](std::int64_t k) {
    const auto it = std::lower_bound(steps.begin(), steps.end(), k,
                                     [](const auto& s, std::int64_t v) { return static_cast<std::int64_t>(s.k) < v; });
    return it == steps.end() ? std::nan("") : static_cast<double>(it - steps.begin());
  };
}

std::vector<double> steps_of(std::size_t n) {
  std::vector<double> xs(n);
  for (std::size_t k = 0; k < n; ++k) xs[k] = static_cast<double>(k);
  return xs;
}

}  // namespace

std::vector<std::string> tracking_pictures(const tracking::TrackEpisode& e, const std::string& out_dir,
                                           const std::string& title, const MissionPictureOptions& o) {
  fs::create_directories(out_dir);
  std::vector<std::string> files;
  const auto base = [&](const char* n) { return (fs::path(out_dir) / n).string(); };
  const Box area{kLeft, kTop, o.width - kLeft - kRight, o.height - kTop - kBottom};
  render(
      base("tracking_paths"), o.width, o.height, o.svg,
      [&](cairo_t* cr, int w, int h) {
        white(cr, w, h);
        // The view: the targets, the groups' centres and the agents. An estimate far outside it (a
        // short-lived pair's diverged filter) does not set the axes: it is clipped at the frame and
        // counted in the legend.
        Range x, y;
        std::vector<std::pair<std::uint32_t, int>> ids;  // (group id, its target), in order of appearance
        for (const auto& s : e.steps) {
          for (const auto& t : s.targets) x.add(t.x()), y.add(t.y());
          for (const auto& g : s.groups) {
            x.add(g.centre.x()), y.add(g.centre.y());
            if (std::none_of(ids.begin(), ids.end(), [&](const auto& i) { return i.first == g.id; }))
              ids.emplace_back(g.id, g.target);
          }
          for (const auto& a : s.agents) x.add(a.x()), y.add(a.y());
        }
        Range vx = x, vy = y;  // estimates within half the view's size of it widen it
        {
          const double mx = 0.5 * std::max(1e-6, x.hi - x.lo), my = 0.5 * std::max(1e-6, y.hi - y.lo);
          for (const auto& s : e.steps)
            for (const auto& g : s.groups)
              if (g.estimate.x() >= x.lo - mx && g.estimate.x() <= x.hi + mx && g.estimate.y() >= y.lo - my &&
                  g.estimate.y() <= y.hi + my)
                vx.add(g.estimate.x()), vy.add(g.estimate.y());
        }
        std::size_t outside = 0;
        for (const auto& s : e.steps)
          for (const auto& g : s.groups)
            if (g.estimate.x() < vx.lo || g.estimate.x() > vx.hi || g.estimate.y() < vy.lo || g.estimate.y() > vy.hi)
              ++outside;
        const std::size_t nt = e.steps.empty() ? 0 : e.steps.front().targets.size();
        std::vector<std::vector<double>> tx(nt), ty(nt);
        for (const auto& s : e.steps)
          for (std::size_t t = 0; t < nt && t < s.targets.size(); ++t)
            tx[t].push_back(s.targets[t].x()), ty[t].push_back(s.targets[t].y());
        struct Series {
          std::vector<double> cx, cy, ex, ey;
        };
        std::vector<Series> series(ids.size());
        Shapes data;
        for (std::size_t t = 0; t < nt; ++t) data.line(tx[t], ty[t]);
        for (std::size_t gi = 0; gi < ids.size(); ++gi) {  // each group by its id: a merged group is a new one
          Series& sr = series[gi];
          for (const auto& s : e.steps) {
            const auto g =
                std::find_if(s.groups.begin(), s.groups.end(), [&](const auto& x) { return x.id == ids[gi].first; });
            if (g == s.groups.end()) {
              if (!sr.cx.empty())
                for (auto* v : {&sr.cx, &sr.cy, &sr.ex, &sr.ey}) v->push_back(std::nan(""));
              continue;
            }
            sr.cx.push_back(g->centre.x()), sr.cy.push_back(g->centre.y()), sr.ex.push_back(g->estimate.x()),
                sr.ey.push_back(g->estimate.y());
          }
          data.line(sr.cx, sr.cy);
          data.line(sr.ex, sr.ey);
        }
        if (!e.steps.empty())
          for (const auto& a : e.steps.back().agents) data.point(a.x(), a.y());
        Legend items = {{{0, 0, 0}, nt == 1 ? "target" : "targets"},
                        {{0.85, 0.1, 0.1}, "target at the end", Glyph::Star}};
        for (std::size_t gi = 0; gi < ids.size(); ++gi)
          items.push_back({palette(gi), "group " + std::to_string(ids[gi].first) +
                                            (nt > 1 ? " (target " + std::to_string(ids[gi].second) + ")" : "") +
                                            " centre"});
        items.push_back({{0.4, 0.4, 0.4}, "estimates (dashed)", Glyph::Dashed});
        items.push_back({{0.2, 0.2, 0.2}, "agents at the end", Glyph::Dot});
        if (!e.merge_steps.empty()) items.push_back({{0, 0, 0}, "merge", Glyph::Circle});
        if (outside > 0)
          items.push_back({{0.6, 0.6, 0.6}, std::to_string(outside) + " estimates off the view", Glyph::Dashed});
        const Placement pl =
            place_legend(cr, area, items, data, [&](const Box& a) { return equal_axes(a.x, a.y, a.w, a.h, vx, vy); });
        const Axes& ax = pl.axes;
        ax.grid(cr);
        fault_marks(cr, ax, o.marks, index_of(e.steps));
        cairo_save(cr);
        ax.clip(cr);
        // Target paths (black), each group's estimate (thin, dashed) and centre (thick).
        set_color(cr, {0, 0, 0});
        cairo_set_line_width(cr, 2.5);
        for (std::size_t t = 0; t < nt; ++t) polyline(cr, ax, tx[t], ty[t]);
        for (std::size_t gi = 0; gi < ids.size(); ++gi) {
          const Rgb c = palette(gi);
          set_color(cr, c, 0.8);
          cairo_set_line_width(cr, 1.0);
          const double dash[] = {4.0, 3.0};
          cairo_set_dash(cr, dash, 2, 0);
          polyline(cr, ax, series[gi].ex, series[gi].ey);
          cairo_set_dash(cr, nullptr, 0, 0);
          cairo_set_line_width(cr, 2.0);
          polyline(cr, ax, series[gi].cx, series[gi].cy);
        }
        // Agents at the end (dots), target at the end (star) with an arrow along its velocity,
        // merge points (open circles).
        if (!e.steps.empty()) {
          set_color(cr, {0.2, 0.2, 0.2});
          for (const auto& a : e.steps.back().agents) marker_circle(cr, ax.X(a.x()), ax.Y(a.y()), 3.5, true);
          for (std::size_t t = 0; t < nt && t < e.steps.back().targets.size(); ++t) {
            const tracking::Vec4& tg = e.steps.back().targets[t];
            if (!tg.allFinite()) continue;
            const double X = ax.X(tg[0]), Y = ax.Y(tg[1]), v = std::hypot(tg[2], tg[3]);
            set_color(cr, {0.85, 0.1, 0.1});
            if (v > 0) {
              cairo_set_line_width(cr, 2.0);
              arrow(cr, X, Y, X + 45 * tg[2] / v, Y - 45 * tg[3] / v, 10);
            }
            marker_star(cr, X, Y, 9);
            cairo_fill(cr);
          }
          for (auto m : e.merge_steps)
            if (m < e.steps.size())
              for (const auto& g : e.steps[m].groups) {
                set_color(cr, {0, 0, 0});
                cairo_set_line_width(cr, 1.5);
                marker_circle(cr, ax.X(g.centre.x()), ax.Y(g.centre.y()), 7, false);
              }
        }
        cairo_restore(cr);
        ax.frame(cr, title + ": target, group centres and estimates", "x", "y");
        legend(cr, pl, items);
      },
      files, o.pdf, o.layouts);
  const auto over_steps = [&](const char* name, const std::string& what, const std::string& ylabel,
                              const std::vector<std::pair<const std::vector<double>*, LegendItem>>& lines) {
    render(
        base(name), o.width, o.height, o.svg,
        [&](cairo_t* cr, int w, int h) {
          white(cr, w, h);
          const auto xs = steps_of(e.steps.size());
          Shapes data;
          Legend items;
          std::vector<const std::vector<double>*> ser;
          for (const auto& [v, item] : lines) data.line(xs, *v), items.push_back(item), ser.push_back(v);
          if (!e.merge_steps.empty()) items.push_back({{0.3, 0.3, 0.3}, "merge", Glyph::Dashed});
          fault_items(o.marks, items);
          const Placement pl = place_legend(cr, area, items, data,
                                            [&](const Box& a) { return step_axes(a, e.steps.size(), ser, 0.0, 0.0); });
          const Axes& ax = pl.axes;
          ax.grid(cr);
          fault_marks(cr, ax, o.marks, index_of(e.steps));
          cairo_save(cr);
          ax.clip(cr);
          for (const auto& [v, item] : lines) {
            set_color(cr, item.colour);
            cairo_set_line_width(cr, item.glyph == Glyph::Dashed ? 1.5 : 2.0);
            const double dash[] = {6.0, 4.0};
            if (item.glyph == Glyph::Dashed) cairo_set_dash(cr, dash, 2, 0);
            polyline(cr, ax, xs, *v);
            cairo_set_dash(cr, nullptr, 0, 0);
          }
          set_color(cr, {0.3, 0.3, 0.3}, 0.7);
          cairo_set_line_width(cr, 1.0);
          const double dash[] = {3.0, 3.0};
          cairo_set_dash(cr, dash, 2, 0);
          for (auto m : e.merge_steps) vline(cr, ax, static_cast<double>(m));
          cairo_restore(cr);
          ax.frame(cr, title + ": " + what, "step", ylabel);
          legend(cr, pl, items);
        },
        files, o.pdf, o.layouts);
  };
  over_steps("tracking_distance", "group-target distance and estimate error (the first group, target 0)", "distance",
             {{&e.distance, {palette(0), "|r_c - r_T|"}}, {&e.position_error, {palette(1), "|estimate - r_T|"}}});
  // Fig. 33: the estimated target speed against the true one.
  std::vector<double> true_speed;
  for (const auto& s : e.steps)
    true_speed.push_back(s.targets.empty() ? std::nan("") : std::hypot(s.targets.front()[2], s.targets.front()[3]));
  over_steps("tracking_speed", "estimated target speed (Fig. 33)", "speed",
             {{&e.speed_estimate, {palette(0), "estimated |v_T|"}},
              {&true_speed, {{0.85, 0.1, 0.1}, "true |v_T|", Glyph::Dashed}}});
  return files;
}

std::vector<std::string> surface_pictures(const surface::SurfaceEpisode& e, const scenario::Scenario& s,
                                          const std::string& out_dir, const std::string& title,
                                          const MissionPictureOptions& o) {
  fs::create_directories(out_dir);
  std::vector<std::string> files;
  const auto base = [&](const char* n) { return (fs::path(out_dir) / n).string(); };
  const auto field = field::make_field(s.world.field);
  const double level = s.strategy.surface.level;
  Vec3 mean = Vec3::Zero();
  for (const auto& st : e.steps) mean += st.centre;
  if (!e.steps.empty()) mean /= static_cast<double>(e.steps.size());
  render(
      base("surface_views"), o.width, o.height, o.svg,
      [&](cairo_t* cr, int w, int h) {
        white(cr, w, h);
        // Three panels side by side: (x, y) at z = mean z, (x, z) at y = mean y, (y, z) at x = mean x.
        const int axes_ij[3][2] = {{0, 1}, {0, 2}, {1, 2}};
        const char* names = "xyz";
        const double gap = 70, pw = (w - kLeft - kRight - 2 * gap) / 3.0, ph = h - kTop - kBottom - 40;
        for (int panel = 0; panel < 3; ++panel) {
          const int a = axes_ij[panel][0], b = axes_ij[panel][1], c = 3 - a - b;
          Range ra, rb;
          for (const auto& st : e.steps) ra.add(st.centre[a]), rb.add(st.centre[b]);
          ra.pad(0.3);
          rb.pad(0.3);
          const Axes ax = equal_axes(kLeft + panel * (pw + gap), kTop + 20, pw, ph, ra, rb);
          ax.grid(cr);
          cairo_save(cr);
          ax.clip(cr);
          const int nx = 120, ny = 120;
          std::vector<double> g(static_cast<std::size_t>(nx) * ny);
          for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
              Vec3 p = mean;
              p[a] = ax.x0() + (ax.x1() - ax.x0()) * i / (nx - 1);
              p[b] = ax.y0() + (ax.y1() - ax.y0()) * j / (ny - 1);
              g[static_cast<std::size_t>(j) * nx + i] = field->value(p);
            }
          set_color(cr, {0.35, 0.35, 0.35});
          cairo_set_line_width(cr, 1.5);
          contour(cr, ax, g, nx, ny, level);
          std::vector<double> xs, ys;
          for (const auto& st : e.steps) xs.push_back(st.centre[a]), ys.push_back(st.centre[b]);
          set_color(cr, palette(0));
          cairo_set_line_width(cr, 2.2);
          polyline(cr, ax, xs, ys);
          if (!xs.empty()) {
            marker_circle(cr, ax.X(xs.front()), ax.Y(ys.front()), 5, false);
            marker_circle(cr, ax.X(xs.back()), ax.Y(ys.back()), 4, true);
            // The formation at the end: in-plane agents joined, normal-line agents as triangles.
            const auto& ag = e.steps.back().agents;
            const std::size_t m = ag.size() >= 3 ? ag.size() - 3 : 0;
            set_color(cr, {0.1, 0.1, 0.1});
            cairo_set_line_width(cr, 1.2);
            for (std::size_t i = 0; i < m; ++i) {
              cairo_line_to(cr, ax.X(ag[i][a]), ax.Y(ag[i][b]));
            }
            if (m > 0) cairo_close_path(cr), cairo_stroke(cr);
            for (std::size_t i = m; i < ag.size(); ++i) marker_triangle(cr, ax.X(ag[i][a]), ax.Y(ag[i][b]), 4);
          }
          cairo_restore(cr);
          char t[96];
          std::snprintf(t, sizeof t, "%c-%c at %c = %.2f", names[a], names[b], names[c], mean[c]);
          ax.frame(cr, t, std::string(1, names[a]), std::string(1, names[b]));
        }
        set_color(cr, {0, 0, 0});
        text(cr, w / 2.0, 22,
             title + ": level surface z = " + std::to_string(static_cast<int>(std::lround(level))) +
                 " (grey) and the centre's path (blue)",
             14, 0.5);
      },
      files, o.pdf, o.layouts);
  render(
      base("surface_value"), o.width, o.height, o.svg,
      [&](cairo_t* cr, int w, int h) {
        white(cr, w, h);
        std::vector<double> est;
        for (const auto& st : e.steps) est.push_back(st.estimated_value);
        const auto xs = steps_of(e.centre_value.size());
        Shapes data;
        data.line(xs, e.centre_value);
        data.line(xs, est);
        Legend items = {{palette(0), "true z(r_c)"}, {palette(1), "filter's z"}, {{0.5, 0.5, 0.5}, "C"}};
        fault_items(o.marks, items);
        const Placement pl =
            place_legend(cr, Box{kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom}, items, data, [&](const Box& a) {
              return step_axes(a, e.centre_value.size(), {&e.centre_value, &est}, level, level);
            });
        const Axes& ax = pl.axes;
        ax.grid(cr);
        fault_marks(cr, ax, o.marks, index_of(e.steps));
        cairo_save(cr);
        ax.clip(cr);
        set_color(cr, {0.5, 0.5, 0.5});
        cairo_set_line_width(cr, 1.0);
        hline(cr, ax, level);
        set_color(cr, palette(1), 0.7);
        cairo_set_line_width(cr, 1.0);
        polyline(cr, ax, xs, est);
        set_color(cr, palette(0));
        cairo_set_line_width(cr, 2.0);
        polyline(cr, ax, xs, e.centre_value);
        cairo_restore(cr);
        ax.frame(cr, title + ": field value at the formation centre", "step", "z(r_c)");
        legend(cr, pl, items);
      },
      files, o.pdf, o.layouts);
  render(
      base("surface_direction"), o.width, o.height, o.svg,
      [&](cairo_t* cr, int w, int h) {
        white(cr, w, h);
        const auto xs = steps_of(e.direction_error.size());
        Shapes data;
        data.line(xs, e.direction_error);
        Legend items = {{palette(0), "beta - beta hat"}, {{0.5, 0.5, 0.5}, "+-20 deg"}};
        fault_items(o.marks, items);
        const Placement pl =
            place_legend(cr, Box{kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom}, items, data, [&](const Box& a) {
              return Axes(a.x, a.y, a.w, a.h, 0,
                          static_cast<double>(std::max<std::size_t>(e.direction_error.size(), 2) - 1), -90, 90);
            });
        const Axes& ax = pl.axes;
        ax.grid(cr);
        fault_marks(cr, ax, o.marks, index_of(e.steps));
        cairo_save(cr);
        ax.clip(cr);
        set_color(cr, {0.5, 0.5, 0.5});
        cairo_set_line_width(cr, 1.0);
        hline(cr, ax, 20);
        hline(cr, ax, -20);
        set_color(cr, palette(0));
        cairo_set_line_width(cr, 1.5);
        polyline(cr, ax, xs, e.direction_error);
        cairo_restore(cr);
        ax.frame(cr, title + ": principal-direction error beta - beta hat (Fig. 41)", "step", "degrees");
        legend(cr, pl, items);
      },
      files, o.pdf, o.layouts);
  return files;
}

}  // namespace swarm::report
