#include "mpsph/cooling/cooling.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::cooling {

namespace {

constexpr int kN = CoolingTables::n_log_t;
constexpr double kLn10 = 2.302585092994045684;
// Above log T = 8.5 the SD93 curves are free-free dominated (slope ~0.4-0.5
// over the last rows), so Λ_N is continued as T^(1/2) with the ionisation
// state frozen at full ionisation. [choice]
constexpr double kHotSlope = 0.5;
// Where u_old + dt du/dt_hydro <= 0, keep this fraction of u_old.
constexpr double kHydroLimitFraction = 0.5;
// log10 u within this of u(10^4 K) counts as on the floor, so that
// u_floor() itself, round-tripped through log10, does not radiate.
constexpr double kFloorTolDex = 1e-12;

inline double exp10(double x) { return std::exp(kLn10 * x); }

std::string show(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

Cooling::Cooling(const CoolingTables& tables, const Units& units, WarningSink warn)
    : units_(units),
      warn_(std::move(warn)),
      nh_per_rho_(constants::hydrogen_mass_fraction / constants::proton_mass_g),
      diag_(std::make_unique<Diagnostics>()) {
  if (!warn_) {
    warn_ = [](const std::string& m) { std::cerr << "warning: " << m << '\n'; };
  }
  // u(T) by the code's one convention (Units::gas_u): every table node is at
  // T >= 10^4 K, so u = k T / ((γ-1) μ_i m_p). The tables' own ionisation
  // state enters only the rate, through n_e and n_t.
  const double log_k = std::log10(constants::boltzmann_cgs /
                                  (constants::gamma_minus_1 * constants::mu_ionised * constants::proton_mass_g));
  const std::size_t size = static_cast<std::size_t>(CoolingTables::n_metallicities) * kN;
  log_u_.resize(size);
  log_l_.resize(size);
  for (int j = 0; j < CoolingTables::n_metallicities; ++j) {
    for (int i = 0; i < kN; ++i) {
      const std::size_t at = static_cast<std::size_t>(j) * kN + static_cast<std::size_t>(i);
      log_u_[at] = log_k + CoolingTables::log_t(i);
      log_l_[at] = tables.log_ne(j, i) + tables.log_nt(j, i) + tables.log_lambda_n(j, i);
    }
  }
}

double Cooling::feh_from_metallicity(double Z) { return std::log10(Z / solar_metallicity); }

Cooling::Blend Cooling::blend(double Z) const {
  if (!std::isfinite(Z)) throw Error("cooling: metallicity Z = " + show(Z) + " is not finite");
  const auto table = [this](int j) {
    return static_cast<std::size_t>(j) * kN;
  };
  const auto make = [&](int j, double w) {
    return Blend{&log_u_[table(j)], &log_u_[table(j + 1)], &log_l_[table(j)],
                 &log_l_[table(j + 1)], w};
  };
  constexpr double feh_lo = CoolingTables::feh_nodes.front();
  constexpr double feh_hi = CoolingTables::feh_nodes.back();
  const double feh = Z > 0 ? feh_from_metallicity(Z) : -std::numeric_limits<double>::infinity();
  // 0 <= Z < 0.02e-4 lies between the metal-free table and [Fe/H] = -4,
  // which are the same file: inside the tables, not clamped.
  if (Z >= 0 && feh <= feh_lo) return make(0, 0.0);
  // The tolerance keeps Z = 0.02 x 10^0.5 itself (rounded) inside.
  if (Z >= 0 && feh <= feh_hi + 1e-12) {
    const auto [j, w] = CoolingTables::bracket(std::min(feh, feh_hi));
    return make(j, w);
  }
  diag_->clamped.fetch_add(1, std::memory_order_relaxed);
  if (!diag_->warned.exchange(true)) {
    warn_("cooling: metallicity Z = " + show(Z) + " outside the SD93 tables (0 <= Z <= " +
          show(solar_metallicity * std::pow(10.0, feh_hi)) + "); clamped to the nearest table. "
          "Reported once; every clamped call is counted (Cooling::clamped_count).");
  }
  return Z < 0 ? make(0, 0.0) : make(CoolingTables::n_metallicities - 2, 1.0);
}

Cooling::Cell Cooling::cell(const Blend& b, int i) {
  if (i == kN - 1) return {b.lu(i), 1.0, b.ll(i), kHotSlope};
  const double lu0 = b.lu(i);
  const double ll0 = b.ll(i);
  return {lu0, (b.lu(i + 1) - lu0) / CoolingTables::d_log_t, ll0,
          (b.ll(i + 1) - ll0) / CoolingTables::d_log_t};
}

// Largest node i with log u_i <= log_u; requires log_u > log u_0.
int Cooling::locate(const Blend& b, double log_u_cgs) {
  if (b.lu(kN - 1) <= log_u_cgs) return kN - 1;
  int lo = 0;
  int hi = kN - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (b.lu(mid) <= log_u_cgs) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

double Cooling::cool(double u_old, double rho, double dt, double Z, double dudt_hydro) const {
  if (!(std::isfinite(u_old) && u_old > 0) || !(std::isfinite(rho) && rho > 0) ||
      !(std::isfinite(dt) && dt >= 0) || !std::isfinite(dudt_hydro)) {
    throw Error("cooling: bad input u_old = " + show(u_old) + ", rho = " + show(rho) +
                ", dt = " + show(dt) + ", du/dt_hydro = " + show(dudt_hydro) +
                " (need finite u_old > 0, rho > 0, dt >= 0)");
  }
  if (dt == 0) return u_old;
  double u_h = u_old + dt * dudt_hydro;
  if (!(u_h > 0)) {
    diag_->hydro_limited.fetch_add(1, std::memory_order_relaxed);
    u_h = kHydroLimitFraction * u_old;
  }
  const Blend b = blend(Z);
  const double v2 = units_.specific_energy_cgs();
  const double uh = u_h * v2;
  const double log_uh = std::log10(uh);
  // At or below u(10^4 K) nothing radiates.
  if (log_uh <= b.lu(0) + kFloorTolDex) return u_h;

  // Residual F(log T) = u - u_h + a L, L = n_e n_t Λ_N / n_H^2, so that
  // a L = dt_s n_e n_t Λ_N / ρ. Within one table cell log u and log L are
  // linear in log T, so F is a sum of exponentials in log T: convex. The
  // node scan below finds the highest cell where F changes sign (the root
  // continuously connected to u_h as dt -> 0, and non-increasing in dt), and
  // Newton from that cell's upper end converges to its unique root from above.
  const double a = units_.time_to_s(dt) * nh_per_rho_ * nh_per_rho_ * units_.density_to_cgs(rho);
  const int top = locate(b, log_uh);
  int i = top;
  while (exp10(b.lu(i)) - uh + a * exp10(b.ll(i)) >= 0) {
    // Even at this node's temperature the step radiates more than u_h - u_i.
    if (i == 0) return exp10(b.lu(0)) / v2;
    --i;
  }
  const Cell c = cell(b, i);
  // Upper end of the search: u_h itself in its own cell, else the node above.
  double t = i == top ? (log_uh - c.lu0) / c.su : CoolingTables::d_log_t;
  double u = exp10(c.lu0 + c.su * t);
  for (int k = 0; k < 100; ++k) {
    const double loss = a * exp10(c.ll0 + c.sl * t);
    const double f = u - uh + loss;
    if (f <= 0) break;
    const double step = f / (kLn10 * (c.su * u + c.sl * loss));
    t = std::max(t - step, 0.0);
    u = exp10(c.lu0 + c.su * t);
    if (step < 1e-13) break;
  }
  // Radiation only removes energy; keep rounding from returning u_h + 1 ulp.
  return std::min(u / v2, u_h);
}

double Cooling::cooling_rate(double u, double rho, double Z) const {
  const Blend b = blend(Z);
  const double v2 = units_.specific_energy_cgs();
  const double log_u = std::log10(u * v2);
  if (!(log_u > b.lu(0) + kFloorTolDex)) return 0.0;
  const int i = locate(b, log_u);
  const Cell c = cell(b, i);
  const double l = exp10(c.ll0 + c.sl * (log_u - c.lu0) / c.su);
  const double rho_cgs = units_.density_to_cgs(rho);
  const double dudt_cgs = -nh_per_rho_ * nh_per_rho_ * rho_cgs * l;
  return dudt_cgs / v2 * units_.time_to_s(1.0);
}

double Cooling::cooling_time(double u, double rho, double Z) const {
  const double r = cooling_rate(u, rho, Z);
  return r < 0 ? u / -r : std::numeric_limits<double>::infinity();
}

double Cooling::timestep_limit(double u, double rho, double Z, double factor) const {
  return factor * cooling_time(u, rho, Z);
}

double Cooling::temperature(double u) const {
  if (!(u > 0)) throw Error("cooling: temperature of u = " + show(u) + " (must be positive)");
  return units_.gas_temperature(u);
}

double Cooling::u_from_temperature(double T) const {
  if (!(T > 0)) throw Error("cooling: u of T = " + show(T) + " K (must be positive)");
  return units_.gas_u(T);
}

double Cooling::u_floor() const { return units_.gas_u(floor_temperature); }

}  // namespace mpsph::cooling
