#pragma once
// The bench's figures of a sample: core::quantile (linear interpolation, the definition every
// swarm figure uses), with 0 for an empty sample as the bench's tables print it.
#include <vector>

#include "swarm/core/quantile.hpp"

namespace swarm::bench {

inline double quantile(const std::vector<double>& v, double q) { return core::quantile(v, q).value_or(0.0); }

}  // namespace swarm::bench
