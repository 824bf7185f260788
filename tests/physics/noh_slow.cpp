// Noh implosion at 12 and 20 cells per radius (noh_scene.hpp): the second
// resolution, the convergence between the two, and what the 12-cell bounds
// of noh_quick.cpp separate (derivations there and in docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>

#include "noh_scene.hpp"

using namespace mpsph;
using noh_scene::kShockRadius;

// Measured at 20 cells/R (33 552 particles): plateau 37.5, shock 1.23 r_s,
// energy +2.9e-3 (it grows with resolution: +7.9e-4 / +1.5e-3 / +2.9e-3 at
// 12 / 16 / 20 cells, with 114 / 172 / 235 steps). Bounds: plateau +-10%
// and shock +-0.05 r_s as at 12 cells; energy 5e-3, 1.75x the measurement,
// the ratio of the 12-cell bound to its largest legitimate variation.
// Orders (12 -> 20): the plateau deficit 1 - rho/64 falls at 0.89, the
// shock offset r_shock/r_s - 1 at 1.21; asserted >= 0.75 and >= 1.0. A
// deficit that did not shrink with the kernel (wall heating spreading
// through the plateau, a floor from a wrong jump condition) gives order 0.
TEST(NohImplosion, PlateauAndShockConvergeFrom12To20CellsPerRadius) {
  const auto lo = noh_scene::run_noh(12), hi = noh_scene::run_noh(20);
  ASSERT_TRUE(lo.finite) << lo.first_bad;
  ASSERT_TRUE(hi.finite) << hi.first_bad;
  ASSERT_EQ(hi.n, 33552u);
  const auto& b = noh_scene::kBound20;
  EXPECT_GE(hi.plateau, b.plateau_min);
  EXPECT_LE(hi.plateau, b.plateau_max);
  EXPECT_NEAR(hi.r_shock / kShockRadius, b.shock_over_rs, b.shock_tol);
  EXPECT_LE(std::abs(hi.energy_drift), b.energy);
  const double log_res = std::log(20.0 / 12.0);
  const double o_plateau = std::log((1 - lo.plateau / 64) / (1 - hi.plateau / 64)) / log_res;
  const double o_shock = std::log((lo.r_shock / kShockRadius - 1) / (hi.r_shock / kShockRadius - 1)) / log_res;
  std::printf("Noh orders 12 -> 20 cells/R: plateau deficit %.3f, shock offset %.3f\n", o_plateau, o_shock);
  sph::scene::write_error_row("noh", hi.n, "shock_radius_rel_t0.6", hi.r_shock / kShockRadius - 1, hi.wall, hi.steps);
  sph::scene::write_error_row("noh", hi.n, "energy_rel_t0.6", std::abs(hi.energy_drift), hi.wall, hi.steps);
  EXPECT_GE(o_plateau, 0.75);
  EXPECT_GE(o_shock, 1.0);
}

// Time-step and neighbour-number tolerances must stay inside the 12-cell
// bounds; half or twice the viscosity, or a 14% wider kernel, must not.
TEST(NohImplosion, QuickBoundsSeparateTolerancesFromWrongDissipation) {
  sph::Params courant, ngb, both;
  courant.courant = 0.075;
  ngb.max_num_ngb_deviation = 0.01;
  both.courant = 0.075;
  both.max_num_ngb_deviation = 0.01;
  for (const auto& p : {courant, ngb, both})
    EXPECT_TRUE(noh_scene::within(noh_scene::run_noh(12, p), noh_scene::kBound12))
        << "CourantFac " << p.courant << " MaxNumNgbDeviation " << p.max_num_ngb_deviation;
  sph::Params a04, a16, wide;
  a04.art_visc = 0.4;
  a16.art_visc = 1.6;
  wide.des_num_ngb = 48;
  for (const auto& p : {a04, a16, wide})
    EXPECT_FALSE(noh_scene::within(noh_scene::run_noh(12, p), noh_scene::kBound12))
        << "ArtBulkViscConst " << p.art_visc << " DesNumNgb " << p.des_num_ngb;
}

// Opt-in, ~25 CPU-minutes (run with --gtest_also_run_disabled_tests
// --gtest_filter='NohImplosion.DISABLED_*'): the rows of docs/validation.md
// beyond the two test resolutions. 16 and 40 cells/R (268 096 particles):
// the plateau keeps rising and the shock keeps moving in, but at 40 cells/R
// the shock is still 15.6% outside r_s (the 10% is not reached).
// At 20 cells/R the energy error is the neighbour-number tolerance's
// (ngb +-0.01: 2.6x smaller; CourantFac 0.075: 1.2x), while at 12 cells/R
// it was the time step's (noh_quick.cpp).
TEST(NohImplosion, DISABLED_ConvergenceTo40CellsPerRadiusAndEnergyError) {
  const auto r16 = noh_scene::run_noh(16), r20 = noh_scene::run_noh(20), r40 = noh_scene::run_noh(40);
  EXPECT_GT(r20.plateau, r16.plateau);
  EXPECT_GT(r40.plateau, r20.plateau);
  EXPECT_LT(r40.r_shock, r20.r_shock);
  sph::Params ngb, courant;
  ngb.max_num_ngb_deviation = 0.01;
  courant.courant = 0.075;
  const auto n20 = noh_scene::run_noh(20, ngb), c20 = noh_scene::run_noh(20, courant);
  EXPECT_LT(std::abs(n20.energy_drift), 0.5 * std::abs(r20.energy_drift));
  EXPECT_LT(std::abs(c20.energy_drift), std::abs(r20.energy_drift));
}
