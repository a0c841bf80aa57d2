#include "surface_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "swarm/core/quantile.hpp"
#include "tracking_run.hpp"

namespace swarm::report {

std::optional<surface::SurfaceEpisode> surface_run(sqlite3* db, const field::Field& f) {
  return surface_episode(mission_record(db), f);
}

nlohmann::json surface_summary(const surface::SurfaceEpisode& e, double level) {
  const std::size_t n = e.steps.size(), from = n / 2;
  std::vector<double> lv, dv;
  std::size_t within = 0;
  for (std::size_t k = from; k < n; ++k) {
    lv.push_back(std::abs(e.centre_value[k] - level));
    dv.push_back(std::abs(e.direction_error[k]));
    within += dv.back() <= 20.0;
  }
  const auto median = [](const std::vector<double>& v) { return core::median(v).value_or(0.0); };
  const auto& last = e.steps.back();
  return {{"steps", n},
          {"from_step", from < n ? e.steps[from].k : 0},
          {"level", level},
          {"level_error_median", median(lv)},
          {"level_error_max", lv.empty() ? 0.0 : *std::max_element(lv.begin(), lv.end())},
          {"direction_error_deg_median", median(dv)},
          {"fraction_within_20deg", dv.empty() ? 0.0 : static_cast<double>(within) / static_cast<double>(dv.size())},
          {"final_centre", {last.centre.x(), last.centre.y(), last.centre.z()}},
          {"final_true_value", last.true_value},
          {"final_estimated_value", last.estimated_value}};
}

}  // namespace swarm::report
