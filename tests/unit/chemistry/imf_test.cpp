// The Salpeter IMF of S06: normalisation, the SNII/SNIa numbers of
// physics.md §7, and the closed forms against GSL quadrature.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "chemistry_test_support.hpp"
#include "mpsph/chemistry/imf.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::chemistry {
namespace {

// Published numbers are given to 4-5 digits: compare to half their last digit.
TEST(SalpeterImf, NormalisationAndSupernovaNumbersMatchPhysicsMd) {
  const SalpeterImf imf;
  EXPECT_NEAR(imf.normalisation(), 0.17823, 1e-4 * 0.17823);
  EXPECT_NEAR(imf.normalisation(), 0.17823, 0.5e-5);
  EXPECT_NEAR(imf.number(8.0, 40.0), 7.063e-3, 0.5e-6);
  EXPECT_NEAR(imf.mass(8.0, 40.0), 0.1059, 0.5e-4);
  const Yields& y = testing::yields();
  EXPECT_NEAR(y.snii_per_msun(), 7.063e-3, 0.5e-6);
  EXPECT_NEAR(y.snia_per_msun(), 2.119e-3, 0.5e-6);
  EXPECT_DOUBLE_EQ(y.snia_per_msun(), 0.3 * y.snii_per_msun());
}

TEST(SalpeterImf, OneSolarMassOfStarsInTotal) {
  const SalpeterImf imf;
  EXPECT_NEAR(imf.mass(0.1, 40.0), 1.0, 1e-14);
  // Quadrature, not the closed form: φ really is normalised to 1 Msun.
  EXPECT_NEAR(imf.integrate([](double m) { return m; }, 0.1, 40.0), 1.0, 1e-10);
  // Stars exist only in [0.1, 40]: wider ranges are clipped.
  EXPECT_DOUBLE_EQ(imf.mass(0.0, 1e3), imf.mass(0.1, 40.0));
  EXPECT_DOUBLE_EQ(imf.number(40.0, 100.0), 0.0);
  EXPECT_DOUBLE_EQ(imf.dn_dm(0.05), 0.0);
  EXPECT_DOUBLE_EQ(imf.dn_dm(41.0), 0.0);
  EXPECT_DOUBLE_EQ(imf.dn_dm(1.0), imf.normalisation());
  EXPECT_NEAR(imf.dn_dm(10.0), imf.normalisation() * std::pow(10.0, -2.35), 1e-15);
}

TEST(SalpeterImf, ClosedFormsAgreeWithGslQuadrature) {
  const SalpeterImf imf;
  const double ranges[][2] = {{0.1, 40.0}, {0.1, 1.0}, {1.0, 8.0}, {8.0, 11.0}, {8.0, 40.0}, {35.0, 40.0},
                              {0.0, 0.5},  {30.0, 90.0}};
  for (const auto& r : ranges) {
    const double n = imf.number(r[0], r[1]);
    const double m = imf.mass(r[0], r[1]);
    EXPECT_NEAR(imf.integrate([](double) { return 1.0; }, r[0], r[1]), n, 1e-10 * n) << r[0] << "-" << r[1];
    EXPECT_NEAR(imf.integrate([](double x) { return x; }, r[0], r[1]), m, 1e-10 * m) << r[0] << "-" << r[1];
  }
  // A weight the class has no closed form for: ∫ m^2 φ dm = A (b^0.65 - a^0.65)/0.65.
  const double a = 8.0, b = 40.0;
  const double ref = imf.normalisation() * (std::pow(b, 0.65) - std::pow(a, 0.65)) / 0.65;
  EXPECT_NEAR(imf.integrate([](double x) { return x * x; }, a, b), ref, 1e-10 * ref);
  // Additivity of the closed forms.
  EXPECT_NEAR(imf.number(0.1, 8.0) + imf.number(8.0, 40.0), imf.number(0.1, 40.0), 1e-15);
}

TEST(SalpeterImf, BadRangesAndFailingIntegrandsAreReported) {
  const SalpeterImf imf;
  EXPECT_THROW((void)imf.number(10.0, 8.0), Error);
  EXPECT_THROW((void)imf.mass(std::nan(""), 8.0), Error);
  EXPECT_THROW((void)imf.integrate([](double) { return std::numeric_limits<double>::quiet_NaN(); }, 8.0, 40.0),
               Error);
  EXPECT_THROW((void)imf.integrate([](double) -> double { throw std::logic_error("from f"); }, 8.0, 40.0),
               std::logic_error);
  EXPECT_DOUBLE_EQ(imf.integrate([](double) { return 1.0; }, 9.0, 9.0), 0.0);
}

}  // namespace
}  // namespace mpsph::chemistry
