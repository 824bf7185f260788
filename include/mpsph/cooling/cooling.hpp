#pragma once
// Metal-dependent radiative cooling (S06 §2.2.2, physics.md §5): isochoric,
// implicit over each particle's own step, nothing below 10^4 K.
//
// Conventions (derivation in docs/cooling.md):
//   n_H = X_H ρ / m_p,  X_H = constants::hydrogen_mass_fraction;
//   n_e = x_e n_H, n_t = x_t n_H from the SD93 row at (T, Z);
//   loss per volume = n_e n_t Λ_N(T, Z)  =>  du/dt = -n_e n_t Λ_N / ρ;
//   T <-> u by the code's one convention (Units::gas_temperature: μ_i at
//   T >= 10^4 K), so the floor is u(10^4 K) = 210.5 (km/s)^2.
// [Fe/H] = log10(Z / 0.02).
// All arguments and results are in internal units; the solver works in cgs.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mpsph/cooling/tables.hpp"
#include "mpsph/core/units.hpp"

namespace mpsph::cooling {

// Z_sun for the metallicity axis (physics.md §5, [unverified]: P1 may have
// used tracked Fe instead).
inline constexpr double solar_metallicity = 0.02;
// Below this temperature there is no radiative cooling at all (S06 §2.2.2).
inline constexpr double floor_temperature = 1e4;

class Cooling {
 public:
  // Receives the one-time warning when metallicity first leaves the tables.
  using WarningSink = std::function<void(const std::string&)>;

  // An empty sink writes the warning to std::cerr.
  Cooling(const CoolingTables& tables, const Units& units, WarningSink warn = {});

  // u after an isochoric step dt at density rho, metallicity Z (mass
  // fraction), with the hydrodynamic heating/cooling rate dudt_hydro held
  // fixed: the root of u - u_old - dt (dudt_hydro - Λ(u, rho, Z)/rho) = 0.
  // Never below min(u_old + dt dudt_hydro, u(10^4 K)); non-increasing in dt
  // when dudt_hydro = 0. Throws mpsph::Error on non-finite or non-positive
  // u_old or rho, negative dt, or non-finite Z.
  double cool(double u_old, double rho, double dt, double Z, double dudt_hydro = 0.0) const;

  // Radiative du/dt (<= 0; 0 at or below 10^4 K).
  double cooling_rate(double u, double rho, double Z) const;
  // u / |du/dt|; +infinity where nothing cools.
  double cooling_time(double u, double rho, double Z) const;
  // Optional time-step criterion: factor x cooling_time. The implicit solve
  // is stable at any dt; this only bounds the time-discretisation error.
  double timestep_limit(double u, double rho, double Z, double factor) const;

  // Units::gas_temperature / gas_u, with argument checks.
  double temperature(double u) const;
  double u_from_temperature(double T) const;
  // u(10^4 K): cooling never takes u below this.
  double u_floor() const;

  static double feh_from_metallicity(double Z);

  // Calls whose Z fell outside the tables and was clamped (Z < 0 to
  // primordial, [Fe/H] > +0.5 to +0.5). For the run summary.
  std::uint64_t clamped_count() const { return diag_->clamped.load(std::memory_order_relaxed); }
  // cool() calls where u_old + dt dudt_hydro <= 0 (a time step too long for
  // the hydrodynamics); the hydro change was limited to halve u instead.
  std::uint64_t hydro_limited_count() const {
    return diag_->hydro_limited.load(std::memory_order_relaxed);
  }

 private:
  // The two tables bracketing Z, blended on the fly.
  struct Blend {
    const double* lu_a;
    const double* lu_b;
    const double* ll_a;
    const double* ll_b;
    double w;
    double lu(int i) const { return lu_a[i] + w * (lu_b[i] - lu_a[i]); }
    double ll(int i) const { return ll_a[i] + w * (ll_b[i] - ll_a[i]); }
  };
  // In-cell log-linear pieces: log10 u and log10 L at the cell's lower end
  // and their slopes per dex of T.
  struct Cell {
    double lu0, su, ll0, sl;
  };
  Blend blend(double Z) const;
  static Cell cell(const Blend& b, int i);
  static int locate(const Blend& b, double log_u_cgs);

  struct Diagnostics {
    std::atomic<std::uint64_t> clamped{0};
    std::atomic<std::uint64_t> hydro_limited{0};
    std::atomic<bool> warned{false};
  };

  Units units_;
  WarningSink warn_;
  // Per table j and log T node i (j * n_log_t + i):
  std::vector<double> log_u_;  // log10 u [erg g^-1] at the node temperature
  std::vector<double> log_l_;  // log10(x_e x_t Λ_N) = log10(Λ_net / n_H^2) [erg cm^3 s^-1]
  double nh_per_rho_;          // X_H / m_p [g^-1]
  std::unique_ptr<Diagnostics> diag_;  // counters shared by const calls; keeps Cooling movable
};

}  // namespace mpsph::cooling
