// The plots over steps: each agent's readings and each group's filtered value, each group's
// covariance trace or SNR with the back-switch threshold, and a fish school's spacing (Fig. 10).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "run_figures.hpp"

namespace swarm::report {
namespace {

// The SNR back-switch threshold of a group: mu times its SNR at T_s + r_c (Alg. 6.2.1), T_s its
// first estimate's step. Nothing before that step was reached.
std::optional<double> snr_threshold(const std::vector<EstimatePoint>& es, const scenario::SwitchingParams& sp) {
  if (es.empty()) return std::nullopt;
  const std::int64_t ref_step = es.front().step + sp.r_c;
  for (const auto& e : es)
    if (e.step >= ref_step && std::isfinite(e.snr)) return sp.mu * e.snr;
  return std::nullopt;
}

}  // namespace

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

}  // namespace swarm::report
