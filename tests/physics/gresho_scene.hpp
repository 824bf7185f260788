#pragma once
// Gresho & Chan (1990) vortex through the Simulation (gravity off, periodic
// cube, individual steps with the limiter); shared by gresho_quick.cpp and
// gresho_slow.cpp. The exact solution is stationary, so any change of
// v_phi(R) is numerical: L1(v_phi) against the initial profile, and the
// binned peak speed against the exact binned peak.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gravity_scene.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "sph_driver.hpp"

namespace mpsph::gresho_scene {

// Absolute bound on L1(v_phi) at 16^3, t = 0.4, derived in gresho_quick.cpp.
inline constexpr double kL1Bound16 = 0.25;

struct GreshoResult {
  std::size_t n;
  double l1;          // mean |v_phi - v_exact(R)| over particles with R < 0.5
  double peak_ratio;  // max binned v_phi / max binned exact v_phi
  double wall;
  std::uint64_t steps;
};

inline GreshoResult run_gresho(std::size_t n_per_side, double t_end) {
  ics::GreshoOptions opt;
  opt.n_per_side = n_per_side;
  const auto ic = ics::make_gresho(opt);
  ParticleStore s;
  ics::to_store(ic, s);
  io::SnapshotInfo info;
  info.box_size = ic.box_size;
  const std::string t = std::to_string(t_end);
  const scene::SceneResult res = scene::run_scene(
      "gresho_" + std::to_string(n_per_side), s,
      "GravityOn 0\nBoxSize 1\nTimeMax " + t + "\nTimeBetSnapshot " + t + "\nTimeBetStatistics " + t +
          "\nMaxSizeTimestep 0.01\nCourantFac 0.15\nSofteningComovingClass0 0.01\nTimestepLimiter 1\n",
      info);
  ParticleStore end;
  scene::read_last_snapshot(res.out, end);
  const double c = 0.5 * opt.box, r_max = 0.5, dr = 0.025;
  const std::size_t nb = static_cast<std::size_t>(r_max / dr);
  std::vector<double> vsum(nb, 0.0), esum(nb, 0.0), cnt(nb, 0.0);
  double l1 = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < end.n_gas(); ++i) {
    const auto& x = end.pos()[i];
    const auto& v = end.vel()[i];
    const double dx = x[0] - c, dy = x[1] - c, r = std::sqrt(dx * dx + dy * dy);
    if (r >= r_max || r <= 0) continue;
    const double vphi = (-dy * v[0] + dx * v[1]) / r;
    const double ve = ics::gresho_azimuthal_velocity(r);
    l1 += std::abs(vphi - ve);
    ++count;
    const std::size_t b = static_cast<std::size_t>(r / dr);
    vsum[b] += vphi;
    esum[b] += ve;
    cnt[b] += 1;
  }
  double peak = 0, peak_exact = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (cnt[b] == 0) continue;
    peak = std::max(peak, vsum[b] / cnt[b]);
    peak_exact = std::max(peak_exact, esum[b] / cnt[b]);
  }
  GreshoResult r{end.n_gas(), l1 / static_cast<double>(count), peak / peak_exact, res.wall_seconds, res.steps};
  sph::scene::write_error_row("gresho", r.n, "L1_vphi_t" + t.substr(0, 3), r.l1, r.wall, static_cast<long>(r.steps));
  std::printf("Gresho %zu^3 t=%.2f: L1(v_phi) %.4f, peak v_phi retained %.3f, %llu steps, %.1f s\n", n_per_side,
              t_end, r.l1, r.peak_ratio, static_cast<unsigned long long>(r.steps), r.wall);
  return r;
}


}  // namespace mpsph::gresho_scene
