#pragma once
// Where a picture's parts went: every plot area with its data ranges, every legend box and every
// piece of text with its extents, in pixels of the picture (origin top left). make_report and the
// mission pictures return one per picture drawn, so a caller (and the tests) can check that no
// text leaves the picture and no legend covers the data, without reading the pixels back.
#include <string>
#include <vector>

namespace swarm::report {

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return px >= x && px <= x + w && py >= y && py <= y + h; }
  bool inside(double W, double H) const { return x >= 0 && y >= 0 && x + w <= W && y + h <= H; }
};

struct PlotLayout {
  Box area;                               // the plot area (the frame)
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // its data ranges (y0, y1 in data units also on a log axis)
  bool log_y = false;
  bool log_x = false;
  // Data coordinates to pixels, as the plot drew them.
  double X(double x) const;
  double Y(double y) const;
};

struct TextLayout {
  std::string text;
  Box box;  // ink extents
};

struct PictureLayout {
  std::string name;  // the picture's base name, e.g. "trajectories"
  int width = 0, height = 0;
  std::vector<PlotLayout> plots;
  std::vector<Box> legends;
  std::vector<TextLayout> texts;
};

}  // namespace swarm::report
