#pragma once
// Inverse error functions, accurate to about 1e-15 relative over the whole range (eq. (5),
// Prop. 3.2.5 and eq. (44)-(47) all need erf^-1). std::erf / std::erfc give the forward maps.
namespace swarm::core {

// erf^-1(y) for y in (-1, 1); +-infinity at +-1, NaN outside [-1, 1].
// Initial approximation (Giles 2010) refined by Halley steps on erf (|y| < 0.5) or by Newton
// steps on log erfc (|y| >= 0.5, through erfcinv) so that the tails keep full relative accuracy.
double erfinv(double y);

// erfc^-1(q) for q in (0, 2): the x with erfc(x) = q, accurate also for tiny q (down to the
// smallest subnormal). +infinity at 0, -infinity at 2, NaN outside [0, 2].
double erfcinv(double q);

// Standard normal quantile Phi^-1(u) = sqrt(2) erf^-1(2u - 1), computed through erfcinv so that
// small tail probabilities keep their accuracy.
double normal_quantile(double u);

}  // namespace swarm::core
