// The promotion rule of S06 eqs 5-6 (physics.md §8.3) and the energy split
// (§8.2), against numbers worked out by hand.

#include <gtest/gtest.h>

#include <cmath>

#include "mpsph/feedback/module.hpp"

namespace mpsph::feedback {
namespace {

constexpr double kGamma = 5.0 / 3.0;

// A cold particle: m = 2, A = 0.01, rho = 1000. Hot environment: 6
// particles with mean A = 100, mean rho = 1.
// (gamma-1) u = A rho^(gamma-1): cold 0.01 x 1000^(2/3) = 0.01 x 100 = 1; hot 100 x 1 = 100.
// E_prom = gamma/(gamma-1) m (100 - 1) = 2.5 x 2 x 99 = 495.
// U_i = m x 1 / (gamma-1) = 3.
// A_new = (gamma-1)(U_i + E_res) / (m rho_hot^(gamma-1)) = (2/3)(3 + E_res) / 2.
TEST(Promotion, ThresholdOfEquationFiveByHand) {
  const HotEnvironment hot{6, 100.0, 1.0};
  const Promotion above = promotion_test(2.0, 0.01, 1000.0, 495.001, hot, kGamma, 5);
  EXPECT_NEAR(above.e_prom, 495.0, 1e-10);
  EXPECT_NEAR(above.a_new, (2.0 / 3.0) * (3.0 + 495.001) / 2.0, 1e-10);  // 166.0003
  EXPECT_TRUE(above.promote);
  // just below the threshold: not promoted, although A_new (= 165.9997) still exceeds A_hot
  const Promotion below = promotion_test(2.0, 0.01, 1000.0, 494.999, hot, kGamma, 5);
  EXPECT_FALSE(below.promote);
  EXPECT_GT(below.a_new, hot.entropy);
}

// Eq. 6 alone: with E_prom negative (the particle already holds more
// energy per mass than the hot state needs) the entropy test decides.
// cold (gamma-1)u = 1 (as above); hot: A = 0.5, rho = 1 -> 0.5 < 1: E_prom = 2.5 x 2 x (0.5 - 1) = -2.5.
// A_new = (1/3)(3 + E_res) exceeds 0.5 for any E_res > -1.5, so promoted for any positive reservoir.
// Hot at A = 2, rho = 1: E_prom = 2.5 x 2 x 1 = 5; A_new(E_res = 5.1) = 2.7 > 2: promoted; E_res = 4.9: not.
TEST(Promotion, EntropyTestOfEquationSix) {
  EXPECT_TRUE(promotion_test(2.0, 0.01, 1000.0, 1e-6, HotEnvironment{5, 0.5, 1.0}, kGamma, 5).promote);
  const Promotion p = promotion_test(2.0, 0.01, 1000.0, 5.1, HotEnvironment{5, 2.0, 1.0}, kGamma, 5);
  EXPECT_NEAR(p.e_prom, 5.0, 1e-12);
  EXPECT_NEAR(p.a_new, 8.1 / 3.0, 1e-12);
  EXPECT_TRUE(p.promote);
  EXPECT_FALSE(promotion_test(2.0, 0.01, 1000.0, 4.9, HotEnvironment{5, 2.0, 1.0}, kGamma, 5).promote);
}

// Fewer than five hot neighbours: never promoted, whatever the reservoir.
TEST(Promotion, NeedsFiveHotNeighbours) {
  EXPECT_FALSE(promotion_test(2.0, 0.01, 1000.0, 1e9, HotEnvironment{4, 100.0, 1.0}, kGamma, 5).promote);
  EXPECT_TRUE(promotion_test(2.0, 0.01, 1000.0, 1e9, HotEnvironment{5, 100.0, 1.0}, kGamma, 5).promote);
  EXPECT_FALSE(promotion_test(2.0, 0.01, 1000.0, 1e9, HotEnvironment{}, kGamma, 5).promote);
}

// The new entropy puts U + E_res at the hot density: U_new(rho_hot) = U_i + E_res exactly.
TEST(Promotion, NewEntropyHoldsTheReservoirAtTheHotDensity) {
  const HotEnvironment hot{8, 3.0, 0.02};
  const double m = 0.7, a = 1e-3, rho = 50.0, e_res = 40.0;
  const Promotion p = promotion_test(m, a, rho, e_res, hot, kGamma, 5);
  const double u_i = m * a * std::pow(rho, kGamma - 1) / (kGamma - 1);
  const double u_new = m * p.a_new * std::pow(hot.density, kGamma - 1) / (kGamma - 1);
  EXPECT_NEAR(u_new, u_i + e_res, 1e-12 * (u_i + e_res));
}

}  // namespace
}  // namespace mpsph::feedback
