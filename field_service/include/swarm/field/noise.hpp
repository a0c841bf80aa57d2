#pragma once
// Measurement noise of the field service: additive, zero mean, with a level that may change
// over steps (thesis Sec. 6.3.2: 5% -> 30% at step 80 -> 5% at step 250).
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"

namespace swarm::field {

// From step `from_step` on, the noise level becomes `level` (in the units of the kind's own
// parameter: sigma for Gaussian, half_width for Uniform, percent for RelativePercent).
struct NoiseChange {
  std::uint64_t from_step = 0;
  double level = 0.0;
};

// Inside the box [min, max] (every coordinate; a 2D field's z is ignored) the level is `level`
// instead of the one in force: noise that depends on where the reading is taken (a bright lamp,
// a turbulent corner). The first region that holds the position wins; the schedule applies
// outside the regions.
struct NoiseRegion {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  double level = 0.0;
  bool contains(const Vec3& r, int dims) const;
};

struct NoiseSpec {
  enum class Kind { None, Gaussian, Uniform, RelativePercent };
  // How RelativePercent draws: Uniform in +-(percent/100)|z| (the thesis's "uniformly
  // distributed noise, 5% of the field value", Sec. 6.3.2; the default), or Gaussian with
  // standard deviation (percent/100)|z| (the Ch. VII "5% Gaussian noise", Sec. 7.4).
  enum class Relative { Uniform, Gaussian };
  Kind kind = Kind::None;
  double sigma = 0.0;       // Gaussian: standard deviation
  double half_width = 0.0;  // Uniform: noise uniform in [-half_width, half_width]
  double percent = 0.0;     // RelativePercent: percent of |z|
  Relative relative = Relative::Uniform;
  std::vector<NoiseChange> schedule;  // sorted by from_step (NoiseModel sorts a copy)
  std::vector<NoiseRegion> regions;
  int dims = 2;  // the field's dimension (regions of a 2D field ignore z)
};

const char* to_string(NoiseSpec::Kind k);      // none | gaussian | uniform | relative
const char* to_string(NoiseSpec::Relative r);  // uniform | gaussian

class NoiseModel {
 public:
  explicit NoiseModel(NoiseSpec spec);
  // A noisy reading of the true value z at `step`, taken at `at`: z + w. Without a position
  // (`at` null) the regions are not consulted.
  double sample(double z, std::uint64_t step, Rng& rng, const Vec3* at = nullptr) const;
  // Var(w) at (z, step, at).
  double variance(double z, std::uint64_t step, const Vec3* at = nullptr) const;
  // The level in force at `step` and `at` (sigma, half_width or percent by kind).
  double level(std::uint64_t step, const Vec3* at = nullptr) const;
  const NoiseSpec& spec() const { return spec_; }

 private:
  NoiseSpec spec_;
};

}  // namespace swarm::field
