// Temperature convention and the cooling rate: consistency with the table
// rows, units (h folded in), metallicity axis and its clamping.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cooling_test_support.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::cooling {
namespace {

using testing::kSolarZ;
using testing::rho_from_nh;
using testing::table_dir;
using testing::tables;
using testing::test_units;

constexpr double kXH = constants::hydrogen_mass_fraction;

// ne, nH, nt, log Λ_N of the row at log_t in one file, read independently.
std::vector<double> file_row(const std::string& name, double log_t) {
  std::ifstream in(table_dir() / name);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n <= 4) continue;
    std::istringstream s(line);
    double lt, ne, nh, nt, c5, c6;
    if ((s >> lt >> ne >> nh >> nt >> c5 >> c6) && std::abs(lt - log_t) < 1e-6) return {ne, nh, nt, c6};
  }
  ADD_FAILURE() << "no row " << log_t << " in " << name;
  return {1, 1, 1, 0};
}

TEST(CoolingThermo, TemperatureFollowsTheCodesOneConvention) {
  // physics.md §1: mu_ionised at T >= 1e4 K, mu_neutral below, whatever Z.
  const Units units = test_units();
  const Cooling c(tables(), units);
  for (double T : {1e4, 4e4, 3e5, 1e7, 1e9})
    EXPECT_NEAR(c.u_from_temperature(T), units.u_from_temperature(T, constants::mu_ionised),
                1e-14 * c.u_from_temperature(T)) << T;
  EXPECT_NEAR(c.u_from_temperature(5e3), units.u_from_temperature(5e3, constants::mu_neutral),
              1e-14 * c.u_from_temperature(5e3));
  // The floor u(1e4 K) = 210.5 (km/s)^2 and T* = 4e4 K at 841.9 (physics.md §1).
  EXPECT_NEAR(c.u_floor(), 210.5, 0.05);
  EXPECT_NEAR(c.u_from_temperature(4e4), 841.9, 0.1);
  // The ionisation plateau between u_neutral(1e4 K) and u_ionised(1e4 K) reads as 1e4 K.
  EXPECT_EQ(c.temperature(0.5 * (units.u_from_temperature(1e4, constants::mu_neutral) + c.u_floor())), 1e4);
}

TEST(CoolingThermo, TemperatureAndEnergyAreInverses) {
  const Cooling c(tables(), test_units());
  for (double log_t = 3.0; log_t <= 9.5; log_t += 0.0137) {
    const double T = std::pow(10.0, log_t);
    const double u = c.u_from_temperature(T);
    EXPECT_NEAR(c.temperature(u), T, 1e-11 * T) << "T " << T;
  }
  // u rises strictly with T (needed for a unique T(u)).
  double prev = 0;
  for (double log_t = 3.0; log_t <= 9.5; log_t += 0.01) {
    const double u = c.u_from_temperature(std::pow(10.0, log_t));
    EXPECT_GT(u, prev);
    prev = u;
  }
}

TEST(CoolingThermo, RateAtANodeIsNeNtLambdaOverRhoInCgs) {
  const Units units = test_units();
  const Cooling c(tables(), units);
  for (const char* name : {"m-00.cie", "mzero.cie", "m-10.cie"}) {
    const double Z = std::string(name) == "m-00.cie" ? kSolarZ : std::string(name) == "m-10.cie" ? 0.002 : 0.0;
    for (double log_t : {4.5, 5.3, 6.0, 7.5}) {
      const auto r = file_row(name, log_t);
      const double n_h = 0.1;
      const double rho = rho_from_nh(n_h, units);
      const double rho_cgs = n_h * constants::proton_mass_g / kXH;
      const double n_e = r[0] / r[1] * n_h;
      const double n_t = r[2] / r[1] * n_h;
      const double dudt_cgs = -n_e * n_t * std::pow(10.0, r[3]) / rho_cgs;
      // internal time unit in s with h folded in: (kpc/h)/(km/s)
      const double t_unit_s = units.length_cm / units.velocity_cm_s / units.hubble;
      const double expected = dudt_cgs / 1e10 * t_unit_s;
      const double u = c.u_from_temperature(std::pow(10.0, log_t));
      EXPECT_NEAR(c.cooling_rate(u, rho, Z), expected, 1e-10 * std::abs(expected)) << name << log_t;
      EXPECT_NEAR(c.cooling_time(u, rho, Z), u / std::abs(expected), 1e-10 * u / std::abs(expected));
      EXPECT_DOUBLE_EQ(c.timestep_limit(u, rho, Z, 0.25), 0.25 * c.cooling_time(u, rho, Z));
    }
  }
}

TEST(CoolingThermo, RateScalesLinearlyWithDensity) {
  const Cooling c(tables(), test_units());
  const double u = c.u_from_temperature(2e6);
  const double r1 = c.cooling_rate(u, 1e-3, kSolarZ);
  EXPECT_NEAR(c.cooling_rate(u, 3e-3, kSolarZ), 3 * r1, 1e-12 * std::abs(r1));
}

TEST(CoolingThermo, NothingCoolsAtOrBelowTenThousandKelvin) {
  const Cooling c(tables(), test_units());
  for (double Z : {0.0, kSolarZ}) {
    const double uf = c.u_floor();
    EXPECT_NEAR(c.temperature(uf), floor_temperature, 1e-9 * floor_temperature);
    EXPECT_EQ(c.cooling_rate(uf, 1.0, Z), 0.0);
    EXPECT_EQ(c.cooling_rate(0.5 * uf, 1.0, Z), 0.0);
    EXPECT_TRUE(std::isinf(c.cooling_time(0.5 * uf, 1.0, Z)));
    EXPECT_LT(c.cooling_rate(1.01 * uf, 1.0, Z), 0.0);
    EXPECT_EQ(c.cool(0.5 * uf, 1.0, 1e3, Z), 0.5 * uf);
  }
}

TEST(CoolingThermo, MetallicityAxisHitsTheTablesAtTheirNodes) {
  const auto& t = tables();
  const Cooling c(t, test_units());
  const double rho = 1e-3;
  for (int j = 0; j < CoolingTables::n_metallicities; ++j) {
    const double feh = CoolingTables::feh_nodes[static_cast<std::size_t>(j)];
    const double Z = j == 0 ? 0.0 : kSolarZ * std::pow(10.0, feh);
    for (int i : {5, 26, 60}) {
      const double T = std::pow(10.0, CoolingTables::log_t(i));
      const double u = c.u_from_temperature(T);
      const double x_e = t.ne_over_nh(CoolingTables::log_t(i), feh);
      const double x_t = t.nt_over_nh(CoolingTables::log_t(i), feh);
      // du/dt = -(X_H/m_p)^2 rho x_e x_t Λ_N ; compare ratios so units cancel.
      const double rate_ratio = c.cooling_rate(u, rho, Z) / c.cooling_rate(u, 2 * rho, Z);
      EXPECT_NEAR(rate_ratio, 0.5, 1e-12);
      const double lam = -c.cooling_rate(u, rho, Z) /
                         (x_e * x_t * t.lambda_n(CoolingTables::log_t(i), feh));
      const double lam_solar_ref = -c.cooling_rate(c.u_from_temperature(T), rho, kSolarZ) /
                                   (t.ne_over_nh(CoolingTables::log_t(i), 0.0) *
                                    t.nt_over_nh(CoolingTables::log_t(i), 0.0) *
                                    t.lambda_n(CoolingTables::log_t(i), 0.0));
      EXPECT_NEAR(lam / lam_solar_ref, 1.0, 1e-10) << "table " << j << " row " << i;
    }
  }
  // Between zero metals and [Fe/H] = -4 the metal-free table is used unclamped.
  EXPECT_EQ(c.cooling_rate(c.u_from_temperature(1e5), rho, 1e-7),
            c.cooling_rate(c.u_from_temperature(1e5), rho, 0.0));
  EXPECT_EQ(c.clamped_count(), 0u);
}

TEST(CoolingThermo, MetallicityBetweenTablesIsInterpolatedInFeH) {
  const auto& t = tables();
  const Cooling c(t, test_units());
  const double T = std::pow(10.0, 5.35);
  // [Fe/H] = -3.5: halfway between the metal-free file (at -4) and m-30.
  const double Z = kSolarZ * std::pow(10.0, -3.5);
  const double u = c.u_from_temperature(T);
  const double l0 = t.log_ne(0, 27) + t.log_nt(0, 27) + t.log_lambda_n(0, 27);
  const double l1 = t.log_ne(1, 27) + t.log_nt(1, 27) + t.log_lambda_n(1, 27);
  const double ref = c.cooling_rate(c.u_from_temperature(T), 1.0, kSolarZ) /
                     std::pow(10.0, t.log_ne(6, 27) + t.log_nt(6, 27) + t.log_lambda_n(6, 27));
  EXPECT_NEAR(c.cooling_rate(u, 1.0, Z) / ref, std::pow(10.0, 0.5 * (l0 + l1)),
              1e-10 * std::pow(10.0, 0.5 * (l0 + l1)));
}

TEST(CoolingThermo, OutOfRangeMetallicityIsClampedCountedAndWarnedOnce) {
  std::vector<std::string> warnings;
  const Cooling c(tables(), test_units(), [&](const std::string& m) { warnings.push_back(m); });
  const double u = c.u_from_temperature(1e6);
  const double top = kSolarZ * std::pow(10.0, 0.5);
  const double r_top = c.cooling_rate(u, 1.0, top);
  EXPECT_EQ(c.clamped_count(), 0u);
  EXPECT_EQ(c.cooling_rate(u, 1.0, 0.2), r_top);  // clamped to [Fe/H] = +0.5, not extrapolated
  EXPECT_EQ(c.cooling_rate(u, 1.0, 0.9), r_top);
  EXPECT_EQ(c.cooling_rate(u, 1.0, -1e-12), c.cooling_rate(u, 1.0, 0.0));
  (void)c.cool(u, 1.0, 1e-6, 0.3);
  EXPECT_EQ(c.clamped_count(), 4u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("0.2"), std::string::npos) << warnings[0];
  EXPECT_THROW(c.cooling_rate(u, 1.0, std::nan("")), Error);
}

TEST(CoolingThermo, BadInputToCoolThrows) {
  const Cooling c(tables(), test_units());
  const double u = c.u_from_temperature(1e6);
  EXPECT_THROW(c.cool(-1.0, 1.0, 1.0, kSolarZ), Error);
  EXPECT_THROW(c.cool(u, 0.0, 1.0, kSolarZ), Error);
  EXPECT_THROW(c.cool(u, 1.0, -1.0, kSolarZ), Error);
  EXPECT_THROW(c.cool(std::nan(""), 1.0, 1.0, kSolarZ), Error);
  EXPECT_THROW(c.cool(u, 1.0, 1.0, kSolarZ, std::numeric_limits<double>::infinity()), Error);
  EXPECT_EQ(c.cool(u, 1.0, 0.0, kSolarZ), u);
}

TEST(CoolingThermo, MissingTableFolderNamesTheFile) {
  try {
    (void)CoolingTables::load("/nonexistent/cooling");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cooling/mzero.cie"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpsph::cooling
