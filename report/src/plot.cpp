#include "plot.hpp"

#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace swarm::report {

Rgb palette(std::size_t i) {
  static const Rgb c[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                          {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                          {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  return c[i % (sizeof c / sizeof c[0])];
}

Rgb colormap(double t) {
  static const Rgb stops[] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  const Rgb a = stops[i], b = stops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

Axes::Axes(double px, double py, double pw, double ph, double x0, double x1, double y0, double y1)
    : px_(px), py_(py), pw_(pw), ph_(ph), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  const auto widen = [](double& a, double& b) {
    if (!std::isfinite(a) || !std::isfinite(b)) a = 0, b = 1;
    if (b - a < 1e-12) {
      const double m = std::max(1.0, std::abs(a)) * 0.05;
      a -= m;
      b += m;
    }
  };
  widen(x0_, x1_);
  widen(y0_, y1_);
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
  for (double t = std::ceil(a / step) * step; t <= b + step * 1e-9; t += step) out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

void set_color(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double align) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

static std::string fmt_tick(double v) {
  char buf[32];
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3))
    std::snprintf(buf, sizeof buf, "%.1e", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void Axes::frame(cairo_t* cr, const std::string& title, const std::string& xlabel, const std::string& ylabel) const {
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  for (double t : ticks(x0_, x1_)) {
    cairo_move_to(cr, X(t), py_);
    cairo_line_to(cr, X(t), py_ + ph_);
  }
  for (double t : ticks(y0_, y1_)) {
    cairo_move_to(cr, px_, Y(t));
    cairo_line_to(cr, px_ + pw_, Y(t));
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, px_, py_, pw_, ph_);
  cairo_stroke(cr);
  for (double t : ticks(x0_, x1_)) text(cr, X(t), py_ + ph_ + 16, fmt_tick(t), 11, 0.5);
  for (double t : ticks(y0_, y1_)) text(cr, px_ - 6, Y(t) + 4, fmt_tick(t), 11, 1.0);
  text(cr, px_ + pw_ / 2, py_ - 12, title, 15, 0.5);
  text(cr, px_ + pw_ / 2, py_ + ph_ + 36, xlabel, 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, px_ - 55, py_ + ph_ / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, ylabel, 12, 0.5);
  cairo_restore(cr);
  cairo_restore(cr);
}

void Axes::clip(cairo_t* cr) const {
  cairo_rectangle(cr, px_, py_, pw_, ph_);
  cairo_clip(cr);
}

void polyline(cairo_t* cr, const Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys) {
  bool pen = false;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      pen = false;
      continue;
    }
    if (pen)
      cairo_line_to(cr, ax.X(xs[i]), ax.Y(ys[i]));
    else
      cairo_move_to(cr, ax.X(xs[i]), ax.Y(ys[i]));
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

void legend(cairo_t* cr, const Axes& ax, const std::vector<std::pair<Rgb, std::string>>& items) {
  if (items.empty()) return;
  const std::size_t shown = std::min<std::size_t>(items.size(), 16);
  const double w = 150, h = 18.0 * static_cast<double>(shown) + 8, x = ax.px() + ax.pw() - w - 8, y = ax.py() + 8;
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill(cr);
  for (std::size_t i = 0; i < shown; ++i) {
    const double yy = y + 16 + 18.0 * static_cast<double>(i);
    set_color(cr, items[i].first);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, x + 8, yy - 4);
    cairo_line_to(cr, x + 30, yy - 4);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 36, yy, i + 1 == shown && shown < items.size() ? "..." : items[i].second, 11);
  }
  cairo_restore(cr);
}

void contour(cairo_t* cr, const Axes& ax, const std::vector<double>& g, int nx, int ny, double level) {
  const double dx = (ax.x1() - ax.x0()) / (nx - 1), dy = (ax.y1() - ax.y0()) / (ny - 1);
  const auto at = [&](int i, int j) { return g[static_cast<std::size_t>(j) * nx + i]; };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise from bottom-left; edge crossings by linear interpolation.
      const double v[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      const double cx[4] = {ax.x0() + i * dx, ax.x0() + (i + 1) * dx, ax.x0() + (i + 1) * dx, ax.x0() + i * dx};
      const double cy[4] = {ax.y0() + j * dy, ax.y0() + j * dy, ax.y0() + (j + 1) * dy, ax.y0() + (j + 1) * dy};
      double px[4], py[4];
      int n = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((v[a] < level) != (v[b] < level)) {
          const double t = (level - v[a]) / (v[b] - v[a]);
          px[n] = cx[a] + t * (cx[b] - cx[a]);
          py[n] = cy[a] + t * (cy[b] - cy[a]);
          ++n;
        }
      }
      for (int k = 0; k + 1 < n; k += 2) {
        cairo_move_to(cr, ax.X(px[k]), ax.Y(py[k]));
        cairo_line_to(cr, ax.X(px[k + 1]), ax.Y(py[k + 1]));
      }
    }
  cairo_stroke(cr);
}

void render(const std::string& base, int w, int h, bool svg, const std::function<void(cairo_t*, int, int)>& draw,
            std::vector<std::string>& files) {
  const auto paint = [&](cairo_surface_t* s) {
    cairo_t* cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    draw(cr, w, h);
    cairo_destroy(cr);
  };
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  paint(img);
  const std::string png = base + ".png";
  const cairo_status_t st = cairo_surface_write_to_png(img, png.c_str());
  cairo_surface_destroy(img);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error(png + ": " + cairo_status_to_string(st));
  files.push_back(png);
  if (svg) {
    const std::string path = base + ".svg";
    cairo_surface_t* s = cairo_svg_surface_create(path.c_str(), w, h);
    paint(s);
    cairo_surface_finish(s);
    const cairo_status_t ss = cairo_surface_status(s);
    cairo_surface_destroy(s);
    if (ss != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path + ": " + cairo_status_to_string(ss));
    files.push_back(path);
  }
}

}  // namespace swarm::report
