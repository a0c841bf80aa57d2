#pragma once
// A little plotting over cairo: axes with ticks (linear or log y), lines, markers, legends placed
// where the data is not, a colour map with its bar, labelled and simplified contours, and the
// rendering of one picture to PNG, SVG and PDF. plot.cpp: axes, text, lines, markers, fault marks
// and render; legend.cpp: legends; field_map.cpp: colour bar, contours and raster.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swarm/report/layout.hpp"

namespace swarm::report {

// The range of the finite values added; pad(f) widens it by f of its width (an empty range
// becomes [0, 1]).
struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void pad(double f) {
    if (!(hi >= lo)) lo = 0, hi = 1;
    const double d = std::max(1e-6, hi - lo);
    lo -= f * d;
    hi += f * d;
  }
};

struct Rgb {
  double r, g, b;
};
// Distinct colours for agents / groups (cycled).
Rgb palette(std::size_t i);
// Perceptual-ish colour map, t in [0, 1] (dark blue -> green -> yellow).
Rgb colormap(double t);

// Data-to-pixel mapping of one plot area, with its frame, ticks and labels.
class Axes {
 public:
  // Pixel rectangle of the plot area; data ranges (widened a little when empty). With log_y the y
  // range must be positive (it is clamped to a positive range) and the axis is in decades.
  Axes(double px, double py, double pw, double ph, double x0, double x1, double y0, double y1, bool log_y = false);
  // Makes the x axis logarithmic (in decades; the x range is clamped to a positive one), with its
  // ticks at `ticks` (the decades when empty): a scaling curve over 8 to 1,000 agents.
  Axes& log_x(const std::vector<double>& ticks = {});
  double X(double x) const;
  double Y(double y) const;
  // The grid lines at the ticks: drawn first, beneath the data.
  void grid(cairo_t* cr) const;
  // Draws the frame, ticks, axis labels and the title; the title is made to fit the
  // picture (smaller, then on two lines) rather than cut off.
  void frame(cairo_t* cr, const std::string& title, const std::string& xlabel, const std::string& ylabel) const;
  void clip(cairo_t* cr) const;
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double y0() const { return y0_; }
  double y1() const { return y1_; }
  double px() const { return px_; }
  double py() const { return py_; }
  double pw() const { return pw_; }
  double ph() const { return ph_; }
  bool log_y() const { return log_y_; }
  bool is_log_x() const { return log_x_; }

 private:
  std::vector<double> x_ticks() const;
  double px_, py_, pw_, ph_, x0_, x1_, y0_, y1_;
  bool log_y_;
  bool log_x_ = false;
  std::vector<double> log_x_ticks_;
};

// Nice tick values covering [a, b] (about n of them).
std::vector<double> ticks(double a, double b, int n = 6);

void set_color(cairo_t* cr, Rgb c, double alpha = 1.0);
// The advance width of s in the sans-serif font at `size`.
double text_width(cairo_t* cr, const std::string& s, double size);
// Text at (x, y) (baseline), align 0 left, 0.5 centred, 1 right. Returns its ink box.
Box text(cairo_t* cr, double x, double y, const std::string& s, double size = 12, double align = 0.0);
void polyline(cairo_t* cr, const Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys);
void marker_circle(cairo_t* cr, double x, double y, double r, bool filled);
void marker_triangle(cairo_t* cr, double x, double y, double r);
void marker_star(cairo_t* cr, double x, double y, double r);
void marker_square(cairo_t* cr, double x, double y, double r);
void marker_diamond(cairo_t* cr, double x, double y, double r);
// An arrow from (x0, y0) to (x1, y1) in pixels with a filled head.
void arrow(cairo_t* cr, double x0, double y0, double x1, double y1, double head = 9);

// Faults over a plot whose x axis is `x_of(step)`: windows shaded, instants as dashed lines, each
// labelled at the bottom of the plot.
struct StepMark;
inline constexpr Rgb kFaultColour{0.45, 0.3, 0.0};
void fault_marks(cairo_t* cr, const Axes& ax, const std::vector<StepMark>& marks,
                 const std::function<double(std::int64_t)>& x_of);

// A legend line: a coloured glyph and its label.
enum class Glyph { Line, Dashed, Dot, Circle, Star, Triangle, Square, Diamond, Band };
struct LegendItem {
  Rgb colour;
  std::string label;
  Glyph glyph = Glyph::Line;
  LegendItem(Rgb c, std::string l, Glyph g = Glyph::Line) : colour(c), label(std::move(l)), glyph(g) {}
  LegendItem(const std::pair<Rgb, std::string>& p) : colour(p.first), label(p.second) {}  // NOLINT: a line
};
using Legend = std::vector<LegendItem>;

// What a plot draws, in data coordinates, so the legend can be put where it is not.
struct Shapes {
  std::vector<std::vector<std::pair<double, double>>> lines;
  std::vector<std::pair<double, double>> points;  // markers (counted with a margin of 8 px)
  void line(const std::vector<double>& xs, const std::vector<double>& ys);
  void point(double x, double y) { points.emplace_back(x, y); }
};

// The legend lines of fault_marks.
void fault_items(const std::vector<StepMark>& marks, Legend& items);

// A plot area and where its legend goes: inside it in a corner (or edge middle) that no data
// crosses, else outside it (right of the plot when the picture is wide enough, else below), with
// the plot area shrunk to make room. make_axes builds the axes for a pixel rectangle (equal
// scales or not).
struct Placement {
  Axes axes;
  Box legend;
  int columns = 1;
  bool outside = false;
};
Placement place_legend(cairo_t* cr, const Box& area, const Legend& items, const Shapes& data,
                       const std::function<Axes(const Box&)>& make_axes);
// Inside fixed axes only: the corner or edge middle that covers the least data.
Placement place_legend(cairo_t* cr, const Axes& ax, const Legend& items, const Shapes& data);
// Draws the legend in the box place_legend chose (white background, thin frame).
void legend(cairo_t* cr, const Placement& p, const Legend& items);

// A colour bar right of the axes: the colour map over [lo, hi] with ticks, labelled.
// `scaled` maps a value to [0, 1] as the picture's colours do.
void colour_bar(cairo_t* cr, const Box& bar, double lo, double hi, const std::function<double(double)>& scaled,
                const std::string& label, const std::function<Rgb(double)>& colour_of);

// Contours of a grid of values (row-major ny x nx over the axes' data ranges) at `level`, by
// marching squares; the segments are chained into lines and simplified (Douglas-Peucker, to
// `tolerance_px` pixels) before they are drawn. With `label`, the level's value is written on the
// longest line. Returns the number of points drawn.
std::size_t contour(cairo_t* cr, const Axes& ax, const std::vector<double>& grid, int nx, int ny, double level,
                    bool label = false, double tolerance_px = 0.6);

// A raster image over the whole plot area: colour of each grid cell (row-major ny x nx, row 0 at
// the bottom); one embedded image in SVG and PDF, not a rectangle per cell.
void raster(cairo_t* cr, const Axes& ax, const std::vector<Rgb>& cells, int nx, int ny);

// The picture render is painting: its width (0 outside render), and where its parts go (the
// PNG's layout; null for the SVG and PDF and outside render).
double canvas_width();
PictureLayout* canvas_layout();

// Renders `draw` (which gets the cairo context and the picture size) to base + ".png" and, if
// asked, base + ".svg" and base + ".pdf"; appends the files written to `files`, and the layout of
// the PNG to `layouts` when given. Throws std::runtime_error.
void render(const std::string& base, int w, int h, bool svg, const std::function<void(cairo_t*, int, int)>& draw,
            std::vector<std::string>& files, bool pdf = false, std::vector<PictureLayout>* layouts = nullptr);

}  // namespace swarm::report
