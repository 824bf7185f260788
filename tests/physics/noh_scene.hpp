#pragma once
// Noh (1987) spherical implosion to t = 0.6 with the global-step driver
// (sph_driver.hpp), shared by noh_quick.cpp and noh_slow.cpp. Exact 3-D
// solution for gamma = 5/3 and inflow speed 1: a shock at r_s = t/3, at rest
// behind it with rho = ((g+1)/(g-1))^3 = 64; ahead of it the cold gas still
// falls in at speed 1 with rho = (1 + t/r)^2.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hydro_tests.hpp"
#include "sph_driver.hpp"

namespace mpsph::noh_scene {

inline constexpr double kTime = 0.6;
inline constexpr double kShockRadius = kTime / 3.0;  // (g - 1)/2 * v_in * t
inline constexpr double kPostShockDensity = 64.0;

// Bounds at 12 cells per radius (noh_quick.cpp, derived there and in
// docs/validation.md): plateau density, shock radius / r_s, |dE/E|.
struct NohBounds {
  double plateau_min, plateau_max, shock_over_rs, shock_tol, energy;
};
inline constexpr NohBounds kBound12{20.0, 24.5, 1.42, 0.05, 1.5e-3};
inline constexpr NohBounds kBound20{34.0, 41.0, 1.23, 0.05, 5e-3};

inline double exact_density(double r) {
  return r < kShockRadius ? kPostShockDensity : (1 + kTime / r) * (1 + kTime / r);
}

struct NohResult {
  std::size_t cells = 0, n = 0;
  double plateau = 0;       // mean rho of the particles at 0.4 r_s < r < 0.8 r_s (exact 64)
  double centre = 0;        // mean rho of the particles at r < 0.25 r_s (wall heating; exact 64)
  double r_shock = 0;       // where the binned mean v_r first falls below -1/2 going outwards (exact r_s)
  double energy_drift = 0;  // (E(t) - E(0)) / E(0), E = kinetic + thermal
  double wall = 0;
  long steps = 0;
  bool finite = true;       // no NaN, no A <= 0 at any of the checks t = 0.1, 0.2, ..., 0.6
  std::string first_bad;
};

inline bool within(const NohResult& r, const NohBounds& b) {
  return r.finite && r.plateau >= b.plateau_min && r.plateau <= b.plateau_max &&
         std::abs(r.r_shock / kShockRadius - b.shock_over_rs) <= b.shock_tol && std::abs(r.energy_drift) <= b.energy;
}

inline NohResult run_noh(std::size_t cells_per_radius, const sph::Params& params = {}) {
  ics::NohOptions opt;
  opt.cells_per_radius = cells_per_radius;
  const auto ic = ics::make_noh(opt);
  sph::scene::HydroRun run(ic, params);
  NohResult res;
  res.cells = cells_per_radius;
  const double e0 = run.kinetic_energy() + run.thermal_energy();
  // Check in stages so that a failure names the time it happened at.
  for (int k = 1; k <= 6 && res.finite; ++k) {
    const double t = 0.1 * k;
    run.run_to(t);
    auto& s = run.store();
    const auto& a = s.get<double>(sph::field::entropy);
    const auto& rho = s.get<double>(sph::field::density);
    for (std::size_t i = 0; i < s.n_gas() && res.finite; ++i) {
      bool ok = std::isfinite(a[i]) && a[i] > 0 && std::isfinite(rho[i]) && rho[i] > 0;
      for (int d = 0; d < 3; ++d) ok = ok && std::isfinite(s.pos()[i][d]) && std::isfinite(s.vel()[i][d]);
      if (!ok) {
        res.finite = false;
        res.first_bad = "t = " + std::to_string(t) + " particle " + std::to_string(i) + " A = " + std::to_string(a[i]) +
                        " rho = " + std::to_string(rho[i]);
      }
    }
  }
  auto& s = run.store();
  res.n = s.n_gas();
  res.steps = run.steps();
  res.energy_drift = (run.kinetic_energy() + run.thermal_energy() - e0) / e0;
  const auto& rho = s.get<double>(sph::field::density);
  const double rs = kShockRadius, dr = 0.1 * rs;
  const std::size_t nb = 20;  // bins out to 2 r_s
  std::vector<double> vr_sum(nb, 0.0), rho_sum(nb, 0.0), cnt(nb, 0.0);
  double plateau = 0, n_plateau = 0, centre = 0, n_centre = 0;
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    const auto& x = s.pos()[i];
    const auto& v = s.vel()[i];
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (r > 0.4 * rs && r < 0.8 * rs) {
      plateau += rho[i];
      ++n_plateau;
    }
    if (r < 0.25 * rs) {
      centre += rho[i];
      ++n_centre;
    }
    const std::size_t b = static_cast<std::size_t>(r / dr);
    if (b < nb && r > 0) {
      vr_sum[b] += (x[0] * v[0] + x[1] * v[1] + x[2] * v[2]) / r;
      rho_sum[b] += rho[i];
      ++cnt[b];
    }
  }
  res.plateau = plateau / n_plateau;
  res.centre = centre / n_centre;
  // Half-way crossing of the velocity step (0 behind, -1 ahead), linear
  // between bin centres: a smoothed step is centred on its half-way point.
  for (std::size_t b = 1; b < nb; ++b) {
    if (cnt[b] == 0 || cnt[b - 1] == 0) continue;
    const double v0 = vr_sum[b - 1] / cnt[b - 1], v1 = vr_sum[b] / cnt[b];
    if (v0 >= -0.5 && v1 < -0.5) {
      res.r_shock = (b - 0.5 + (v0 + 0.5) / (v0 - v1)) * dr;
      break;
    }
  }
  res.wall = run.wall_seconds();
  std::printf("Noh %zu cells/R (N=%zu) t=0.6: plateau rho %.2f, centre rho %.2f (exact 64), shock at %.4f "
              "(exact %.4f), energy drift %+.3e, %ld steps, %.1f s\n",
              cells_per_radius, res.n, res.plateau, res.centre, res.r_shock, rs, res.energy_drift,
              res.steps, res.wall);
  std::printf("Noh %zu profile, r/r_s: mean rho (exact) mean v_r (exact):", cells_per_radius);
  for (std::size_t b = 0; b < nb; ++b)
    if (cnt[b] > 0)
      std::printf(" %.2f: %.1f (%.1f) %.2f (%g);", (b + 0.5) * 0.1, rho_sum[b] / cnt[b], exact_density((b + 0.5) * dr),
                  vr_sum[b] / cnt[b], (b + 0.5) * dr < rs ? 0.0 : -1.0);
  std::printf("\n");
  sph::scene::write_error_row("noh", res.n, "postshock_density_rel_t0.6", std::abs(res.plateau - 64.0) / 64.0,
                              res.wall, res.steps);
  return res;
}

}  // namespace mpsph::noh_scene
