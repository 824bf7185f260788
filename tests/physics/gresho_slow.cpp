// Gresho-Chan vortex to t = 1 (0.8 turns of the peak) at 16^3, 24^3 and
// 32^3 through the Simulation (gresho_scene.hpp): the longer-time rows of
// the error-against-run-time table.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gresho_scene.hpp"

using mpsph::gresho_scene::run_gresho;

TEST(GreshoVortex, AzimuthalVelocityErrorDecreasesWithResolutionToTimeOne) {
  const auto lo = run_gresho(16, 1.0), mid = run_gresho(24, 1.0), hi = run_gresho(32, 1.0);
  EXPECT_LT(mid.l1, lo.l1);
  EXPECT_LT(hi.l1, mid.l1);
  EXPECT_GT(lo.peak_ratio, 0.2);
  EXPECT_GT(hi.peak_ratio, lo.peak_ratio);
}

// The convergence the 16^3 bound of gresho_quick.cpp is derived from: L1 at
// 12, 14, 16, 18, 20^3 to t = 0.4, least-squares fit L1 = C n^-p in log-log.
// Measured p = 0.74 with 4.2% rms scatter (docs/validation.md). Asserted:
// p >= 0.6 (a resolution-independent error would give 0) and the 16^3 bound.
TEST(GreshoVortex, AzimuthalVelocityErrorConvergenceAtTimePointFour) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, l1_16 = 0;
  const std::size_t ns[] = {12, 14, 16, 18, 20};
  std::vector<double> lx, ly;
  for (std::size_t n : ns) {
    const auto r = run_gresho(n, 0.4);
    if (n == 16) l1_16 = r.l1;
    lx.push_back(std::log(static_cast<double>(n)));
    ly.push_back(std::log(r.l1));
  }
  const double m = static_cast<double>(lx.size());
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sx += lx[i];
    sy += ly[i];
    sxx += lx[i] * lx[i];
    sxy += lx[i] * ly[i];
  }
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx), icpt = (sy - slope * sx) / m;
  double rms = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) rms += std::pow(ly[i] - (icpt + slope * lx[i]), 2);
  rms = std::sqrt(rms / m);
  std::printf("Gresho t=0.4 fit: L1 = %.4f (n/12)^%.3f, rms scatter %.3f (log), fit at 16^3 %.4f, at 14^3 %.4f\n",
              std::exp(icpt + slope * std::log(12.0)), slope, rms, std::exp(icpt + slope * std::log(16.0)),
              std::exp(icpt + slope * std::log(14.0)));
  EXPECT_LE(slope, -0.6);
  EXPECT_LE(l1_16, mpsph::gresho_scene::kL1Bound16);
}
