// Gresho-Chan vortex at three resolutions to t = 0.4 (gresho_scene.hpp):
// any change of the stationary v_phi(R) is numerical (viscosity acting on
// the shear, and the particle noise standard SPH develops in it).
#include <gtest/gtest.h>

#include "gresho_scene.hpp"

using mpsph::gresho_scene::GreshoResult;
using mpsph::gresho_scene::run_gresho;


// t = 0.4 is 0.32 turns of the vortex peak (period 2 pi 0.2 / 1 = 1.26);
// 24^3 and 32^3 to t = 1 are in gresho_slow.cpp. At these resolutions the
// peak radius 0.2 is only 1.2-2 kernel supports, and standard SPH keeps
// about half of the binned peak. The L1 error is not the viscous decay:
// ArtBulkViscConst 0.4 / 1.0 / 1.6 change it by < 0.5% at 16^3 (the Balsara
// switch is ~0 in the shear), DesNumNgb 48 lowers it by 37%: it is the
// noise of the pressure gradient estimate with 32 neighbours.
//
// Absolute bound at the middle resolution, from the measured convergence
// (docs/validation.md): L1 at 12/14/16/18/20^3 = 0.289 / 0.241 / 0.227 /
// 0.195 / 0.202 fits L1 = 0.279 (n/12)^-0.74 with 4.2% rms scatter (the
// lattice's commensurability with the vortex radii 0.2 and 0.4). The fit
// gives 0.226 at 16^3; the bound 0.25 is the fit + 2.6 sigma of the scatter,
// the error the fit predicts at 14^3 (two cells fewer per side). Legitimate
// variations (CourantFac 0.075, ngb +-0.01, limiter off, MaxSizeTimestep
// 0.005, 2 ranks) moved the 16^3 value by <= 0.9%.
TEST(GreshoVortex, AzimuthalVelocityErrorDecreasesWithResolution) {
  const GreshoResult lo = run_gresho(12, 0.4), mid = run_gresho(16, 0.4), hi = run_gresho(20, 0.4);
  EXPECT_LT(mid.l1, lo.l1);
  EXPECT_LT(hi.l1, mid.l1);
  EXPECT_LE(mid.l1, mpsph::gresho_scene::kL1Bound16);
  // Not destroyed: the binned peak keeps at least 40% of its speed (a
  // vortex smeared or broken up by noise has no peak left), and keeps more
  // of it at higher resolution.
  EXPECT_GT(lo.peak_ratio, 0.4);
  EXPECT_GT(hi.peak_ratio, lo.peak_ratio);
}
