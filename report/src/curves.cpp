// Figures against one x in a grid of panels (report/curves.hpp).
#include "swarm/report/curves.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "plot.hpp"

namespace swarm::report {
namespace {

constexpr double kTitle = 40, kFoot = 28;                           // the picture's title and footnote rows
constexpr double kLeft = 80, kRight = 20, kTop = 34, kBottom = 52;  // a panel's plot area in its cell
// (Filled in the legend as in the plot.)
constexpr Glyph kGlyphs[] = {Glyph::Dot, Glyph::Square, Glyph::Diamond, Glyph::Star};
constexpr Rgb kBoundColour{0.35, 0.35, 0.35};

// The marker of glyph g at (x, y), filled, or hollow for a bound.
void marker(cairo_t* cr, Glyph g, double x, double y, bool hollow) {
  switch (g) {
    case Glyph::Square: marker_square(cr, x, y, 5); break;
    case Glyph::Triangle: marker_triangle(cr, x, y + 1, 7); break;
    case Glyph::Diamond: marker_diamond(cr, x, y, 6); break;
    case Glyph::Star: marker_star(cr, x, y, 8); break;
    default: cairo_new_sub_path(cr), cairo_arc(cr, x, y, 4.5, 0, 2 * M_PI); break;
  }
  if (hollow) {
    cairo_set_line_width(cr, 1.8);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

// The y range of a panel: its finite values (positive ones on a log axis), widened.
std::pair<double, double> y_range(const CurvePanel& p) {
  Range r;
  for (const auto& c : p.curves)
    for (const auto& pt : c.points)
      if (!p.log_y || pt.y > 0) r.add(pt.y);
  if (p.log_y) {
    if (!(r.hi >= r.lo)) return {0.1, 10.0};
    return {r.lo / 1.8, r.hi * 1.8};
  }
  r.add(0.0);  // a linear figure starts at zero, so that its heights compare honestly
  return {std::min(0.0, r.lo * 1.1), r.hi > 0 ? r.hi * 1.1 : 1.0};
}

}  // namespace

std::vector<std::string> curve_panels_picture(const CurvePanels& c, const std::string& out_dir,
                                              std::vector<PictureLayout>* layouts, int width, int height) {
  // Every curve's style, by label, in the order the labels first appear.
  std::map<std::string, std::size_t> style;
  Legend items;
  bool any_bound = false;
  Range xr;
  for (const auto& p : c.panels)
    for (const auto& cv : p.curves) {
      if (style.emplace(cv.label, style.size()).second) {
        const std::size_t s = style[cv.label];
        items.push_back({palette(s), cv.label, kGlyphs[s % std::size(kGlyphs)]});
      }
      for (const auto& pt : cv.points) {
        if (!c.log_x || pt.x > 0) xr.add(pt.x);
        any_bound = any_bound || (pt.bound && std::isfinite(pt.y));
      }
    }
  if (any_bound) items.push_back({kBoundColour, "hollow: a bound, not a value (note beside it)", Glyph::Circle});
  double x0 = xr.lo, x1 = xr.hi;
  if (c.log_x) {
    x0 = xr.hi >= xr.lo ? xr.lo / 1.3 : 1.0;
    x1 = xr.hi >= xr.lo ? xr.hi * 1.3 : 10.0;
  } else {
    xr.pad(0.05);
    x0 = xr.lo, x1 = xr.hi;
  }
  const int cols = std::max(1, c.columns);
  const int rows = std::max(1, (static_cast<int>(c.panels.size()) + cols - 1) / cols);

  std::vector<std::string> files;
  const std::string base = (std::filesystem::path(out_dir) / c.name).string();
  render(
      base, width, height, false,
      [&](cairo_t* cr, int w, int h) {
        set_color(cr, {0, 0, 0});
        text(cr, w / 2.0, 26, c.title, 16, 0.5);
        const double cw = w / static_cast<double>(cols), ch = (h - kTitle - kFoot) / static_cast<double>(rows);
        for (std::size_t i = 0; i < c.panels.size(); ++i) {
          const CurvePanel& p = c.panels[i];
          const double cx = cw * static_cast<double>(i % static_cast<std::size_t>(cols));
          const double cy = kTitle + ch * static_cast<double>(i / static_cast<std::size_t>(cols));
          const auto [y0, y1] = y_range(p);
          Axes ax(cx + kLeft, cy + kTop, cw - kLeft - kRight, ch - kTop - kBottom, x0, x1, y0, y1, p.log_y);
          if (c.log_x) ax.log_x(c.x_ticks);
          ax.grid(cr);
          Shapes data;
          cairo_save(cr);
          ax.clip(cr);
          std::map<double, int> notes_at;  // how many notes are already at this x (they stack downwards)
          for (const auto& cv : p.curves) {
            const std::size_t s = style[cv.label];
            const Glyph g = kGlyphs[s % std::size(kGlyphs)];
            std::vector<CurvePoint> pts;
            for (const auto& pt : cv.points)
              if (std::isfinite(pt.y) && std::isfinite(ax.X(pt.x)) && std::isfinite(ax.Y(pt.y))) pts.push_back(pt);
            std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
            std::vector<double> xs, ys;
            for (const auto& pt : pts) {
              xs.push_back(pt.x);
              ys.push_back(pt.bound ? std::nan("") : pt.y);  // a bound breaks the line
              data.point(pt.x, pt.y);
            }
            data.line(xs, ys);
            set_color(cr, palette(s));
            cairo_set_line_width(cr, 2.0);
            polyline(cr, ax, xs, ys);
            for (const auto& pt : pts) {
              set_color(cr, palette(s));
              marker(cr, g, ax.X(pt.x), ax.Y(pt.y), pt.bound);
              if (pt.note.empty()) continue;
              const int k = notes_at[pt.x]++;
              const double tx = ax.X(pt.x) + 9, ty = ax.Y(pt.y) + 4 + 12 * k;
              // Left of the marker when the note would leave the plot on the right.
              const bool left = tx + text_width(cr, pt.note, 10) > ax.px() + ax.pw();
              text(cr, left ? ax.X(pt.x) - 9 : tx, ty, pt.note, 10, left ? 1.0 : 0.0);
            }
          }
          cairo_restore(cr);
          ax.frame(cr, p.title, c.xlabel, p.ylabel);
          if (i == 0) legend(cr, place_legend(cr, ax, items, data), items);
        }
        set_color(cr, {0.2, 0.2, 0.2});
        text(cr, 10, h - 10, c.footnote, 11, 0.0);
      },
      files, false, layouts);
  return files;
}

}  // namespace swarm::report
