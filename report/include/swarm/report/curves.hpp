#pragma once
// Figures against one x in a grid of panels (`swarm bench --scaling`: ready time, CPU seconds,
// datagrams and RSS against the number of agents). Each panel draws its curves as markers joined
// by lines; a curve keeps its colour and marker in every panel (by label). A point that is only a
// bound (a swarm size that was not all ready by the end of its run) is drawn hollow, not joined,
// with its note beside it ("134 of 200"). One legend, in the first panel. PNG.
#include <string>
#include <vector>

#include "swarm/report/layout.hpp"

namespace swarm::report {

struct CurvePoint {
  double x = 0.0, y = 0.0;  // a non-finite y is left out
  bool bound = false;       // y is a bound, not a value: hollow marker, not joined
  std::string note;         // written beside the marker (empty: none)
};

struct Curve {
  std::string label;  // the legend's words; the same label is the same colour and marker in every panel
  std::vector<CurvePoint> points;
};

struct CurvePanel {
  std::string title, ylabel;
  bool log_y = false;
  std::vector<Curve> curves;
};

struct CurvePanels {
  std::string name;    // base name of the file ("scaling")
  std::string title;   // over the whole picture
  std::string xlabel;  // under every panel
  bool log_x = false;
  std::vector<double> x_ticks;  // where the x axis is labelled (empty: the axis's own ticks)
  int columns = 2;
  std::vector<CurvePanel> panels;
  std::string footnote;  // one line under the panels (what a hollow marker means, ...)
};

// Draws `c` into out_dir/<name>.png; returns the files written and appends the PNG's layout to
// `layouts` when given. Throws std::runtime_error when the file cannot be written.
std::vector<std::string> curve_panels_picture(const CurvePanels& c, const std::string& out_dir,
                                              std::vector<PictureLayout>* layouts = nullptr, int width = 1200,
                                              int height = 900);

}  // namespace swarm::report
