#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/erf.hpp"

using swarm::core::erfcinv;
using swarm::core::erfinv;
using swarm::core::normal_quantile;

TEST(ErfInverse, RoundTripsErfOverTheWholeOpenInterval) {
  // erf(erfinv(y)) = y to 1e-15 absolute on a dense grid including the extremes.
  for (int i = -2000; i <= 2000; ++i) {
    const double y = std::tanh(i / 100.0);  // dense near 0, reaches within 1e-17 of +-1
    if (std::fabs(y) >= 1.0) continue;
    EXPECT_NEAR(std::erf(erfinv(y)), y, 2e-16 + 2e-16 * std::fabs(y)) << "y=" << y;
  }
}

TEST(ErfInverse, InvertsErfToOneEMinus12) {
  // erfinv(erf(x)) = x; the tolerance is 1e-12 relative plus the conditioning of erf near +-1
  // (an ulp of erf(x) maps to ulp / erf'(x) in x).
  for (double x = -5.0; x <= 5.0; x += 0.0137) {
    const double y = std::erf(x);
    const double cond = 1.2e-16 / (1.1283791670955126 * std::exp(-x * x));
    EXPECT_NEAR(erfinv(y), x, 1e-12 * std::fabs(x) + cond + 1e-300) << "x=" << x;
  }
  for (double x = 0.0; x <= 2.5; x += 0.001) EXPECT_NEAR(erfinv(std::erf(x)), x, 1e-12 * std::max(x, 1e-3));
}

TEST(ErfInverse, ErfcInverseKeepsRelativeAccuracyInTheFarTail) {
  for (double x = 0.01; x < 26.5; x *= 1.07) {
    const double q = std::erfc(x);
    EXPECT_NEAR(erfcinv(q), x, 1e-12 * x) << "x=" << x;
    if (x < 3.0) {
      EXPECT_NEAR(erfcinv(2.0 - q), -x, 1e-12 * x + 1e-16 / std::exp(-x * x)) << "x=" << x;
    }
  }
  EXPECT_NEAR(erfcinv(1e-300), 26.209469960516554, 1e-12 * 26.2);
}

TEST(ErfInverse, KnownValuesAndEdges) {
  EXPECT_NEAR(erfinv(0.5), 0.47693627620446987, 1e-15);
  EXPECT_NEAR(erfinv(0.9), 1.1630871536766743, 1e-15);
  EXPECT_NEAR(erfinv(-0.999), -2.3267537655135246, 1e-14);
  EXPECT_EQ(erfinv(0.0), 0.0);
  EXPECT_NEAR(erfinv(1e-300), 0.88622692545275801 * 1e-300, 1e-315);  // erf^-1(y) ~ sqrt(pi) y / 2
  EXPECT_TRUE(std::isinf(erfinv(1.0)));
  EXPECT_TRUE(std::isnan(erfinv(1.5)));
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-12);
}
