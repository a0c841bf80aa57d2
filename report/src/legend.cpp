// Legends: where a legend goes (inside the plot where no data is, else outside it) and how it
// is drawn.
#include <algorithm>
#include <cmath>

#include "plot.hpp"

namespace swarm::report {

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
  const double left = canvas_width() > 0 ? 10 : area.x, room = canvas_width() > 0 ? canvas_width() - 20 : area.w;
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
  if (PictureLayout* layout = canvas_layout()) layout->legends.push_back(p.legend);
}

}  // namespace swarm::report
