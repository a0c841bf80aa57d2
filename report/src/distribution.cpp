// Histograms of a sweep's figures (report/distribution.hpp).
#include "swarm/report/distribution.hpp"
#include "swarm/core/quantile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "plot.hpp"

namespace swarm::report {
namespace {

constexpr double kLeft = 80, kRight = 30, kTop = 50, kBottom = 60;
constexpr Rgb kBars{0.25, 0.45, 0.75}, kMedian{0.1, 0.1, 0.1}, kThesis{0.85, 0.35, 0.1};

double median(const std::vector<double>& v) { return core::median(v).value_or(std::nan("")); }

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

std::vector<std::string> distribution_picture(const Distribution& d, const std::string& out_dir, bool pdf,
                                              std::vector<PictureLayout>* layouts, int width, int height) {
  std::vector<double> v;
  for (double x : d.values)
    if (std::isfinite(x)) v.push_back(x);
  // Bins: one per whole number over a small integer range, else 20 equal bins.
  double lo = 0, hi = 1;
  std::size_t nbins = 1;
  if (!v.empty()) {
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    if (d.integer && *mx - *mn <= 40) {
      lo = *mn - 0.5, hi = *mx + 0.5;
      nbins = static_cast<std::size_t>(std::lround(hi - lo));
    } else {
      // 20 bins over the values, but none narrower than a 60th of the view (values bunched in a
      // wide thesis band stay visible as bars).
      double view = *mx - *mn;
      if (d.thesis) view = std::max({view, d.thesis->hi - *mn, *mx - d.thesis->lo, d.thesis->hi - d.thesis->lo});
      const double bw = std::max({1e-9, (*mx - *mn) / 20.0, view / 60.0});
      nbins = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((*mx - *mn) / bw + 1e-9)));
      const double mid = 0.5 * (*mn + *mx);
      lo = mid - 0.5 * bw * static_cast<double>(nbins), hi = mid + 0.5 * bw * static_cast<double>(nbins);
    }
  }
  std::vector<std::size_t> counts(nbins, 0);
  for (double x : v)
    ++counts[std::min(nbins - 1, static_cast<std::size_t>((x - lo) / (hi - lo) * static_cast<double>(nbins)))];
  const std::size_t top = counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());

  Range xr;
  xr.add(lo), xr.add(hi);
  if (d.integer && hi - lo < 7) xr.add(0.5 * (lo + hi) - 3.5), xr.add(0.5 * (lo + hi) + 3.5);  // a lone bar stays a bar
  if (d.thesis) xr.add(d.thesis->lo), xr.add(d.thesis->hi);
  xr.pad(0.03);
  std::vector<std::string> files;
  const std::string base = (std::filesystem::path(out_dir) / d.name).string();
  render(
      base, width, height, false,
      [&](cairo_t* cr, int w, int h) {
        const Box area{kLeft, kTop, w - kLeft - kRight, h - kTop - kBottom};
        const std::string n = std::to_string(v.size()) + (d.of ? " of " + std::to_string(d.of) : std::string());
        Legend items{{kBars, n + " " + d.counted, Glyph::Band}};
        if (!v.empty()) items.push_back({kMedian, "median " + number(median(v)), Glyph::Dashed});
        if (d.thesis)
          items.push_back(
              {kThesis,
               "thesis: " + d.thesis->label + " (passes " + number(d.thesis->lo) + "-" + number(d.thesis->hi) + ")",
               Glyph::Band});
        Shapes data;
        const double bw = (hi - lo) / static_cast<double>(nbins);
        for (std::size_t i = 0; i < nbins; ++i) {
          const double x0 = lo + bw * static_cast<double>(i);
          data.line({x0, x0, x0 + bw, x0 + bw},
                    {0.0, static_cast<double>(counts[i]), static_cast<double>(counts[i]), 0.0});
          for (int k = 1; k <= 4; ++k)  // the bar's inside too, so that the legend keeps off it
            data.point(x0 + 0.5 * bw, 0.25 * k * static_cast<double>(counts[i]));
        }
        // At least 0..5 so that the count axis's ticks are whole numbers.
        const double ytop = std::max(5.0, 1.15 * static_cast<double>(top));
        const Placement pl = place_legend(
            cr, area, items, data, [&](const Box& a) { return Axes(a.x, a.y, a.w, a.h, xr.lo, xr.hi, 0.0, ytop); });
        const Axes& ax = pl.axes;
        ax.grid(cr);
        cairo_save(cr);
        ax.clip(cr);
        if (d.thesis) {
          set_color(cr, kThesis, 0.25);
          cairo_rectangle(cr, ax.X(d.thesis->lo), ax.py(), ax.X(d.thesis->hi) - ax.X(d.thesis->lo), ax.ph());
          cairo_fill(cr);
        }
        for (std::size_t i = 0; i < nbins; ++i) {
          if (!counts[i]) continue;
          const double x0 = lo + bw * static_cast<double>(i);
          const double px0 = ax.X(x0), px1 = ax.X(x0 + bw), py = ax.Y(static_cast<double>(counts[i]));
          set_color(cr, kBars, 0.85);
          cairo_rectangle(cr, px0 + 0.5, py, std::max(1.0, px1 - px0 - 1.0), ax.Y(0.0) - py);
          cairo_fill(cr);
        }
        if (!v.empty()) {
          const double m = median(v);
          set_color(cr, kMedian);
          cairo_set_line_width(cr, 1.5);
          const double dash[] = {6.0, 4.0};
          cairo_set_dash(cr, dash, 2, 0);
          cairo_move_to(cr, ax.X(m), ax.py());
          cairo_line_to(cr, ax.X(m), ax.py() + ax.ph());
          cairo_stroke(cr);
          cairo_set_dash(cr, nullptr, 0, 0);
        }
        cairo_restore(cr);
        if (v.empty()) {
          set_color(cr, kMedian);
          text(cr, ax.px() + ax.pw() / 2, ax.py() + ax.ph() / 2, "no episode gave a value", 14, 0.5);
        }
        ax.frame(cr, d.title, d.xlabel, "count");
        legend(cr, pl, items);
      },
      files, pdf, layouts);
  return files;
}

}  // namespace swarm::report
