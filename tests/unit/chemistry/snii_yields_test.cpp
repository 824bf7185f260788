// IMF-integrated SNII ejecta against an independent reference: the raw WW95
// rows read here, the interpolation rules of yields.hpp re-implemented
// pointwise (mass: linear between grid masses, m/11 scaling below 11 Msun;
// metallicity: linear in log Z, linear in Z below 1.9e-6, clamped above
// 0.019), integrated with composite Simpson on a fine mass grid.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "chemistry_test_support.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::chemistry {
namespace {

constexpr double kZGrid[] = {0.0, 1.9e-6, 1.9e-4, 1.9e-3, 1.9e-2};
constexpr double kMGrid[] = {11, 12, 13, 15, 18, 19, 20, 22, 25, 30, 35, 40};

class SniiReference {
 public:
  SniiReference() : rows_(testing::read_raw_ww95()) {}

  // Ejecta of species s (0..11; 11 = Other) and total ejecta (s = 12) of one
  // star of mass m [Msun] born with metallicity z.
  double ejecta(int s, double m, double z) const {
    // Metallicity: which two rows, with what weights.
    double za = 0, zb = 0, f = 0;
    if (z >= 1.9e-2) {
      za = zb = 1.9e-2;
    } else if (z < 1.9e-6) {
      za = 0.0, zb = 1.9e-6, f = z / 1.9e-6;
    } else {
      int j = 1;
      while (z >= kZGrid[j + 1]) ++j;
      za = kZGrid[j], zb = kZGrid[j + 1];
      f = std::log(z / za) / std::log(zb / za);
    }
    return (1 - f) * at_mass(s, m, za) + f * at_mass(s, m, zb);
  }

  double row_value(int s, double m_nom, double z) const {
    const auto& r = rows_.at({z, m_nom});
    if (s == 12) return r.m_ej();
    if (s < 11) return r.element(s);
    double tracked = 0;
    for (int i = 0; i < 11; ++i) tracked += r.element(i);
    return r.m_ej() - tracked;
  }

  std::size_t size() const { return rows_.size(); }

 private:
  double at_mass(int s, double m, double z) const {
    if (m <= 11.0) return row_value(s, 11.0, z) * m / 11.0;
    int k = 0;
    while (m > kMGrid[k + 1]) ++k;
    const double a = kMGrid[k], b = kMGrid[k + 1];
    const double t = (m - a) / (b - a);
    return (1 - t) * row_value(s, a, z) + t * row_value(s, b, z);
  }

  std::map<std::pair<double, double>, testing::RawRow> rows_;
};

const double kA = 0.35 / (std::pow(0.1, -0.35) - std::pow(40.0, -0.35));  // φ = kA m^-2.35

// ∫ φ(m) y(m) dm over [knots.front(), knots.back()], composite Simpson on
// every piece between consecutive knots (the kinks of y).
template <class F>
double simpson(F y, const std::vector<double>& knots) {
  double sum = 0;
  for (std::size_t p = 0; p + 1 < knots.size(); ++p) {
    const int n = 600;  // even
    const double a = knots[p], h = (knots[p + 1] - a) / n;
    const auto g = [&](double m) { return kA * std::pow(m, -2.35) * y(m); };
    double s = g(a) + g(knots[p + 1]);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * g(a + i * h);
    sum += s * h / 3.0;
  }
  return sum;
}

const std::vector<double> kGridKnots = {11, 12, 13, 15, 18, 19, 20, 22, 25, 30, 35, 40};

template <class F>
double simpson_over_snii_masses(F y) {
  std::vector<double> knots = {8};
  knots.insert(knots.end(), kGridKnots.begin(), kGridKnots.end());
  return simpson(y, knots);
}

TEST(SniiYields, RawTableHasTheFullGrid) {
  const SniiReference ref;
  EXPECT_EQ(ref.size(), 60u);
  EXPECT_DOUBLE_EQ(testing::yields().snii_table_solar_metallicity(), 0.019);
}

// A grid metallicity, values between grid points (log-Z and below-grid
// rules), Z = 0 and a clamped super-solar value.
TEST(SniiYields, IntegratedEjectaMatchIndependentQuadrature) {
  const SniiReference ref;
  const Yields& y = testing::yields();
  for (double z : {1.9e-3, 6.0e-4, 0.0, 5.0e-7, 1.9e-6, 2.0e-5, 1.9e-2, 0.03}) {
    const Composition c = y.snii_ejecta_per_msun(z);
    for (int s = 0; s < kNumSpecies; ++s) {
      const double r = simpson_over_snii_masses([&](double m) { return ref.ejecta(s, m, z); });
      EXPECT_NEAR(c[static_cast<std::size_t>(s)], r, 1e-8 * std::abs(r))
          << "Z = " << z << " species " << kSymbols[static_cast<std::size_t>(s)];
    }
    const double total = simpson_over_snii_masses([&](double m) { return ref.ejecta(12, m, z); });
    EXPECT_NEAR(total_mass(c), total, 1e-8 * total) << "Z = " << z;
  }
}

TEST(SniiYields, SpeciesAddUpToTheTotalEjectaInTheExpectedRange) {
  const Yields& y = testing::yields();
  for (double z : {0.0, 1e-7, 1.9e-6, 1e-5, 1.9e-4, 6e-4, 1.9e-3, 1e-2, 1.9e-2, 0.05}) {
    const Composition c = y.snii_ejecta_per_msun(z);
    // Per Msun formed: at most the 0.1059 Msun in 8-40 Msun stars, minus remnants.
    EXPECT_GT(total_mass(c), 0.08) << z;
    EXPECT_LT(total_mass(c), 0.11) << z;
    EXPECT_LT(total_mass(c), y.imf().mass(8.0, 40.0)) << z;
    for (double x : c) EXPECT_GE(x, 0.0) << z;
    EXPECT_GT(metal_mass(c), 0.0) << z;
  }
}

TEST(SniiYields, InterpolationIsContinuousAtGridPoints) {
  const Yields& y = testing::yields();
  for (double zg : kZGrid) {
    const Composition at = y.snii_ejecta_per_msun(zg);
    const Composition below = y.snii_ejecta_per_msun(zg * (1 - 1e-9));
    const Composition above = y.snii_ejecta_per_msun(zg == 0 ? 1e-16 : zg * (1 + 1e-9));
    for (std::size_t s = 0; s < at.size(); ++s) {
      EXPECT_NEAR(below[s], at[s], 1e-8 * at[s] + 1e-15) << zg;
      EXPECT_NEAR(above[s], at[s], 1e-8 * at[s] + 1e-15) << zg;
    }
  }
  // Log-Z midpoint of two grid values = the mean of the two.
  const Composition lo = y.snii_ejecta_per_msun(1.9e-4);
  const Composition hi = y.snii_ejecta_per_msun(1.9e-3);
  const Composition mid = y.snii_ejecta_per_msun(std::sqrt(1.9e-4 * 1.9e-3));
  for (std::size_t s = 0; s < mid.size(); ++s) EXPECT_NEAR(mid[s], 0.5 * (lo[s] + hi[s]), 1e-12 * mid[s]);
}

// The 8-11 Msun rule on its own: the library's integral minus the reference
// 11-40 Msun part leaves the 11 Msun row times ∫_8^11 φ m dm / 11.
TEST(SniiYields, BelowGridMassesUseThe11MsunFractions) {
  const SniiReference ref;
  const double mass_8_11 = kA * (std::pow(8.0, -0.35) - std::pow(11.0, -0.35)) / 0.35;
  for (double z : {0.0, 1.9e-4, 1.9e-2}) {
    const Composition c = testing::yields().snii_ejecta_per_msun(z);
    for (int s : {species::H, species::O, species::Fe, species::Other}) {
      const double upper = simpson([&](double m) { return ref.ejecta(s, m, z); }, kGridKnots);
      const double expected = ref.row_value(s, 11.0, z) * mass_8_11 / 11.0;
      EXPECT_NEAR(c[static_cast<std::size_t>(s)] - upper, expected, 1e-8 * c[static_cast<std::size_t>(s)])
          << "Z = " << z << " species " << kSymbols[static_cast<std::size_t>(s)];
    }
  }
}

TEST(SniiYields, InvalidBirthMetallicityThrows) {
  EXPECT_THROW((void)testing::yields().snii_ejecta_per_msun(-1e-3), Error);
  EXPECT_THROW((void)testing::yields().snii_ejecta_per_msun(std::nan("")), Error);
}

}  // namespace
}  // namespace mpsph::chemistry
