// Isochoric cooling of one particle from 10^7 K, implicit solve against the
// same ODE du/dt = -n_e n_t Λ_N / ρ integrated by an independent adaptive
// integrator (GSL odeiv2 rk8pd, relative tolerance 1e-12). Writes the error
// table with the cost per call to cooling_error_table.csv for docs/validation.md.

#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cooling_test_support.hpp"

namespace mpsph::cooling {
namespace {

using testing::kSolarZ;
using testing::rho_from_nh;
using testing::tables;
using testing::test_units;

constexpr std::array<double, 5> kStepFactors = {0.01, 0.1, 1.0, 10.0, 100.0};
constexpr double kT0 = 1e7;

struct Case {
  const char* name;
  double Z;
  double n_h;
};
constexpr std::array<Case, 6> kCases = {{{"solar", kSolarZ, 1e-3},
                                         {"solar", kSolarZ, 1e-1},
                                         {"solar", kSolarZ, 10.0},
                                         {"primordial", 0.0, 1e-3},
                                         {"primordial", 0.0, 1e-1},
                                         {"primordial", 0.0, 10.0}}};

struct OdeParams {
  const Cooling* cooling;
  double rho, Z, u0;
};

// y = u/u0 so that the absolute tolerance is meaningful.
int rhs(double, const double y[], double dydt[], void* p) {
  const auto* q = static_cast<const OdeParams*>(p);
  dydt[0] = q->cooling->cooling_rate(y[0] * q->u0, q->rho, q->Z) / q->u0;
  return GSL_SUCCESS;
}

// u(t) at each of `times` (increasing), by rk8pd with tight tolerances.
std::vector<double> reference(const Cooling& c, double u0, double rho, double Z,
                              const std::vector<double>& times) {
  gsl_set_error_handler_off();
  OdeParams p{&c, rho, Z, u0};
  gsl_odeiv2_system sys{rhs, nullptr, 1, &p};
  const double h0 = 1e-6 * times.front();
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> drv(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, h0, 1e-14, 1e-12),
      gsl_odeiv2_driver_free);
  gsl_odeiv2_driver_set_nmax(drv.get(), 0);
  double t = 0;
  double y[1] = {1.0};
  std::vector<double> out;
  for (double target : times) {
    const int status = gsl_odeiv2_driver_apply(drv.get(), &t, target, y);
    EXPECT_EQ(status, GSL_SUCCESS) << gsl_strerror(status);
    out.push_back(y[0] * u0);
  }
  return out;
}

std::filesystem::path output_dir() {
  if (const char* d = std::getenv("MPSPH_OUTPUT_DIR")) return d;
  if (const char* d = std::getenv("MPSPH_BINARY_DIR")) return d;
  return std::filesystem::current_path();
}

// Measured, never asserted (timings belong to benchmarks): the best of a few
// repeats, so that a busy machine inflates it less.
double ns_per_call(const Cooling& c, double u0, double rho, double dt, double Z) {
  constexpr int kCalls = 4000;
  double best = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < 5; ++rep) {
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kCalls; ++k) sink += c.cool(u0 * (1.0 + 1e-9 * k), rho, dt, Z);
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_GT(sink, 0);
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / kCalls);
  }
  return best;
}

// One implicit Euler step has error (1/2) dt^2 |u''| with u'' = C' C for
// du/dt = -C(u): relative to u, (1/2) f^2 |d ln C / d ln u| at dt = f t_cool.
// The derivative is taken below u0, the side the step moves into.
double leading_error(const Cooling& c, double u0, double rho, double Z, double f) {
  const double eps = 1e-6;
  const double s = std::log(c.cooling_rate(u0 * (1 - eps), rho, Z) / c.cooling_rate(u0, rho, Z)) /
                   std::log(1 - eps);
  return 0.5 * f * f * std::abs(s);
}

// Allowance for the reference integrator's relative tolerance.
constexpr double kRoundoff = 1e-11;

TEST(CoolingIsochoric, ImplicitStepConvergesToTheReferenceAndNeverOvershoots) {
  const Units units = test_units();
  const Cooling c(tables(), units);
  const auto csv_path = output_dir() / "cooling_error_table.csv";
  std::ofstream csv(csv_path);
  csv << "gas,Z,n_H_cm3,T0_K,t_cool0_Myr,dt_over_tcool,T_reference_K,T_implicit_K,rel_err_u,ns_per_call\n";
  std::vector<std::vector<double>> u_ratio_per_case;

  for (const Case& k : kCases) {
    SCOPED_TRACE(std::string(k.name) + " n_H=" + std::to_string(k.n_h));
    const double rho = rho_from_nh(k.n_h, units);
    const double u0 = c.u_from_temperature(kT0);
    const double t_cool = c.cooling_time(u0, rho, k.Z);
    const double u_floor = c.u_floor();
    std::vector<double> times;
    for (double f : kStepFactors) times.push_back(f * t_cool);
    const auto u_ref = reference(c, u0, rho, k.Z, times);

    std::vector<double> err;
    std::vector<double> ratios;
    for (std::size_t s = 0; s < kStepFactors.size(); ++s) {
      const double dt = times[s];
      const double u = c.cool(u0, rho, dt, k.Z);
      ASSERT_TRUE(std::isfinite(u));
      EXPECT_GE(u, u_floor * (1 - 1e-14)) << "below the 10^4 K floor at dt/t_cool=" << kStepFactors[s];
      EXPECT_LE(u, u0) << "heated by cooling at dt/t_cool=" << kStepFactors[s];
      EXPECT_GE(c.temperature(u), floor_temperature * (1 - 1e-12));
      EXPECT_GE(u_ref[s], u_floor * (1 - 1e-9));  // the reference itself respects the floor
      // u satisfies its own implicit equation unless it sits on the floor.
      if (u > u_floor * (1 + 1e-12)) {
        EXPECT_NEAR(u - u0 - dt * c.cooling_rate(u, rho, k.Z), 0.0, 1e-10 * u0);
      }
      err.push_back(std::abs(u - u_ref[s]) / u_ref[s]);
      ratios.push_back(u / u0);
      csv << k.name << ',' << k.Z << ',' << k.n_h << ',' << kT0 << ','
          << units.time_to_s(t_cool) / (constants::seconds_per_year * 1e6) << ',' << kStepFactors[s]
          << ',' << c.temperature(u_ref[s]) << ',' << c.temperature(u) << ',' << err.back()
          << ',' << ns_per_call(c, u0, rho, dt, k.Z) << '\n';
    }
    u_ratio_per_case.push_back(ratios);

    // Where the reference has not yet reached the floor (dt <= t_cool) the
    // error must not grow as the step shrinks. From 10^7 K solar gas starts
    // on a flat stretch of the curve (log T 6.95-7.00 share one Λ_N), where
    // the implicit step is exact; the order of the scheme is checked from
    // other temperatures in LocalErrorIsSecondOrderInTheStep.
    EXPECT_LE(err[0], err[1] + kRoundoff);
    EXPECT_LE(err[1], err[2] + kRoundoff);
    EXPECT_NEAR(err[0], leading_error(c, u0, rho, k.Z, kStepFactors[0]),
                0.1 * leading_error(c, u0, rho, k.Z, kStepFactors[0]) + kRoundoff);
  }
  // Isochoric CIE cooling has du/dt proportional to n_H at fixed T, so in units of the
  // initial cooling time the outcome cannot depend on density.
  for (std::size_t k = 1; k < kCases.size(); ++k) {
    if (kCases[k].Z != kCases[k - 1].Z) continue;
    for (std::size_t s = 0; s < kStepFactors.size(); ++s) {
      EXPECT_NEAR(u_ratio_per_case[k][s], u_ratio_per_case[k - 1][s], 1e-9);
    }
  }
  std::cout << "[ cooling ] error table written to " << csv_path << '\n';
}

TEST(CoolingIsochoric, LocalErrorIsSecondOrderInTheStep) {
  const Units units = test_units();
  const Cooling c(tables(), units);
  const double rho = rho_from_nh(0.1, units);
  int checked = 0;
  for (double Z : {0.0, 1e-3, kSolarZ}) {
    // 0.02 dex above a node, so a 1% step stays inside one table cell.
    for (double log_t : {4.32, 5.12, 5.67, 6.32, 6.72, 7.52, 8.22}) {
      SCOPED_TRACE("Z " + std::to_string(Z) + " log T0 " + std::to_string(log_t));
      const double u0 = c.u_from_temperature(std::pow(10.0, log_t));
      const double t_cool = c.cooling_time(u0, rho, Z);
      const std::vector<double> fs = {1e-3, 1e-2};
      std::vector<double> times;
      for (double f : fs) times.push_back(f * t_cool);
      const auto u_ref = reference(c, u0, rho, Z, times);
      for (std::size_t s = 0; s < fs.size(); ++s) {
        const double err = std::abs(c.cool(u0, rho, times[s], Z) - u_ref[s]) / u_ref[s];
        const double predicted = leading_error(c, u0, rho, Z, fs[s]);
        EXPECT_NEAR(err, predicted, 0.1 * predicted + kRoundoff) << "f " << fs[s];
        if (predicted > 1e3 * kRoundoff) ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);  // most start points are on sloped parts of the curves
}

TEST(CoolingIsochoric, ResultIsMonotoneInStepLength) {
  const Units units = test_units();
  const Cooling c(tables(), units);
  for (const Case& k : kCases) {
    SCOPED_TRACE(std::string(k.name) + " n_H=" + std::to_string(k.n_h));
    const double rho = rho_from_nh(k.n_h, units);
    for (double T0 : {1e5, 3e6, 1e7, 1e9}) {
      const double u0 = c.u_from_temperature(T0);
      const double t_cool = c.cooling_time(u0, rho, k.Z);
      double prev = u0;
      for (int s = 0; s <= 800; ++s) {
        const double dt = t_cool * std::pow(10.0, -4.0 + 8.0 * s / 800.0);
        const double u = c.cool(u0, rho, dt, k.Z);
        EXPECT_LE(u, prev) << "T0 " << T0 << " dt/t_cool " << dt / t_cool;
        EXPECT_GE(u, c.u_floor() * (1 - 1e-14));
        prev = u;
      }
      // A step much longer than any cooling time ends on the floor.
      EXPECT_NEAR(c.cool(u0, rho, 1e8 * t_cool, k.Z), c.u_floor(), 1e-12 * c.u_floor());
    }
  }
}

TEST(CoolingIsochoric, HeatingBalancedByCoolingIsAFixedPoint) {
  // Solar gas at 3x10^4 K sits on the rising (thermally stable) side of the
  // cooling curve. With hydro heating equal to its radiative loss it must
  // stay put; displaced either way it moves towards, and not past, equilibrium.
  const Units units = test_units();
  const Cooling c(tables(), units);
  const double rho = rho_from_nh(0.1, units);
  const double u_eq = c.u_from_temperature(3e4);
  const double heat = -c.cooling_rate(u_eq, rho, kSolarZ);
  const double t_cool = c.cooling_time(u_eq, rho, kSolarZ);
  for (double f : {0.01, 0.1, 1.0, 3.0}) {
    const double dt = f * t_cool;
    EXPECT_NEAR(c.cool(u_eq, rho, dt, kSolarZ, heat), u_eq, 1e-9 * u_eq) << f;
    const double up = c.cool(0.9 * u_eq, rho, dt, kSolarZ, heat);
    EXPECT_GT(up, 0.9 * u_eq);
    EXPECT_LE(up, u_eq * (1 + 1e-12));
    const double down = c.cool(1.1 * u_eq, rho, dt, kSolarZ, heat);
    EXPECT_LT(down, 1.1 * u_eq);
    EXPECT_GE(down, u_eq * (1 - 1e-12));
  }
}

TEST(CoolingIsochoric, HydroExpansionMayGoBelowTheFloorButCoolingDoesNot) {
  const Units units = test_units();
  const Cooling c(tables(), units);
  const double rho = rho_from_nh(1.0, units);
  const double uf = c.u_floor();
  const double u0 = c.u_from_temperature(2e4);
  const double t_cool = c.cooling_time(u0, rho, kSolarZ);
  // Adiabatic loss alone to 0.8 u_floor: cooling adds nothing there.
  const double dudt = (0.8 * uf - u0) / t_cool;
  EXPECT_NEAR(c.cool(u0, rho, t_cool, kSolarZ, dudt), 0.8 * uf, 1e-12 * uf);
  // Adiabatic loss to 1.2 u_floor plus strong cooling: stops at the floor.
  const double dudt2 = (1.2 * uf - u0) / (100 * t_cool);
  const double u = c.cool(u0, rho, 100 * t_cool, kSolarZ, dudt2);
  EXPECT_GE(u, uf * (1 - 1e-14));
  EXPECT_LE(u, 1.2 * uf);
  // A hydro rate that would make u negative is limited and counted, never negative.
  EXPECT_EQ(c.hydro_limited_count(), 0u);
  const double v = c.cool(u0, rho, t_cool, kSolarZ, -10 * u0 / t_cool);
  EXPECT_GT(v, 0);
  EXPECT_EQ(c.hydro_limited_count(), 1u);
}

}  // namespace
}  // namespace mpsph::cooling
