#pragma once
// Delivery delay and loss of each reading handed out by the field service.
#include <cstdint>

#include "swarm/core/random.hpp"

namespace swarm::field {

struct LatencySpec {
  enum class Kind { None, Constant, Uniform, Normal, LogNormal, Pareto };
  Kind kind = Kind::None;
  double ms = 0.0;      // Constant
  double min_ms = 0.0;  // Uniform in [min_ms, max_ms]
  double max_ms = 0.0;
  double mean_ms = 0.0;    // Normal(mean_ms, sd_ms), truncated at 0 by resampling: the delay is
  double sd_ms = 0.0;      // the normal conditioned on >= 0 (never negative, no mass at 0)
  double median_ms = 0.0;  // LogNormal: exp(N(ln median_ms, sigma^2))
  double sigma = 0.0;
  double scale_ms = 0.0;  // Pareto: x_m (minimum delay), tail index alpha
  double alpha = 0.0;
  double cap_ms = 0.0;      // > 0: every delay is clamped to at most cap_ms (long tails); 0 = none
  std::uint64_t steps = 0;  // whole-step delay in lock-step (deliver_step = step + steps)
  double drop_probability = 0.0;
};

const char* to_string(LatencySpec::Kind k);  // none | constant | uniform | normal | lognormal | pareto

struct LatencySample {
  double ms = 0.0;
  std::uint64_t steps = 0;
  bool dropped = false;
};

class LatencyModel {
 public:
  explicit LatencyModel(LatencySpec spec);
  LatencySample sample(Rng& rng) const;
  // Expected delay in ms (ignoring cap_ms; +inf for Pareto with alpha <= 1).
  double mean_ms() const;
  const LatencySpec& spec() const { return spec_; }

 private:
  double draw_ms(Rng& rng) const;
  LatencySpec spec_;
};

}  // namespace swarm::field
