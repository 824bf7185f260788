// Sod shock tube on the BCC lattice at 32 cells (294 912 particles) through
// the Simulation, and the convergence order from 16 to 32 cells
// (sod_scene.hpp; bounds derived in docs/validation.md, "Hydrodynamics").
#include <gtest/gtest.h>

#include <cmath>

#include "sod_scene.hpp"

using namespace mpsph;

// Measured: L1 rho 0.0119, v 0.0263, P 0.0129 at 32 cells; orders from 16
// cells 0.90 / 0.68 / 1.00. Bounds: the measurement + ~10% (0.013 for rho is
// the issue's; the legitimate variations of sod_quick.cpp move the errors
// by <= 1.2%, a 10% error increase is a ~11% coarser resolution). Orders:
// the density order >= 0.8 (issue 20; first order is expected at a shock),
// velocity and pressure >= the measured order - 0.1, three times the
// 0.034 a 1.2% change at both resolutions can move an order.
TEST(SodShockTube, BccL1WithinBoundsAt32CellsAndConverges) {
  const auto lo = sod_scene::run_simulation(16, ics::LatticeKind::bcc);
  const auto hi = sod_scene::run_simulation(32, ics::LatticeKind::bcc);
  ASSERT_EQ(hi.n, 294912u);
  EXPECT_LE(hi.l1.rho, sod_scene::kBound32.rho);
  EXPECT_LE(hi.l1.v, sod_scene::kBound32.v);
  EXPECT_LE(hi.l1.p, sod_scene::kBound32.p);
  const double o_rho = std::log2(lo.l1.rho / hi.l1.rho), o_v = std::log2(lo.l1.v / hi.l1.v),
               o_p = std::log2(lo.l1.p / hi.l1.p);
  std::printf("Sod BCC convergence order 16 -> 32 cells: rho %.3f, v %.3f, P %.3f\n", o_rho, o_v, o_p);
  EXPECT_GE(o_rho, 0.8);
  EXPECT_GE(o_v, 0.58);
  EXPECT_GE(o_p, 0.9);
}

// What the 16-cell bounds of sod_quick.cpp separate (docs/validation.md):
// changes of the tolerances and of the time stepping must stay inside all
// three, a kernel 14% wider (DesNumNgb 48) must fail all three, the cubic
// lattice by more than a factor 2.
TEST(SodShockTube, QuickBoundsSeparateTolerancesFromResolutionLoss) {
  using sod_scene::kBound16;
  for (const char* keys : {"CourantFac 0.075", "MaxNumNgbDeviation 0.01", "TimestepLimiter 0"}) {
    const auto r = sod_scene::run_simulation(16, ics::LatticeKind::bcc, keys, "_var");
    EXPECT_TRUE(sod_scene::within(r.l1, kBound16)) << keys;
  }
  const auto wide = sod_scene::run_simulation(16, ics::LatticeKind::bcc, "DesNumNgb 48", "_var");
  EXPECT_GT(wide.l1.rho, kBound16.rho);
  EXPECT_GT(wide.l1.v, kBound16.v);
  EXPECT_GT(wide.l1.p, kBound16.p);
  const auto cubic = sod_scene::run_simulation(16, ics::LatticeKind::cubic);
  EXPECT_GT(cubic.l1.rho, 2 * kBound16.rho);
  EXPECT_GT(cubic.l1.v, 2 * kBound16.v);
  EXPECT_GT(cubic.l1.p, 2 * kBound16.p);
}
