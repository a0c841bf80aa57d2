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

double canvas_width() { return g_canvas_w; }
PictureLayout* canvas_layout() { return g_layout; }

double text_width(cairo_t* cr, const std::string& s, double size) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

double PlotLayout::X(double x) const {
  if (log_x) return area.x + (std::log10(x) - std::log10(x0)) / (std::log10(x1) - std::log10(x0)) * area.w;
  return area.x + (x - x0) / (x1 - x0) * area.w;
}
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

Axes& Axes::log_x(const std::vector<double>& ticks) {
  log_x_ = true;
  if (!(x1_ > 0) || !std::isfinite(x1_)) x1_ = 10;
  if (!(x0_ > 0) || !std::isfinite(x0_) || x0_ >= x1_) x0_ = x1_ / 10;
  log_x_ticks_.clear();
  for (double t : ticks)
    if (t >= x0_ && t <= x1_) log_x_ticks_.push_back(t);
  return *this;
}

double Axes::X(double x) const {
  if (log_x_) {
    if (!(x > 0)) return std::nan("");
    return px_ + (std::log10(x) - std::log10(x0_)) / (std::log10(x1_) - std::log10(x0_)) * pw_;
  }
  return px_ + (x - x0_) / (x1_ - x0_) * pw_;
}

std::vector<double> Axes::x_ticks() const {
  if (!log_x_) return ticks(x0_, x1_);
  return log_x_ticks_.empty() ? log_ticks(x0_, x1_) : log_x_ticks_;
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
  for (double t : x_ticks()) text(cr, X(t), py_ + ph_ + 16, fmt_tick(t), 11, 0.5);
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
  if (g_layout) g_layout->plots.push_back({{px_, py_, pw_, ph_}, x0_, x1_, y0_, y1_, log_y_, log_x_});
}

void Axes::grid(cairo_t* cr) const {
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.3);
  for (double t : x_ticks()) {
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
