// Razumikhin switch (Alg. 6.1.4) and SNR back-switch (Alg. 6.2.1) on scripted sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/strategies/switching.hpp"

namespace swarm::strategies {
namespace {

// Feeds the readings and returns the steps at which the switch fires.
std::vector<std::uint64_t> fire_steps(RazumikhinSwitch& sw, const std::vector<double>& ys) {
  std::vector<std::uint64_t> out;
  for (std::size_t k = 0; k < ys.size(); ++k)
    if (sw.push(k, ys[k])) out.push_back(k);
  return out;
}

TEST(RazumikhinSwitch, AsksForCooperationTheStepAfterANewMaximumThatIsNotFollowedByADecrease) {
  // Sec. 6.3.1, r = 5: p_13 > max of p_8..p_12, then p_14 > p_13 -> request at step 14.
  std::vector<double> ys = {100, 95, 90, 86, 80, 79, 75, 70, 66, 64, 60, 58, 55, 71, 73, 50};
  RazumikhinSwitch sw(RazumikhinParams{5, 0, 0, 0, true});
  EXPECT_EQ(fire_steps(sw, ys), (std::vector<std::uint64_t>{14}));
}

TEST(RazumikhinSwitch, KeepsIndividualWhenTheNewMaximumIsFollowedByADecrease) {
  std::vector<double> ys = {100, 95, 90, 86, 80, 79, 75, 70, 66, 64, 60, 58, 55, 71, 54, 50};
  RazumikhinSwitch sw(RazumikhinParams{5, 0, 0, 0, true});
  EXPECT_TRUE(fire_steps(sw, ys).empty());
}

TEST(RazumikhinSwitch, ALongerMemoryIgnoresANoisyRiseThatStaysBelowItsMaximum) {
  // The bump at step 13 exceeds the last 5 readings but not the last 10.
  std::vector<double> ys = {100, 95, 90, 86, 80, 79, 75, 70, 66, 64, 60, 58, 55, 71, 73, 50};
  RazumikhinSwitch r5(RazumikhinParams{5, 0, 0, 0, true});
  RazumikhinSwitch r10(RazumikhinParams{10, 0, 0, 0, true});
  EXPECT_EQ(fire_steps(r5, ys).size(), 1u);
  EXPECT_TRUE(fire_steps(r10, ys).empty());
}

TEST(RazumikhinSwitch, ChecksOnlyOnceTheMemoryIsFull) {
  // A rise at steps 1-2 (k < r) never fires.
  std::vector<double> ys = {10, 20, 30, 29, 28, 27, 26, 25};
  RazumikhinSwitch sw(RazumikhinParams{5, 0, 0, 0, true});
  EXPECT_TRUE(fire_steps(sw, ys).empty());
}

TEST(RazumikhinSwitch, GeneralFormFiresWhenTheDecreaseIsSlowerThanRho) {
  // rho = 0.1, eps = 0.05, z_min = 0: y_k = 100 is within 5% of the memory's max 104 -> armed;
  // y_{k+1} - y_k = -5 > -rho y_k = -10 -> fire.
  std::vector<double> ys = {104, 103, 102, 101, 100, 95};
  RazumikhinSwitch sw(RazumikhinParams{4, 0.1, 0.05, 0.0, false});
  EXPECT_EQ(fire_steps(sw, ys), (std::vector<std::uint64_t>{5}));
  // A fast enough decrease (-12 < -10) keeps the agent individual.
  RazumikhinSwitch sw2(RazumikhinParams{4, 0.1, 0.05, 0.0, false});
  EXPECT_TRUE(fire_steps(sw2, {104, 103, 102, 101, 100, 88}).empty());
}

TEST(RazumikhinSwitch, ResetForgetsTheMemory) {
  RazumikhinSwitch sw(RazumikhinParams{2, 0, 0, 0, true});
  EXPECT_FALSE(sw.push(0, 1));
  EXPECT_FALSE(sw.push(1, 2));
  EXPECT_FALSE(sw.push(2, 3));
  EXPECT_TRUE(sw.armed());
  sw.reset();
  EXPECT_FALSE(sw.push(3, 4));
  EXPECT_EQ(sw.readings(), 1u);
}

// Residuals of 30% until `drop`, then 5%, with yhat = 100 for every member.
std::vector<SnrSample> scripted(std::uint64_t k, std::uint64_t drop) {
  const double e = k < drop ? 30.0 : 5.0;
  const double sign = (k % 2) ? 1.0 : -1.0;
  return {{1, 100 + sign * e, 100}, {2, 100 - sign * e, 100}, {3, 100 + sign * e, 100}};
}

// Starts cooperation at t_s and returns the first step in [t_s, end) at which the switch fires
// on the scripted residuals (0 if none).
std::uint64_t first_back_switch(SnrBackSwitch& sw, std::uint64_t t_s, std::uint64_t end, std::uint64_t drop) {
  sw.start(t_s);
  for (std::uint64_t k = t_s; k < end; ++k)
    if (sw.push(k, scripted(k, drop))) return k;
  return 0;
}

TEST(SnrBackSwitch, AsPrintedSwitchesBackOnTheThirdLowNoiseStepAfterAScriptedDrop) {
  // r = 20: before the drop each member's beta = 10 log10(21 * 100^2 / 30^2) = 23.68 dB; after
  // j low-noise steps the sum is (21 - j) 11.1 + j 400, which first exceeds 1.3 * 23.68 dB
  // (1203) at j = 3.
  SnrParams p{20, 20, 1.3};
  p.as_printed = true;
  SnrBackSwitch sw(p);
  EXPECT_EQ(first_back_switch(sw, 86, 300, 250), 252u);
  ASSERT_TRUE(sw.reference());
  EXPECT_NEAR(*sw.reference(), 10 * std::log10(21 * 100.0 * 100.0 / 900.0), 1e-9);
}

TEST(SnrBackSwitch, RatioOfSumsSwitchesBackWhenTheWindowsNoisePowerHasFallenByMu) {
  // Default form: 10 log10(sum yhat^2 / sum e^2). Before: 10 log10(100^2 / 30^2) = 10.46 dB; after
  // j low-noise steps: 10 log10(21 * 100^2 / ((21 - j) 900 + 25 j)) > 1.3 * 10.46 = 13.59 dB first at
  // j = 12 (13.98 dB; j = 11 gives 13.55 dB).
  SnrBackSwitch sw(SnrParams{20, 20, 1.3});
  EXPECT_EQ(first_back_switch(sw, 86, 300, 250), 250u + 11u);
}

TEST(SnrBackSwitch, NeverSwitchesBackBeforeTsPlusRc) {
  // The noise drops right away, but the reference is taken at T_s + r_c = 30.
  SnrBackSwitch sw(SnrParams{20, 20, 1.1});
  EXPECT_EQ(first_back_switch(sw, 10, 200, 0), 0u);  // constant SNR after the reference: no rise by mu
}

TEST(SnrBackSwitch, ConstantNoiseKeepsTheGroupTogether) {
  SnrBackSwitch sw(SnrParams{20, 20, 1.1});
  sw.start(0);
  for (std::uint64_t k = 0; k < 300; ++k) EXPECT_FALSE(sw.push(k, scripted(k, 1000)));
}

}  // namespace
}  // namespace swarm::strategies
