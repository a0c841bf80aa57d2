#pragma once
// A histogram of one figure over a sweep's episodes (`swarm sweep --out`): the values' counts in
// bins, their median, and, where the thesis reports the figure, its tolerance band shaded and
// labelled with the thesis's words. PNG, and a PDF beside it when asked.
#include <optional>
#include <string>
#include <vector>

#include "swarm/report/layout.hpp"

namespace swarm::report {

// The thesis's figure for this distribution: the range [lo, hi] that passes and how the thesis
// states it ("switch to cooperation at k = 27").
struct ThesisMark {
  double lo = 0.0, hi = 0.0;
  std::string label;
};

struct Distribution {
  std::string name;                  // base name of the files ("steps_to_source")
  std::string title;                 // "thesis-6.3.1-r10: steps to the source"
  std::string xlabel;                // "steps"
  std::vector<double> values;        // one per episode (or per group); non-finite values are left out
  bool integer = true;               // whole-number values: one bin per value when the range is small
  std::string counted = "episodes";  // what a value is, for the legend ("groups")
  std::size_t of = 0;                // out of how many (the legend says "2 of 5 episodes"; 0: not said)
  std::optional<ThesisMark> thesis;
};

// Draws `d` into out_dir/<name>.png (and .pdf with pdf); returns the files written, appends the
// PNG's layout to `layouts` when given. Throws std::runtime_error when a file cannot be written.
std::vector<std::string> distribution_picture(const Distribution& d, const std::string& out_dir, bool pdf = true,
                                              std::vector<PictureLayout>* layouts = nullptr, int width = 800,
                                              int height = 500);

}  // namespace swarm::report
