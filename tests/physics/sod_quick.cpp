// Sod shock tube in 3-D (sod_scene.hpp): SPH against the exact Riemann
// solution at t = 0.2, L1 errors in 0.6 < x < 1.5 around the x = 1
// interface. Bounds on the BCC lattice (docs/validation.md, "Hydrodynamics");
// the cubic lattice, which SPH re-meshes, is kept as the record of why the
// lattice matters. 32 cells and the convergence order are in sod_slow.cpp.
#include <gtest/gtest.h>

#include "sod_scene.hpp"

using namespace mpsph;
using sod_scene::SodResult;

namespace {
// The Simulation run is shared by the two BCC tests below (computed once).
const SodResult& simulation_bcc16() {
  static const SodResult r = sod_scene::run_simulation(16, ics::LatticeKind::bcc);
  return r;
}
}  // namespace

// 36 864 particles through the Simulation with params/tests/sod.param, i.e.
// `mpsph-ic sod --cells-left 16 --lattice bcc` + `mpsph run` + hydro_check.py.
// Measured (docs/validation.md): L1 rho 0.0222, v 0.0422, P 0.0258.
// Anchor: SWIFT's GADGET-2 scheme (cubic spline, alpha = 0.8, Balsara) on its
// BCC tube, 147 456 particles: L1(rho) = 0.0104 (issue 20); our 32-cell run
// (294 912 particles) gives 0.0119 (sod_slow.cpp).
// Each bound is the measurement + 13% (0.025 for rho is the issue's; 0.048
// for v, 0.029 for P). Why 13%: the legitimate variations measured at this
// resolution move the three errors by at most 2.5% (CourantFac 0.15 ->
// 0.075, MaxNumNgbDeviation 2 -> 0.01, limiter off, 2 ranks: <= 1.2%; the
// global-step driver: 1.1 / 2.5 / 1.7%), while 13% more error is what a
// 13-20% coarser resolution costs at the measured orders (0.9 / 0.68 / 1.0,
// sod_slow.cpp): DesNumNgb 48 instead of 32 (a kernel 14% wider) gives
// +32% / +23% / +31% and fails all three; the cubic lattice 3.3 / 2.7 / 4.0x.
TEST(SodShockTube, BccL1WithinBoundsAt16Cells) {
  const SodResult& r = simulation_bcc16();
  ASSERT_EQ(r.n, 36864u);
  EXPECT_LE(r.l1.rho, sod_scene::kBound16.rho);
  EXPECT_LE(r.l1.v, sod_scene::kBound16.v);
  EXPECT_LE(r.l1.p, sod_scene::kBound16.p);
}

// The same scene with the global-step driver (one Courant step for all,
// tree rebuilt every step) must agree with the Simulation (time bins, drift
// prediction, limiter, snapshot round trip). Measured differences 1.1 / 2.5 /
// 1.7% (rho / v / P); tolerance 5%, twice the largest. Switching the
// limiter off does not change this scene (all particles share two bins).
TEST(SodShockTube, SimulationAgreesWithGlobalStepDriver) {
  const SodResult& sim = simulation_bcc16();
  const SodResult drv = sod_scene::run_driver(16, ics::LatticeKind::bcc);
  EXPECT_NEAR(sim.l1.rho, drv.l1.rho, 0.05 * drv.l1.rho);
  EXPECT_NEAR(sim.l1.v, drv.l1.v, 0.05 * drv.l1.v);
  EXPECT_NEAR(sim.l1.p, drv.l1.p, 0.05 * drv.l1.p);
}

// Cubic lattice (the scene used before issue 20): SPH re-meshes it, the
// error hardly falls with resolution (docs/validation.md keeps the numbers,
// 3-4x the BCC error at 16 cells). Only the monotone decrease is asserted.
TEST(SodShockTube, L1DensityErrorDecreasesWithResolution) {
  const SodResult lo = sod_scene::run_driver(8, ics::LatticeKind::cubic),
                  mid = sod_scene::run_driver(16, ics::LatticeKind::cubic),
                  hi = sod_scene::run_driver(24, ics::LatticeKind::cubic);
  EXPECT_LT(mid.l1.rho, lo.l1.rho);
  EXPECT_LT(hi.l1.rho, mid.l1.rho);
}
