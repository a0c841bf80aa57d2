#include "plot.hpp"

#include "swarm/report/mission.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace swarm::report {

Rgb palette(std::size_t i) {
  static const Rgb c[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                          {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                          {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  return c[i % (sizeof c / sizeof c[0])];
}

Rgb colormap(double t) {
  static const Rgb stops[] = {
      {0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  const Rgb a = stops[i], b = stops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

namespace {

// The picture being painted: its size (every surface) and, for the PNG, where its parts went.
thread_local double g_canvas_w = 0, g_canvas_h = 0;
thread_local PictureLayout* g_layout = nullptr;

std::string fmt_tick(double v) {
  char buf[32];
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double text_width(cairo_t* cr, const std::string& s, double size) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Log-axis ticks: the decades in [a, b], with 2 and 5 between them when there are few.
std::vector<double> log_ticks(double a, double b) {
  std::vector<double> out;
  const int d0 = static_cast<int>(std::floor(std::log10(a))), d1 = static_cast<int>(std::ceil(std::log10(b)));
  const bool fine = d1 - d0 <= 2;
  for (int d = d0; d <= d1; ++d)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double v = m * std::pow(10.0, d);
      if (v >= a * (1 - 1e-9) && v <= b * (1 + 1e-9)) out.push_back(v);
    }
  return out;
}

}  // namespace

double PlotLayout::X(double x) const { return area.x + (x - x0) / (x1 - x0) * area.w; }
double PlotLayout::Y(double y) const {
  if (log_y) return area.y + area.h - (std::log10(y) - std::log10(y0)) / (std::log10(y1) - std::log10(y0)) * area.h;
  return area.y + area.h - (y - y0) / (y1 - y0) * area.h;
}

Axes::Axes(double px, double py, double pw, double ph, double x0, double x1, double y0, double y1, bool log_y)
    : px_(px), py_(py), pw_(pw), ph_(ph), x0_(x0), x1_(x1), y0_(y0), y1_(y1), log_y_(log_y) {
  const auto widen = [](double& a, double& b) {
    if (!std::isfinite(a) || !std::isfinite(b)) a = 0, b = 1;
    if (b - a < 1e-12) {
      const double m = std::max(1.0, std::abs(a)) * 0.05;
      a -= m;
      b += m;
    }
  };
  widen(x0_, x1_);
  if (log_y_) {
    if (!(y1_ > 0) || !std::isfinite(y1_)) y1_ = 1;
    if (!(y0_ > 0) || !std::isfinite(y0_) || y0_ >= y1_) y0_ = y1_ / 10;
  } else {
    widen(y0_, y1_);
  }
}

double Axes::Y(double y) const {
  if (log_y_) {
    if (!(y > 0)) return std::nan("");
    return py_ + ph_ - (std::log10(y) - std::log10(y0_)) / (std::log10(y1_) - std::log10(y0_)) * ph_;
  }
  return py_ + ph_ - (y - y0_) / (y1_ - y0_) * ph_;
}

std::vector<double> ticks(double a, double b, int n) {
  std::vector<double> out;
  const double range = b - a;
  if (!(range > 0) || !std::isfinite(range)) return out;
  const double raw = range / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) {
      step = m * mag;
      break;
    }
  for (double t = std::ceil(a / step) * step; t <= b + step * 1e-9; t += step)
    out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

void set_color(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

Box text(cairo_t* cr, double x, double y, const std::string& s, double size, double align) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const double x0 = x - align * e.x_advance;
  cairo_move_to(cr, x0, y);
  cairo_show_text(cr, s.c_str());
  // The ink box in device pixels (the text may be drawn rotated or translated).
  double bx[4] = {x0 + e.x_bearing, x0 + e.x_bearing + e.width, x0 + e.x_bearing, x0 + e.x_bearing + e.width};
  double by[4] = {y + e.y_bearing, y + e.y_bearing, y + e.y_bearing + e.height, y + e.y_bearing + e.height};
  for (int i = 0; i < 4; ++i) cairo_user_to_device(cr, &bx[i], &by[i]);
  const Box b{*std::min_element(bx, bx + 4), *std::min_element(by, by + 4),
              *std::max_element(bx, bx + 4) - *std::min_element(bx, bx + 4),
              *std::max_element(by, by + 4) - *std::min_element(by, by + 4)};
  if (g_layout && !s.empty()) g_layout->texts.push_back({s, b});
  return b;
}

void Axes::frame(cairo_t* cr, const std::string& title, const std::string& xlabel, const std::string& ylabel) const {
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  const std::vector<double> yt = log_y_ ? log_ticks(y0_, y1_) : ticks(y0_, y1_);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, px_, py_, pw_, ph_);
  cairo_stroke(cr);
  for (double t : ticks(x0_, x1_)) text(cr, X(t), py_ + ph_ + 16, fmt_tick(t), 11, 0.5);
  for (double t : yt) text(cr, px_ - 6, Y(t) + 4, fmt_tick(t), 11, 1.0);
  // The title: centred over the plot, smaller when it does not fit the picture, then on two lines.
  const double canvas = g_canvas_w > 0 ? g_canvas_w : px_ * 2 + pw_;
  const double room = canvas - 12;
  std::vector<std::string> lines{title};
  double size = 15;
  while (size > 10 && text_width(cr, title, size) > room) size -= 0.5;
  if (text_width(cr, title, size) > room) {
    // Break at the space nearest the middle.
    std::size_t best = std::string::npos;
    for (std::size_t i = title.find(' '); i != std::string::npos; i = title.find(' ', i + 1))
      if (best == std::string::npos || std::abs(static_cast<double>(i) - title.size() / 2.0) <
                                           std::abs(static_cast<double>(best) - title.size() / 2.0))
        best = i;
    if (best != std::string::npos) lines = {title.substr(0, best), title.substr(best + 1)};
    size = 12;
    for (const auto& l : lines)
      while (size > 8 && text_width(cr, l, size) > room) size -= 0.5;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double tw = text_width(cr, lines[i], size);
    const double left = std::clamp(px_ + pw_ / 2 - tw / 2, 6.0, std::max(6.0, canvas - 6 - tw));
    const double y = py_ - 10 - (size + 3) * static_cast<double>(lines.size() - 1 - i);
    text(cr, left, y, lines[i], size, 0.0);
  }
  text(cr, px_ + pw_ / 2, py_ + ph_ + 36, xlabel, 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, px_ - 55, py_ + ph_ / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, ylabel, 12, 0.5);
  cairo_restore(cr);
  cairo_restore(cr);
  if (g_layout) g_layout->plots.push_back({{px_, py_, pw_, ph_}, x0_, x1_, y0_, y1_, log_y_});
}

void Axes::grid(cairo_t* cr) const {
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.3);
  for (double t : ticks(x0_, x1_)) {
    cairo_move_to(cr, X(t), py_);
    cairo_line_to(cr, X(t), py_ + ph_);
  }
  for (double t : log_y_ ? log_ticks(y0_, y1_) : ticks(y0_, y1_)) {
    cairo_move_to(cr, px_, Y(t));
    cairo_line_to(cr, px_ + pw_, Y(t));
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Axes::clip(cairo_t* cr) const {
  cairo_rectangle(cr, px_, py_, pw_, ph_);
  cairo_clip(cr);
}

void polyline(cairo_t* cr, const Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys) {
  bool pen = false;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    const double X = ax.X(xs[i]), Y = ax.Y(ys[i]);
    if (!std::isfinite(X) || !std::isfinite(Y)) {
      pen = false;
      continue;
    }
    if (pen)
      cairo_line_to(cr, X, Y);
    else
      cairo_move_to(cr, X, Y);
    pen = true;
  }
  cairo_stroke(cr);
}

void marker_circle(cairo_t* cr, double x, double y, double r, bool filled) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  if (filled)
    cairo_fill(cr);
  else
    cairo_stroke(cr);
}

void marker_triangle(cairo_t* cr, double x, double y, double r) {
  cairo_move_to(cr, x, y - r);
  cairo_line_to(cr, x + 0.87 * r, y + 0.5 * r);
  cairo_line_to(cr, x - 0.87 * r, y + 0.5 * r);
  cairo_close_path(cr);
}

void marker_star(cairo_t* cr, double x, double y, double r) {
  for (int i = 0; i < 10; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 5, rr = i % 2 ? r * 0.45 : r;
    if (i == 0)
      cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
    else
      cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
  }
  cairo_close_path(cr);
}

void marker_square(cairo_t* cr, double x, double y, double r) {
  cairo_rectangle(cr, x - 0.8 * r, y - 0.8 * r, 1.6 * r, 1.6 * r);
}

void marker_diamond(cairo_t* cr, double x, double y, double r) {
  cairo_move_to(cr, x, y - r);
  cairo_line_to(cr, x + 0.8 * r, y);
  cairo_line_to(cr, x, y + r);
  cairo_line_to(cr, x - 0.8 * r, y);
  cairo_close_path(cr);
}

void arrow(cairo_t* cr, double x0, double y0, double x1, double y1, double head) {
  const double a = std::atan2(y1 - y0, x1 - x0);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - 0.8 * head * std::cos(a), y1 - 0.8 * head * std::sin(a));
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * std::cos(a - 0.4), y1 - head * std::sin(a - 0.4));
  cairo_line_to(cr, x1 - head * std::cos(a + 0.4), y1 - head * std::sin(a + 0.4));
  cairo_close_path(cr);
  cairo_fill(cr);
}

void fault_marks(cairo_t* cr, const Axes& ax, const std::vector<StepMark>& marks,
                 const std::function<double(std::int64_t)>& x_of) {
  cairo_save(cr);
  ax.clip(cr);
  const double dash[] = {5.0, 4.0};
  int row = 0;
  for (const auto& m : marks) {
    const double x0 = ax.X(x_of(m.step));
    if (!std::isfinite(x0)) continue;
    if (m.window) {
      const double x1 = m.end >= 0 ? ax.X(x_of(m.end)) : ax.px() + ax.pw();
      // A window of no steps (the world paused with it) still shows: a narrow, darker band.
      const bool narrow = x1 - x0 < 4;
      set_color(cr, kFaultColour, narrow ? 0.45 : 0.12);
      cairo_rectangle(cr, narrow ? x0 - 1.5 : x0, ax.py(), narrow ? 3.0 : x1 - x0, ax.ph());
      cairo_fill(cr);
    } else {
      set_color(cr, kFaultColour, 0.9);
      cairo_set_line_width(cr, 1.5);
      cairo_set_dash(cr, dash, 2, 0);
      cairo_move_to(cr, x0, ax.py());
      cairo_line_to(cr, x0, ax.py() + ax.ph());
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    set_color(cr, kFaultColour);
    text(cr, x0 + 3, ax.py() + ax.ph() - 8 - 13 * (row++ % 3), m.label, 10);
  }
  cairo_restore(cr);
}

void fault_items(const std::vector<StepMark>& marks, Legend& items) {
  if (std::any_of(marks.begin(), marks.end(), [](const auto& m) { return m.window; }))
    items.push_back({kFaultColour, "fault window", Glyph::Band});
  if (std::any_of(marks.begin(), marks.end(), [](const auto& m) { return !m.window; }))
    items.push_back({kFaultColour, "kill / restart", Glyph::Dashed});
}

void Shapes::line(const std::vector<double>& xs, const std::vector<double>& ys) {
  std::vector<std::pair<double, double>> l;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) l.emplace_back(xs[i], ys[i]);
  lines.push_back(std::move(l));
}

namespace {

constexpr std::size_t kLegendRows = 16;
constexpr double kRow = 18;

// Width of one legend column and its rows.
std::pair<double, std::size_t> legend_extent(cairo_t* cr, const Legend& items) {
  double tw = 0;
  for (const auto& i : items) tw = std::max(tw, text_width(cr, i.label, 11));
  return {8 + 26 + 6 + tw + 8, std::min(items.size(), kLegendRows)};
}

// How much of the data lies under the box (line samples every 2 px, markers with a margin).
std::size_t covered(const Axes& ax, const Box& b0, const Shapes& d, double clearance = 0) {
  const Box b{b0.x - clearance, b0.y - clearance, b0.w + 2 * clearance, b0.h + 2 * clearance};
  const Box lb{b.x - 3, b.y - 3, b.w + 6, b.h + 6}, pb{b.x - 8, b.y - 8, b.w + 16, b.h + 16};
  std::size_t n = 0;
  for (const auto& l : d.lines)
    for (std::size_t i = 0; i < l.size(); ++i) {
      const double x1 = ax.X(l[i].first), y1 = ax.Y(l[i].second);
      if (!std::isfinite(x1) || !std::isfinite(y1)) continue;
      if (lb.contains(x1, y1)) ++n;
      if (i == 0) continue;
      const double x0 = ax.X(l[i - 1].first), y0 = ax.Y(l[i - 1].second);
      if (!std::isfinite(x0) || !std::isfinite(y0)) continue;
      const int k = std::min(2000, static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 2));
      for (int s = 1; s < k; ++s) n += lb.contains(x0 + (x1 - x0) * s / k, y0 + (y1 - y0) * s / k);
    }
  for (const auto& [x, y] : d.points)
    if (pb.contains(ax.X(x), ax.Y(y))) n += 10;
  return n;
}

}  // namespace

namespace {

// The inside candidate of the axes that covers no data (the first such), else the one that covers
// the least; `free` says whether it covers none.
Box inside_candidate(const Axes& ax, double lw, double lh, const Shapes& data, bool& free) {
  const double m = 8, x = ax.px(), y = ax.py(), w = ax.pw(), h = ax.ph();
  const double l = x + m, r = x + w - m - lw, t = y + m, b = y + h - m - lh;
  const double cx = x + (w - lw) / 2, cy = y + (h - lh) / 2;
  std::size_t best_n = static_cast<std::size_t>(-1);
  Box best{r, t, lw, lh};
  free = false;
  if (lw + 2 * m >= w || lh + 2 * m >= h) return best;
  const Box cands[] = {{r, t, lw, lh},  {l, t, lw, lh},  {r, b, lw, lh},  {l, b, lw, lh},
                       {cx, t, lw, lh}, {cx, b, lw, lh}, {r, cy, lw, lh}, {l, cy, lw, lh}};
  // First a place well clear of the data (30 px), then any place it does not cover.
  for (const Box& c : cands)
    if (covered(ax, c, data, 30) == 0) {
      free = true;
      return c;
    }
  for (const Box& c : cands) {
    const std::size_t n = covered(ax, c, data);
    if (n == 0) {
      free = true;
      return c;
    }
    if (n < best_n) best_n = n, best = c;
  }
  return best;
}

}  // namespace

Placement place_legend(cairo_t* cr, const Box& area, const Legend& items, const Shapes& data,
                       const std::function<Axes(const Box&)>& make_axes) {
  Axes ax = make_axes(area);
  if (items.empty()) return {ax, {}, 1, false};
  const auto [lw, rows] = legend_extent(cr, items);
  const double lh = kRow * static_cast<double>(rows) + 8;
  bool free = false;
  const Box in = inside_candidate(ax, lw, lh, data, free);
  if (free) return {ax, in, 1, false};
  // Outside, right of the plot: when the plot keeps 60% of its width.
  if (area.w - lw - 14 >= 0.6 * area.w) {
    const Box a2{area.x, area.y, area.w - lw - 14, area.h};
    return {make_axes(a2), {area.x + area.w - lw, area.y, lw, lh}, 1, true};
  }
  // Outside, below the x axis's label, in as many columns as the picture's width holds.
  const double left = g_canvas_w > 0 ? 10 : area.x, room = g_canvas_w > 0 ? g_canvas_w - 20 : area.w;
  const int cols = std::max(1, static_cast<int>((room + 10) / (lw + 10)));
  const std::size_t nrows =
      (std::min(items.size(), kLegendRows) + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols);
  const double bh = kRow * static_cast<double>(nrows) + 8;
  if (area.h - bh - 46 >= 0.4 * area.h) {
    const Box a2{area.x, area.y, area.w, area.h - bh - 46};
    const double bw = std::min(room, cols * (lw + 10) - 10);
    return {make_axes(a2), {left + (room - bw) / 2, a2.y + a2.h + 46, bw, bh}, cols, true};
  }
  return {ax, in, 1, false};  // no room anywhere: where it covers the least
}

Placement place_legend(cairo_t* cr, const Axes& ax, const Legend& items, const Shapes& data) {
  if (items.empty()) return {ax, {}, 1, false};
  const auto [lw, rows] = legend_extent(cr, items);
  bool free = false;
  return {ax, inside_candidate(ax, lw, kRow * static_cast<double>(rows) + 8, data, free), 1, false};
}

void legend(cairo_t* cr, const Placement& p, const Legend& items) {
  if (items.empty() || p.legend.w <= 0) return;
  const std::size_t shown = std::min(items.size(), kLegendRows);
  const int cols = std::max(1, p.columns);
  const double cw = cols == 1 ? p.legend.w : (p.legend.w + 10) / cols;
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_rectangle(cr, p.legend.x, p.legend.y, p.legend.w, p.legend.h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  const std::size_t per_col = (shown + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols);
  for (std::size_t i = 0; i < shown; ++i) {
    const double x = p.legend.x + cw * static_cast<double>(i / per_col);
    const double yy = p.legend.y + 16 + kRow * static_cast<double>(i % per_col);
    const LegendItem& it = items[i];
    const double gx = x + 19, gy = yy - 4;
    set_color(cr, it.colour);
    cairo_set_line_width(cr, 1.5);
    switch (it.glyph) {
      case Glyph::Line:
      case Glyph::Dashed: {
        const double dash[] = {4.0, 3.0};
        if (it.glyph == Glyph::Dashed) cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_width(cr, 3);
        cairo_move_to(cr, x + 8, gy);
        cairo_line_to(cr, x + 30, gy);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        break;
      }
      case Glyph::Dot: marker_circle(cr, gx, gy, 4, true); break;
      case Glyph::Circle: marker_circle(cr, gx, gy, 5, false); break;
      case Glyph::Star: marker_star(cr, gx, gy, 8), cairo_fill(cr); break;
      case Glyph::Triangle: marker_triangle(cr, gx, gy + 1, 7), cairo_stroke(cr); break;
      case Glyph::Square: marker_square(cr, gx, gy, 5), cairo_fill(cr); break;
      case Glyph::Diamond: marker_diamond(cr, gx, gy, 6), cairo_fill(cr); break;
      case Glyph::Band:
        set_color(cr, it.colour, 0.25), cairo_rectangle(cr, x + 8, gy - 6, 22, 12), cairo_fill(cr);
        break;
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 36, yy, i + 1 == shown && shown < items.size() ? "..." : it.label, 11);
  }
  cairo_restore(cr);
  if (g_layout) g_layout->legends.push_back(p.legend);
}

void colour_bar(cairo_t* cr, const Box& bar, double lo, double hi, const std::function<double(double)>& scaled,
                const std::string& label, const std::function<Rgb(double)>& colour_of) {
  cairo_save(cr);
  // One linear gradient (a single element in SVG and PDF) through 33 stops of the colour map.
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, bar.y + bar.h, 0, bar.y);
  for (int i = 0; i <= 32; ++i) {
    const Rgb c = colour_of(i / 32.0);
    cairo_pattern_add_color_stop_rgb(grad, i / 32.0, c.r, c.g, c.b);
  }
  cairo_set_source(cr, grad);
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_stroke(cr);
  // Ticks at round values above the minimum (1, 2, 5 per decade: the scale may be log-like),
  // placed where their colour is, none closer than 13 px to the last.
  std::vector<double> tv{lo};
  const double span = hi - lo;
  if (span > 0)
    for (int d = static_cast<int>(std::floor(std::log10(span))) - 3; d <= static_cast<int>(std::ceil(std::log10(span)));
         ++d)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = lo + m * std::pow(10.0, d);
        if (v > lo && v <= hi) tv.push_back(v);
      }
  double last_y = 1e9;
  for (double v : tv) {
    const double y = bar.y + bar.h * (1 - std::clamp(scaled(v), 0.0, 1.0));
    if (std::abs(y - last_y) < 13) continue;  // labels would overlap
    last_y = y;
    cairo_move_to(cr, bar.x + bar.w, y);
    cairo_line_to(cr, bar.x + bar.w + 4, y);
    cairo_stroke(cr);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    text(cr, bar.x + bar.w + 6, y + 4, buf, 10);
  }
  cairo_save(cr);
  cairo_translate(cr, bar.x - 6, bar.y + bar.h / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, label, 11, 0.5);
  cairo_restore(cr);
  cairo_restore(cr);
}

namespace {

using Pt = std::pair<double, double>;

// Douglas-Peucker: the points of l[a..b] that keep it within tol of the original.
void simplify(const std::vector<Pt>& l, std::size_t a, std::size_t b, double tol, std::vector<char>& keep) {
  if (b <= a + 1) return;
  const double dx = l[b].first - l[a].first, dy = l[b].second - l[a].second, len = std::hypot(dx, dy);
  double worst = -1;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    const double d = len > 1e-12 ? std::abs(dy * (l[i].first - l[a].first) - dx * (l[i].second - l[a].second)) / len
                                 : std::hypot(l[i].first - l[a].first, l[i].second - l[a].second);
    if (d > worst) worst = d, at = i;
  }
  if (worst <= tol) return;
  keep[at] = 1;
  simplify(l, a, at, tol, keep);
  simplify(l, at, b, tol, keep);
}

}  // namespace

std::size_t contour(cairo_t* cr, const Axes& ax, const std::vector<double>& g, int nx, int ny, double level, bool label,
                    double tolerance_px) {
  const double dx = (ax.x1() - ax.x0()) / (nx - 1), dy = (ax.y1() - ax.y0()) / (ny - 1);
  const auto at = [&](int i, int j) { return g[static_cast<std::size_t>(j) * nx + i]; };
  // Every crossing lies on one grid edge; a segment joins two of them. Edge ids: 2 (j nx + i) for
  // the edge (i, j)-(i+1, j), + 1 for (i, j)-(i, j+1).
  struct Seg {
    long long e[2];
    Pt p[2];
  };
  std::vector<Seg> segs;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise from bottom-left; edge crossings by linear interpolation.
      const double v[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      const double cx[4] = {ax.x0() + i * dx, ax.x0() + (i + 1) * dx, ax.x0() + (i + 1) * dx, ax.x0() + i * dx};
      const double cy[4] = {ax.y0() + j * dy, ax.y0() + j * dy, ax.y0() + (j + 1) * dy, ax.y0() + (j + 1) * dy};
      const long long base = static_cast<long long>(j) * nx + i;
      const long long eid[4] = {2 * base, 2 * (base + 1) + 1, 2 * (base + nx), 2 * base + 1};
      Pt p[4];
      long long ids[4];
      int n = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((v[a] < level) != (v[b] < level)) {
          const double t = (level - v[a]) / (v[b] - v[a]);
          p[n] = {ax.X(cx[a] + t * (cx[b] - cx[a])), ax.Y(cy[a] + t * (cy[b] - cy[a]))};
          ids[n] = eid[e];
          ++n;
        }
      }
      for (int k = 0; k + 1 < n; k += 2) segs.push_back({{ids[k], ids[k + 1]}, {p[k], p[k + 1]}});
    }
  // Chain the segments through their shared crossings into lines.
  std::map<long long, std::vector<std::size_t>> by_edge;
  for (std::size_t s = 0; s < segs.size(); ++s)
    for (long long e : segs[s].e) by_edge[e].push_back(s);
  std::vector<char> used(segs.size(), 0);
  std::vector<std::vector<Pt>> lines;
  const auto walk = [&](std::size_t s, int end, std::vector<Pt>& out) {
    // Follow from segment s out of its end `end` until the chain stops or closes.
    for (;;) {
      const long long e = segs[s].e[end];
      std::size_t next = segs.size();
      for (std::size_t c : by_edge[e])
        if (!used[c]) next = c;
      if (next == segs.size()) return;
      used[next] = 1;
      const int in = segs[next].e[0] == e ? 0 : 1;
      out.push_back(segs[next].p[1 - in]);
      s = next;
      end = 1 - in;
    }
  };
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    std::vector<Pt> fwd{segs[s].p[0], segs[s].p[1]}, back;
    walk(s, 1, fwd);
    walk(s, 0, back);
    std::vector<Pt> l(back.rbegin(), back.rend());
    l.insert(l.end(), fwd.begin(), fwd.end());
    lines.push_back(std::move(l));
  }
  std::size_t drawn = 0, longest = 0;
  double longest_len = -1;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const auto& l = lines[li];
    std::vector<char> keep(l.size(), 0);
    keep.front() = keep.back() = 1;
    simplify(l, 0, l.size() - 1, tolerance_px, keep);
    bool first = true;
    for (std::size_t i = 0; i < l.size(); ++i)
      if (keep[i]) {
        if (first)
          cairo_move_to(cr, l[i].first, l[i].second);
        else
          cairo_line_to(cr, l[i].first, l[i].second);
        first = false;
        ++drawn;
      }
    double len = 0;
    for (std::size_t i = 1; i < l.size(); ++i)
      len += std::hypot(l[i].first - l[i - 1].first, l[i].second - l[i - 1].second);
    if (len > longest_len) longest_len = len, longest = li;
  }
  cairo_stroke(cr);
  if (label && !lines.empty() && longest_len > 60) {
    const auto& l = lines[longest];
    const Pt p = l[l.size() / 3];
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", level);
    cairo_save(cr);
    const double tw = text_width(cr, buf, 9);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.75);
    cairo_rectangle(cr, p.first - tw / 2 - 2, p.second - 7, tw + 4, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    text(cr, p.first, p.second + 2, buf, 9, 0.5);
    cairo_restore(cr);
  }
  return drawn;
}

void raster(cairo_t* cr, const Axes& ax, const std::vector<Rgb>& cells, int nx, int ny) {
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, nx, ny);
  cairo_surface_flush(img);
  unsigned char* d = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  const auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Rgb& c = cells[static_cast<std::size_t>(j) * nx + i];
      *reinterpret_cast<std::uint32_t*>(d + (ny - 1 - j) * stride + 4 * i) =
          (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
    }
  cairo_surface_mark_dirty(img);
  cairo_save(cr);
  ax.clip(cr);
  cairo_translate(cr, ax.px(), ax.py());
  cairo_scale(cr, ax.pw() / nx, ax.ph() / ny);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

void render(const std::string& base, int w, int h, bool svg, const std::function<void(cairo_t*, int, int)>& draw,
            std::vector<std::string>& files, bool pdf, std::vector<PictureLayout>* layouts) {
  PictureLayout layout;
  layout.name = base.substr(base.find_last_of('/') + 1);
  layout.width = w;
  layout.height = h;
  const auto paint = [&](cairo_surface_t* s, bool record) {
    cairo_t* cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    g_canvas_w = w, g_canvas_h = h;
    g_layout = record ? &layout : nullptr;
    draw(cr, w, h);
    g_layout = nullptr;
    cairo_destroy(cr);
  };
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  paint(img, true);
  const std::string png = base + ".png";
  const cairo_status_t st = cairo_surface_write_to_png(img, png.c_str());
  cairo_surface_destroy(img);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error(png + ": " + cairo_status_to_string(st));
  files.push_back(png);
  if (layouts) layouts->push_back(std::move(layout));
  const auto vector_file = [&](const std::string& path, cairo_surface_t* s) {
    paint(s, false);
    cairo_surface_finish(s);
    const cairo_status_t ss = cairo_surface_status(s);
    cairo_surface_destroy(s);
    if (ss != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path + ": " + cairo_status_to_string(ss));
    files.push_back(path);
  };
  if (svg) vector_file(base + ".svg", cairo_svg_surface_create((base + ".svg").c_str(), w, h));
  if (pdf) vector_file(base + ".pdf", cairo_pdf_surface_create((base + ".pdf").c_str(), w, h));
}

}  // namespace swarm::report
