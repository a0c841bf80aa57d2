// In-process 3D level-surface curve tracking episode (thesis Sec. 7.4); see episode.hpp.
#include "swarm/surface/episode.hpp"

#include <cmath>
#include <algorithm>
#include <stdexcept>

#include "swarm/core/random.hpp"
#include "swarm/field/field.hpp"
#include "swarm/field/noise.hpp"
#include "swarm/surface/team.hpp"

namespace swarm::surface {

namespace {

constexpr std::uint64_t kReadingStream = 0x5355524641ULL;  // "SURFA"

}  // namespace

SurfaceEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed) {
  if (s.strategy.type != "surface_curve")
    throw std::invalid_argument("surface::run_episode needs strategy type surface_curve, not " + s.strategy.type);
  const auto field = field::make_field(s.world.field);
  if (field->dims() != 3) throw std::invalid_argument("surface_curve needs a 3D field, not " + field->kind());
  const int n = s.agents.count;
  const field::NoiseModel noise(s.world.noise);

  // Start: the centre at the mean of the scenario's start positions.
  Vec3 rc = Vec3::Zero();
  for (const auto& a : scenario::start_positions(s, n)) rc += a;
  rc /= n;
  SurfaceTeam team(s.strategy.surface, n, rc, s.world.noise);  // refuses the layout (N < 6, ...)

  SurfaceEpisode out;
  VecX y(n);
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    const std::vector<Vec3>& pos = team.formation();
    for (int i = 0; i < n; ++i) {
      Rng rng(derive_seed(seed, {kReadingStream, static_cast<std::uint64_t>(i), k}));
      y[i] = noise.sample(field->value(pos[static_cast<std::size_t>(i)]), k, rng);
    }
    team.step(y);
    const SurfaceRecord& r = team.last();
    SurfaceStep st;
    st.k = k;
    st.centre = r.centre;
    st.agents = r.agents;
    st.true_value = field->value(r.centre);
    st.estimated_value = r.estimated_value;
    const TaubinEstimate truth = true_principal(*field, r.centre);
    st.direction_error_deg = direction_error_deg(truth, r.x1);
    st.kappa1 = r.kappa1;
    st.kappa2 = r.kappa2;
    st.true_kappa1 = truth.kappa1;
    st.true_kappa2 = truth.kappa2;
    st.kappa_g = r.kappa_g;
    out.centre_value.push_back(st.true_value);
    out.direction_error.push_back(st.direction_error_deg);
    out.steps.push_back(std::move(st));
  }
  return out;
}

}  // namespace swarm::surface
