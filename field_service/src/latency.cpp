#include "swarm/field/latency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace swarm::field {

const char* to_string(LatencySpec::Kind k) {
  switch (k) {
    case LatencySpec::Kind::None: return "none";
    case LatencySpec::Kind::Constant: return "constant";
    case LatencySpec::Kind::Uniform: return "uniform";
    case LatencySpec::Kind::Normal: return "normal";
    case LatencySpec::Kind::LogNormal: return "lognormal";
    case LatencySpec::Kind::Pareto: return "pareto";
  }
  return "unknown";
}

LatencyModel::LatencyModel(LatencySpec spec) : spec_(std::move(spec)) {}

double LatencyModel::draw_ms(Rng& rng) const {
  switch (spec_.kind) {
    case LatencySpec::Kind::None: return 0.0;
    case LatencySpec::Kind::Constant: return spec_.ms;
    case LatencySpec::Kind::Uniform: return rng.uniform(spec_.min_ms, spec_.max_ms);
    case LatencySpec::Kind::Normal: {
      if (spec_.sd_ms <= 0.0) return std::max(0.0, spec_.mean_ms);
      // Truncation at 0 by resampling; after 64 misses (mean far below 0) fall back to |x|.
      double x = 0.0;
      for (int i = 0; i < 64; ++i) {
        x = rng.normal(spec_.mean_ms, spec_.sd_ms);
        if (x >= 0.0) return x;
      }
      return std::abs(x);
    }
    case LatencySpec::Kind::LogNormal: return spec_.median_ms * std::exp(spec_.sigma * rng.normal());
    case LatencySpec::Kind::Pareto:
      // Inverse CDF: x_m U^(-1/alpha), U in (0, 1].
      return spec_.scale_ms * std::pow(rng.uniform_pos(), -1.0 / spec_.alpha);
  }
  return 0.0;
}

LatencySample LatencyModel::sample(Rng& rng) const {
  LatencySample s;
  // The drop decision always consumes the first draw, so the delay of a kept reading does not
  // depend on drop_probability's value.
  const double u = rng.uniform();
  s.dropped = spec_.drop_probability > 0.0 && u < spec_.drop_probability;
  double ms = std::max(0.0, draw_ms(rng));
  if (spec_.cap_ms > 0.0) ms = std::min(ms, spec_.cap_ms);
  s.ms = ms;
  s.steps = spec_.steps;
  return s;
}

double LatencyModel::mean_ms() const {
  switch (spec_.kind) {
    case LatencySpec::Kind::None: return 0.0;
    case LatencySpec::Kind::Constant: return spec_.ms;
    case LatencySpec::Kind::Uniform: return 0.5 * (spec_.min_ms + spec_.max_ms);
    case LatencySpec::Kind::Normal: {
      if (spec_.sd_ms <= 0.0) return std::max(0.0, spec_.mean_ms);
      // Mean of N(mu, sd^2) conditioned on x >= 0: mu + sd phi(a) / (1 - Phi(a)), a = -mu/sd.
      const double a = -spec_.mean_ms / spec_.sd_ms;
      const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * 3.14159265358979323846);
      const double tail = 0.5 * std::erfc(a / std::sqrt(2.0));
      return spec_.mean_ms + spec_.sd_ms * phi / tail;
    }
    case LatencySpec::Kind::LogNormal: return spec_.median_ms * std::exp(0.5 * spec_.sigma * spec_.sigma);
    case LatencySpec::Kind::Pareto:
      if (spec_.alpha <= 1.0) return std::numeric_limits<double>::infinity();
      return spec_.alpha * spec_.scale_ms / (spec_.alpha - 1.0);
  }
  return 0.0;
}

}  // namespace swarm::field
