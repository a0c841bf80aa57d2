#include "surface_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "swarm/recorder/query.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::report {

std::optional<surface::SurfaceEpisode> surface_run(sqlite3* db, const field::Field& f) {
  using recorder::Query;
  std::map<std::int64_t, std::map<std::int64_t, Vec3>> poses;  // step -> agent -> position (last life)
  {
    Query q(db, "SELECT agent_id, step, x, y, z FROM poses ORDER BY agent_id, incarnation, id");
    while (q.next()) poses[q.i(1)][q.i(0)] = Vec3(q.d(2), q.d(3), q.d(4));
  }
  surface::SurfaceEpisode e;
  Query q(db, "SELECT step, cx, cy, cz, state FROM estimates WHERE filter = 'surface' ORDER BY step, id");
  std::int64_t last_step = -1;
  while (q.next()) {
    if (q.i(0) == last_step) continue;  // one estimate per step
    const auto state = nlohmann::json::parse(q.s(4), nullptr, false);
    if (!state.is_array() || state.size() != 10) continue;
    const auto x = [&](std::size_t i) { return state[i].get<double>(); };
    last_step = q.i(0);
    surface::SurfaceStep st;
    st.k = static_cast<std::uint64_t>(last_step);
    st.centre = Vec3(q.d(1), q.d(2), q.d(3));
    if (const auto it = poses.find(last_step); it != poses.end())
      for (const auto& [agent, r] : it->second) st.agents.push_back(r);
    st.true_value = f.value(st.centre);
    st.estimated_value = x(0);
    const surface::TaubinEstimate truth = surface::true_principal(f, st.centre);
    st.direction_error_deg = surface::direction_error_deg(truth, Vec3(x(4), x(5), x(6)));
    st.kappa1 = x(7);
    st.kappa2 = x(8);
    st.kappa_g = x(9);
    st.true_kappa1 = truth.kappa1;
    st.true_kappa2 = truth.kappa2;
    e.centre_value.push_back(st.true_value);
    e.direction_error.push_back(st.direction_error_deg);
    e.steps.push_back(std::move(st));
  }
  if (e.steps.empty()) return std::nullopt;
  return e;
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
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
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
