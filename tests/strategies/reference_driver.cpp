#include "reference_driver.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <cstdio>
#include <cstdlib>

#include "swarm/core/random.hpp"
#include "swarm/field/world.hpp"
#include "swarm/strategies/fish.hpp"
#include "swarm/strategies/group_estimator.hpp"
#include "swarm/strategies/self_organize.hpp"
#include "swarm/strategies/switching.hpp"

namespace swarm::strategies::testing {
namespace {

using scenario::Scenario;

struct Sample {
  Vec3 r;
  double y;
};

// Individual gradient seeking, eq. (49)-(52) (the reference form of AgentLogic's).
struct Individual {
  std::deque<Sample> hist;
  Rng rng;
  explicit Individual(std::uint64_t seed) : rng(seed) {}
  Vec3 move(const scenario::GradientParams& g) {
    const std::size_t n = hist.size();
    Vec3 grad = Vec3::Zero();
    bool have = false;
    if (n >= 3) {
      const Vec3 d1 = hist[n - 1].r - hist[n - 2].r, d2 = hist[n - 2].r - hist[n - 3].r;
      const double c = d1.head<2>().x() * d2.y() - d1.y() * d2.x();
      if (std::abs(c) > 1e-3 * d1.norm() * d2.norm()) {
        Mat2 R;
        R << d1.x(), d1.y(), d2.x(), d2.y();
        const Vec2 dy(hist[n - 1].y - hist[n - 2].y, hist[n - 2].y - hist[n - 3].y);
        const Vec2 gg = R.partialPivLu().solve(dy);
        grad = Vec3(gg.x(), gg.y(), 0.0);
        have = true;
      }
    }
    if (!have && n >= 2) {
      const Vec3 d = hist[n - 1].r - hist[n - 2].r;
      if (d.squaredNorm() > 0) grad = (hist[n - 1].y - hist[n - 2].y) / d.squaredNorm() * d;
      grad += g.perturbation * Vec3(rng.normal(), rng.normal(), 0.0);
      have = true;
    }
    if (!have || grad.norm() == 0.0) {
      const Vec3 d(rng.normal(), rng.normal(), 0.0);
      return g.step * d / d.norm();
    }
    return -g.step * grad / grad.norm();  // eq. (49)
  }
};

Vec3 clamp(const Vec3& m, double max_step) {
  const double n = m.norm();
  return n > max_step ? Vec3(m * (max_step / n)) : m;
}

double reading(const field::World& w, msg::AgentId id, std::uint64_t k, const Vec3& r) {
  msg::Pose p;
  p.agent_id = id;
  p.step = k;
  p.position = r;
  return w.answer(p, 0.0).reading.value;
}

bool at_source(const Scenario& s, const field::World& w, const Vec3& r, double* dist) {
  const double d = w.distance_to_source(r);
  *dist = std::min(*dist, d);
  if (s.stop.distance_tolerance && d < *s.stop.distance_tolerance) return true;
  if (s.stop.value_tolerance && std::abs(w.field().value(r) - w.field().z_min()) < *s.stop.value_tolerance) return true;
  return false;
}

FishParams fish_params(const Scenario& s) {
  FishParams p;
  const auto& f = s.strategy.fish;
  p.design = s.strategy.type == "fish_two" ? FishDesign::TwoAgent
             : s.strategy.type == "fish_rigid" ? FishDesign::Rigid : FishDesign::NonRigid;
  p.k = f.k; p.c = f.c; p.kp = f.kp; p.kd = f.kd; p.spacing = f.spacing;
  p.epsilon1 = f.epsilon1; p.epsilon_back = f.epsilon_back; p.y_offset = f.y_offset; p.max_speed = f.max_speed;
  return p;
}

EpisodeResult run_fish(const Scenario& s, const field::World& w, std::vector<Vec3> r) {
  EpisodeResult out;
  const int n = static_cast<int>(r.size());
  std::vector<FishController> ctl;
  for (int i = 0; i < n; ++i) ctl.emplace_back(fish_params(s), i, n);
  for (std::uint64_t k = 1; k <= s.stop.max_steps; ++k) {
    std::vector<Vec3> v(n);
    for (int i = 0; i < n; ++i) {
      FishNeighbours nb;
      if (i > 0) nb.left = r[i - 1];
      if (i + 1 < n) nb.right = r[i + 1];
      v[i] = ctl[i].step(reading(w, i + 1, k, r[i]), r[i], nb);
    }
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      r[i] += clamp(v[i] * s.clock.dt, s.agents.max_step);
      c += r[i] / n;
    }
    if (std::getenv("SWARM_STRAT_DEBUG") && k % 10 == 0)
      std::fprintf(stderr, "k=%lu c=(%.3f,%.3f) d=%.3f sep=%.3f mode=%d y0=%.0f\n", (unsigned long)k, c.x(), c.y(),
                   w.distance_to_source(c), (r[n - 1] - r[0]).norm(), (int)ctl[0].motion(), w.field().value(r[0]));
    if (n == 2 && k > 50) out.max_pair_error = std::max(out.max_pair_error, std::abs((r[1] - r[0]).norm() - s.strategy.fish.spacing));
    out.final_distance = 1e300;
    out.steps = k;
    if (at_source(s, w, c, &out.final_distance)) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

GroupEstimatorParams group_params(const scenario::SwitchingParams& p) {
  GroupEstimatorParams g;
  g.filter = p.filter == "hinf" ? FilterKind::Hinf : FilterKind::Kalman;
  g.gamma = p.gamma; g.q = p.q; g.w = p.w; g.v = p.v; g.p0 = p.p0;
  g.radius = p.radius; g.step = p.step; g.formation_gain = p.formation_gain;
  return g;
}

EpisodeResult run_switching(const Scenario& s, const field::World& w, std::vector<Vec3> r, std::uint64_t seed) {
  EpisodeResult out;
  const auto& sp = s.strategy.switching;
  const bool always = s.strategy.type == "cooperative";
  const int n = static_cast<int>(r.size());
  std::vector<Individual> ind;
  std::vector<RazumikhinSwitch> raz;
  std::vector<std::vector<Sample>> path(n);  // every individual reading, for N_min
  for (int i = 0; i < n; ++i) {
    ind.emplace_back(derive_seed(seed, {0xA6E47ULL, static_cast<std::uint64_t>(i)}));
    raz.emplace_back(RazumikhinParams{sp.memory, sp.rho, sp.epsilon, sp.z_min, sp.simplified});
  }
  std::vector<int> members;  // indices of the cooperating agents (empty = none)
  std::uint64_t start_at = always ? 1 : 0;  // first cooperative step of a pending group (0 = none)
  std::vector<int> pending_members;
  std::optional<GroupEstimator> group;
  std::optional<msg::GroupEstimate> prev_estimate;
  SnrBackSwitch snr(SnrParams{sp.snr_memory, sp.r_c, sp.mu});
  if (always) for (int i = 0; i < n; ++i) pending_members.push_back(i);

  for (std::uint64_t k = 1; k <= s.stop.max_steps; ++k) {
    if (start_at != 0 && k == start_at) {
      members = pending_members;
      std::sort(members.begin(), members.end());
      std::vector<msg::AgentId> ids;
      for (int i : members) ids.push_back(i + 1);
      group.emplace(group_params(sp), 1, ids, ids.front());
      prev_estimate.reset();
      snr.start(k);
      out.to_cooperative.push_back(k);
      out.group_size = static_cast<int>(members.size());
      start_at = 0;
    }
    out.final_distance = 1e300;
    std::vector<Vec3> next = r;
    bool requested = false;
    int requester = -1;
    // Individuals: read, check the switch, move.
    for (int i = 0; i < n; ++i) {
      if (std::find(members.begin(), members.end(), i) != members.end()) continue;
      const double y = reading(w, i + 1, k, r[i]);
      ind[i].hist.push_back({r[i], y});
      while (ind[i].hist.size() > 3) ind[i].hist.pop_front();
      path[i].push_back({r[i], y});
      if (start_at == 0 && members.empty() && raz[i].push(k, y) && !requested) {
        requested = true;
        requester = i;
      }
      next[i] = r[i] + clamp(ind[i].move(s.strategy.gradient), s.agents.max_step);
    }
    // The group: everyone's measurements, one estimate, targets.
    if (!members.empty()) {
      std::vector<msg::Measurement> ms;
      for (int i : members) {
        msg::Measurement m;
        m.agent_id = i + 1;
        m.step = k;
        m.position = r[i];
        m.value = reading(w, i + 1, k, r[i]);
        ms.push_back(m);
      }
      auto e = group->step(k, ms);
      if (e) {
        // eq. (100) with the group's prediction before this step's readings (the previous
        // estimate at the new positions): with N = 3 the posterior fits the readings exactly.
        std::vector<SnrSample> samples;
        if (prev_estimate)
          for (const auto& m : ms) samples.push_back({m.agent_id, m.value, GroupEstimator::predicted_reading(*prev_estimate, m.position)});
        prev_estimate = *e;
        const bool back = sp.switch_back && snr.push(k, samples);
        if (snr.beta()) group->set_snr(*snr.beta());
        if (std::getenv("SWARM_STRAT_DEBUG"))
          std::fprintf(stderr, "k=%lu c=(%.2f,%.2f) z=%.2f zt=%.2f g=(%.2f,%.2f) beta=%.2f ref=%.2f\n", (unsigned long)k, e->center.x(), e->center.y(), e->value,
                       w.field().value(e->center), e->gradient.x(), e->gradient.y(), snr.beta().value_or(0), snr.reference().value_or(0));
        for (int i : members) next[i] = r[i] + clamp(*GroupEstimator::target_of(*e, i + 1) - r[i], s.agents.max_step);
        if (at_source(s, w, e->center, &out.final_distance)) {
          out.converged = true;
          out.steps = k;
          return out;
        }
        if (back) {
          out.to_individual.push_back(k);
          for (int i : members) {
            raz[i].reset();
            ind[i].hist.clear();
          }
          members.clear();
          group.reset();
        }
      }
    }
    if (requested) {
      out.requests.push_back(k);
      pending_members.clear();
      if (sp.nmin.variant == "all") {
        for (int i = 0; i < n; ++i) pending_members.push_back(i);
      } else {
        // Alg. 6.3.1 S.4: the requester's noise estimate and N_min, then its nearest agents.
        const auto& pth = path[requester];
        VecX ys(pth.size());
        MatX pos(2, pth.size());
        for (std::size_t j = 0; j < pth.size(); ++j) {
          ys[j] = pth[j].y;
          pos.col(j) = pth[j].r.head<2>();
        }
        GroupSizing sizing;
        sizing.p = sp.nmin.p;
        sizing.epsilon = sp.nmin.epsilon;
        sizing.m = sp.nmin.m;
        sizing.variant = sp.nmin.variant == "thesis" ? core::NminVariant::Thesis : core::NminVariant::Exact;
        sizing.estimator = sp.nmin.estimator == "sample" ? core::NoiseEstimator::SampleVariance
                                                         : core::NoiseEstimator::Detrended;
        sizing.radius = sp.radius;
        sizing.slope_window = sp.memory + 1;
        MatX all(2, n);
        for (int i = 0; i < n; ++i) all.col(i) = r[i].head<2>();
        const GroupChoice choice = choose_group(ys, pos, all, requester, sizing);
        out.n_min = choice.feasible ? choice.n_min : -1;  // -1: eq. (102) infeasible, everyone joins
        if (std::getenv("SWARM_STRAT_DEBUG"))
          std::fprintf(stderr, "nmin=%d slope=%.1f sigma^2=%.1f %s\n", choice.n_min, choice.slope, choice.noise_variance,
                       choice.why.c_str());
        pending_members = choice.members;
      }
      start_at = k + 1 + static_cast<std::uint64_t>(sp.request_delay);
    }
    // Stop condition on the individuals.
    for (int i = 0; i < n; ++i) {
      if (std::find(members.begin(), members.end(), i) != members.end()) continue;
      if (at_source(s, w, r[i], &out.final_distance)) {
        out.converged = true;
        out.steps = k;
        return out;
      }
    }
    r = next;
    out.steps = k;
  }
  return out;
}

}  // namespace

EpisodeResult run_episode(const Scenario& s0, std::uint64_t seed) {
  Scenario s = s0;
  s.seed = seed;
  const field::World w(s.world, seed);
  std::vector<Vec3> r = scenario::start_positions(s, s.agents.count);
  if (s.strategy.type.rfind("fish_", 0) == 0) return run_fish(s, w, r);
  return run_switching(s, w, r, seed);
}

scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

}  // namespace swarm::strategies::testing
