#include "swarm/field/noise.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::field {

const char* to_string(NoiseSpec::Kind k) {
  switch (k) {
    case NoiseSpec::Kind::None: return "none";
    case NoiseSpec::Kind::Gaussian: return "gaussian";
    case NoiseSpec::Kind::Uniform: return "uniform";
    case NoiseSpec::Kind::RelativePercent: return "relative";
  }
  return "unknown";
}

const char* to_string(NoiseSpec::Relative r) { return r == NoiseSpec::Relative::Gaussian ? "gaussian" : "uniform"; }

NoiseModel::NoiseModel(NoiseSpec spec) : spec_(std::move(spec)) {
  std::stable_sort(spec_.schedule.begin(), spec_.schedule.end(),
                   [](const NoiseChange& a, const NoiseChange& b) { return a.from_step < b.from_step; });
}

bool NoiseRegion::contains(const Vec3& r, int dims) const {
  for (int k = 0; k < std::min(dims, 3); ++k)
    if (r[k] < min[k] || r[k] > max[k]) return false;
  return true;
}

double NoiseModel::level(std::uint64_t step, const Vec3* at) const {
  double lvl = 0.0;
  switch (spec_.kind) {
    case NoiseSpec::Kind::None: return 0.0;
    case NoiseSpec::Kind::Gaussian: lvl = spec_.sigma; break;
    case NoiseSpec::Kind::Uniform: lvl = spec_.half_width; break;
    case NoiseSpec::Kind::RelativePercent: lvl = spec_.percent; break;
  }
  if (at)
    for (const auto& r : spec_.regions)
      if (r.contains(*at, spec_.dims)) return r.level;
  for (const auto& c : spec_.schedule) {
    if (c.from_step > step) break;
    lvl = c.level;
  }
  return lvl;
}

double NoiseModel::sample(double z, std::uint64_t step, Rng& rng, const Vec3* at) const {
  const double lvl = level(step, at);
  switch (spec_.kind) {
    case NoiseSpec::Kind::None: return z;
    case NoiseSpec::Kind::Gaussian: return z + lvl * rng.normal();
    case NoiseSpec::Kind::Uniform: return z + rng.uniform(-lvl, lvl);
    case NoiseSpec::Kind::RelativePercent: {
      const double scale = lvl / 100.0 * std::abs(z);
      if (spec_.relative == NoiseSpec::Relative::Gaussian) return z + scale * rng.normal();
      return z + rng.uniform(-scale, scale);
    }
  }
  return z;
}

double NoiseModel::variance(double z, std::uint64_t step, const Vec3* at) const {
  const double lvl = level(step, at);
  switch (spec_.kind) {
    case NoiseSpec::Kind::None: return 0.0;
    case NoiseSpec::Kind::Gaussian: return lvl * lvl;
    case NoiseSpec::Kind::Uniform: return lvl * lvl / 3.0;
    case NoiseSpec::Kind::RelativePercent: {
      const double scale = lvl / 100.0 * std::abs(z);
      return spec_.relative == NoiseSpec::Relative::Gaussian ? scale * scale : scale * scale / 3.0;
    }
  }
  return 0.0;
}

}  // namespace swarm::field
