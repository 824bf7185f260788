#pragma once
// Sedov-Taylor blast in a periodic box, shared by sedov_quick.cpp and
// sedov_slow.cpp: the half-maximum shock radius of the radial density
// profile against R = xi0 (E t^2 / rho)^(1/5), and the run through the full
// Simulation (bins, limiter, snapshots) with its energy error from energy.txt.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gravity_scene.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "sph_driver.hpp"

namespace mpsph::sedov_scene {

inline constexpr double kXi0 = 1.15167;

struct Shock {
  double r_peak, rho_peak, r_half;
  double r_half_lin;  // the half-maximum crossing interpolated linearly between the two bin centres around it
};

// Radial mass-weighted density profile about the box centre in bins of
// width dr; the shock is placed at the density peak, and also at the outer
// half-maximum point (less sensitive to the peak's SPH smoothing).
inline Shock measure(ParticleStore& s, double centre, double dr, double r_max) {
  const std::size_t nb = static_cast<std::size_t>(r_max / dr);
  std::vector<double> mrho(nb, 0.0), m(nb, 0.0);
  const auto& rho = s.get<double>(sph::field::density);
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    const auto& x = s.pos()[i];
    const double r = std::sqrt((x[0] - centre) * (x[0] - centre) + (x[1] - centre) * (x[1] - centre) +
                               (x[2] - centre) * (x[2] - centre));
    const std::size_t b = static_cast<std::size_t>(r / dr);
    if (b >= nb) continue;
    mrho[b] += s.mass()[i] * rho[i];
    m[b] += s.mass()[i];
  }
  Shock sh{0, 0, 0, 0};
  std::size_t peak = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (m[b] > 0 && mrho[b] / m[b] > sh.rho_peak) {
      sh.rho_peak = mrho[b] / m[b];
      peak = b;
    }
  }
  sh.r_peak = (peak + 0.5) * dr;
  const double half = 1.0 + 0.5 * (sh.rho_peak - 1.0);
  for (std::size_t b = peak; b < nb; ++b) {
    if (m[b] > 0 && mrho[b] / m[b] < half) {
      sh.r_half = b * dr;
      const double above = m[b - 1] > 0 ? mrho[b - 1] / m[b - 1] : sh.rho_peak, below = mrho[b] / m[b];
      sh.r_half_lin = (b - 0.5 + (above - half) / (above - below)) * dr;
      break;
    }
  }
  return sh;
}

struct SimSedov {
  double err, r_half, err_lin, r_half_lin, energy_drift, wall;
  std::uint64_t steps;
};
// Through the Simulation with individual time bins, with the keys of
// params/tests/sedov.param (statistics only at the end): the cold background
// sits on the longest steps while the blast needs ~1e-4, so without the
// Saitoh-Makino limiter the shock runs into sleeping particles.
// `overrides`: "Key value" lines replacing those keys, `name` the output folder.
inline SimSedov run_sim_sedov(const std::string& name, const std::string& overrides = "") {
  ics::SedovOptions opt;
  opt.n_per_side = 32;
  const auto ic = ics::make_sedov(opt);
  ParticleStore s;
  ics::to_store(ic.particles, s);
  io::SnapshotInfo info;
  info.box_size = opt.box;
  const scene::SceneResult res = scene::run_scene(
      name, s,
      scene::override_keys(
          "GravityOn 0\nBoxSize 1\nTimeMax 0.05\nTimeBetSnapshot 0.05\nTimeBetStatistics 0.05\n"
          "MaxSizeTimestep 0.01\nSofteningComovingClass0 0.01\nCourantFac 0.15\nDesNumNgb 32\n"
          "MaxNumNgbDeviation 2\nArtBulkViscConst 0.8\nTimestepLimiter 1\n",
          overrides),
      info);
  const auto& dir = res.out;
  const double wall = res.wall_seconds;
  const auto rows = scene::read_energy(dir);
  ParticleStore end;
  scene::read_last_snapshot(dir, end);
  const double dx = opt.box / static_cast<double>(opt.n_per_side);
  const Shock sh = measure(end, 0.5 * opt.box, 0.25 * dx, 0.5 * opt.box);
  const double r_exact = kXi0 * std::pow(ic.injected_energy * 0.05 * 0.05 / opt.density, 0.2);
  const double drift = rows.size() >= 2 ? rows.back()[4] / rows.front()[4] - 1 : 0.0;
  const SimSedov r{std::abs(sh.r_half - r_exact) / r_exact, sh.r_half, (sh.r_half_lin - r_exact) / r_exact,
                   sh.r_half_lin, drift, wall, res.steps};
  std::string what = overrides;
  for (auto& c : what)
    if (c == '\n') c = ',';
  std::printf("Sedov through the Simulation [%s]: R_exact %.4f, R_half-max %.4f (err %.4f), interpolated %.4f "
              "(err %+.4f), energy drift %+.4f, %llu steps, %.1f s\n",
              what.empty() ? "sedov.param" : what.c_str(), r_exact, r.r_half, r.err, r.r_half_lin, r.err_lin,
              r.energy_drift, static_cast<unsigned long long>(r.steps), r.wall);
  return r;
}

// Bounds of the 32^3 run through the Simulation at the production
// tolerances, derived in sedov_quick.cpp and docs/validation.md.
inline constexpr double kEnergyBound = 0.035;  // |dE/E| at t = 0.05
inline constexpr double kShockBound = 0.03;    // |R_half_lin - R| / R
inline bool within_bounds(const SimSedov& r) {
  return std::abs(r.energy_drift) <= kEnergyBound && std::abs(r.err_lin) <= kShockBound;
}

}  // namespace mpsph::sedov_scene
