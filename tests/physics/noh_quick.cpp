// Noh (1987) spherical implosion to t = 0.6 at 12 cells per radius
// (noh_scene.hpp): a very strong shock (infinite Mach number) must not
// produce NaNs or non-positive entropies, and the post-shock plateau, the
// shock position and the energy error must stay where they were measured
// (docs/validation.md, "Hydrodynamics"). The second resolution (20 cells
// per radius) and the convergence between the two are in noh_slow.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "noh_scene.hpp"

using namespace mpsph;
using noh_scene::kShockRadius;

// Measured at 12 cells/R (7208 particles): plateau 22.3 (exact 64), shock at
// 1.42 r_s, energy +7.9e-4. At 20 cells/R: 37.5, 1.23 r_s, +2.9e-3. At these
// resolutions r_s is 2.4-4 pre-shock spacings, and the plateau deficit
// 1 - rho/64 and the shock offset fall at order 0.89 and 1.2 (12 -> 20).
// Bounds:
// - plateau 20 <= rho <= 24.5 (-10% / +10%): at the measured order a 10% lower
//   plateau is a ~5% coarser resolution. CourantFac 0.075 and ngb +-0.01 moved
//   it by <= 0.5%; ArtBulkViscConst 0.4 / 1.6 give 39.2 / 11.9, DesNumNgb 48
//   19.2: all fail.
// - shock at (1.42 +- 0.05) r_s: those variations moved it by <= 0.2%; alpha
//   0.4 / 1.6 give 1.23 / 1.84 r_s, DesNumNgb 48 1.51 r_s: all fail. The
//   offset follows from mass conservation with the low plateau, and it is
//   not within the 10% even at 40 cells/R (268 096 particles,
//   23 CPU-minutes: 1.156 r_s, plateau 55.7; docs/validation.md).
// - energy |dE/E| <= 1.5e-3: the largest of the variations was 9.2e-4
//   (ngb +-0.01; CourantFac 0.075: 4.4e-4, both: 2.2e-4, so the error is the
//   time step's); alpha 0.4 gives 4.8e-3.
TEST(NohImplosion, StaysFiniteAndPositiveThroughStrongShock) {
  const auto r = noh_scene::run_noh(12);
  ASSERT_TRUE(r.finite) << r.first_bad;
  ASSERT_EQ(r.n, 7208u);
  sph::scene::write_error_row("noh", r.n, "shock_radius_rel_t0.6", r.r_shock / kShockRadius - 1, r.wall, r.steps);
  sph::scene::write_error_row("noh", r.n, "energy_rel_t0.6", std::abs(r.energy_drift), r.wall, r.steps);
  const auto& b = noh_scene::kBound12;
  EXPECT_GE(r.plateau, b.plateau_min);
  EXPECT_LE(r.plateau, b.plateau_max);
  EXPECT_NEAR(r.r_shock / kShockRadius, b.shock_over_rs, b.shock_tol);
  EXPECT_LE(std::abs(r.energy_drift), b.energy);
}
