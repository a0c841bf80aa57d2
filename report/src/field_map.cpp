// A field drawn as a map: the colour bar, contours (marching squares, simplified) and the raster
// of a grid of values.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "plot.hpp"

namespace swarm::report {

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

}  // namespace swarm::report
