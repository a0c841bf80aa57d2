#pragma once
// A little plotting over cairo: axes with ticks, lines, markers, a colour map and contours.
#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

namespace swarm::report {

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
  // Pixel rectangle of the plot area; data ranges (widened a little when empty).
  Axes(double px, double py, double pw, double ph, double x0, double x1, double y0, double y1);
  double X(double x) const { return px_ + (x - x0_) / (x1_ - x0_) * pw_; }
  double Y(double y) const { return py_ + ph_ - (y - y0_) / (y1_ - y0_) * ph_; }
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

 private:
  double px_, py_, pw_, ph_, x0_, x1_, y0_, y1_;
};

// Nice tick values covering [a, b] (about n of them).
std::vector<double> ticks(double a, double b, int n = 6);

void set_color(cairo_t* cr, Rgb c, double alpha = 1.0);
void text(cairo_t* cr, double x, double y, const std::string& s, double size = 12, double align = 0.0);
void polyline(cairo_t* cr, const Axes& ax, const std::vector<double>& xs, const std::vector<double>& ys);
void marker_circle(cairo_t* cr, double x, double y, double r, bool filled);
void marker_triangle(cairo_t* cr, double x, double y, double r);
void marker_star(cairo_t* cr, double x, double y, double r);
// A legend box at the top right of the axes: one line per (colour, label).
void legend(cairo_t* cr, const Axes& ax, const std::vector<std::pair<Rgb, std::string>>& items);

// Contour segments of a grid of values (row-major ny x nx over [x0,x1] x [y0,y1]) at `level`,
// by marching squares, drawn as line segments in data space.
void contour(cairo_t* cr, const Axes& ax, const std::vector<double>& grid, int nx, int ny, double level);

// Renders `draw` (which gets the cairo context and the picture size) to base + ".png" and, if
// svg, base + ".svg"; appends the files written to `files`. Throws std::runtime_error.
void render(const std::string& base, int w, int h, bool svg, const std::function<void(cairo_t*, int, int)>& draw,
            std::vector<std::string>& files);

}  // namespace swarm::report
