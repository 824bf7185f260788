// Sedov-Taylor blast in a periodic box: shock radius vs the self-similar
// R = xi0 (E t^2 / rho)^(1/5), xi0(5/3) = 1.15167 (scripts/mpsph/sedov.py
// integrates the similarity equations and tests this value).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sedov_scene.hpp"

using namespace mpsph;

using namespace mpsph::sedov_scene;

TEST(SedovBlast, ShockRadiusWithinFivePercentOfSelfSimilar) {
  ics::SedovOptions opt;
  opt.n_per_side = 32;
  const auto ic = ics::make_sedov(opt);
  sph::Params p;
  // The grad-h equations conserve energy only as far as the H constraint
  // holds: with GADGET's +-2 neighbours this blast drifts by 1.4% (halving
  // the step: 1.3%, so not a time-step error), with +-0.01 by 0.36%.
  p.max_num_ngb_deviation = 0.01;
  sph::scene::HydroRun run(ic.particles, p);
  const double e0 = run.kinetic_energy() + run.thermal_energy();
  const double t_end = 0.05;
  run.run_to(t_end);
  const double e1 = run.kinetic_energy() + run.thermal_energy();
  const double r_exact = kXi0 * std::pow(ic.injected_energy * t_end * t_end / opt.density, 0.2);
  const double dx = opt.box / static_cast<double>(opt.n_per_side);
  const Shock sh = measure(run.store(), 0.5 * opt.box, 0.25 * dx, 0.5 * opt.box);
  // A smoothed step is centred on its half-maximum: that is where the shock
  // is. The peak sits about one kernel half-width behind (reported only).
  const double err = std::abs(sh.r_half - r_exact) / r_exact;
  std::printf("Sedov t=%.3g: R_exact %.4f, R_peak %.4f (rho_peak %.3f, exact jump 4), R_half-max %.4f, "
              "energy drift %.2e, steps %ld\n",
              t_end, r_exact, sh.r_peak, sh.rho_peak, sh.r_half, (e1 - e0) / e0, run.steps());
  sph::scene::write_error_row("sedov", run.store().n_gas(), "shock_radius_rel_t0.05", err, run.wall_seconds(),
                              run.steps());
  EXPECT_LT(err, 0.05);
  EXPECT_LT(std::abs(e1 - e0) / e0, 0.01);
  EXPECT_GT(sh.rho_peak, 2.0);  // a real shock, not a smeared wave (exact jump 4)
}


// Bounds (sedov_scene.hpp) at the production tolerances (CourantFac 0.15,
// ngb +-2), from the measurements in docs/validation.md (energy +3.0%, shock
// +1.2% at the bin edge, +1.5% interpolated):
// - energy: |dE/E| <= 3.5%. The legitimate variations measured moved it to
//   +2.8% (MaxSizeTimestep 0.001) .. +3.2% (TimeBetStatistics 0.005; 2 ranks:
//   identical); 3.5% is the largest of them + 0.3%. Without the limiter +22%.
// - shock: the half-maximum radius interpolated between bin centres (the
//   bin edge itself moves in steps of 2.2% of R) within 3% of R. The same
//   variations (and CourantFac 0.075, ngb +-0.01, DesNumNgb 48) put it at
//   +0.5% .. +2.2%; without the limiter +4.5%, with ArtBulkViscConst 0.4 /
//   1.6 at -9.3% / +5.8%: all fail.
// The limiter-off run must fail the energy bound by far (3x); the bin-edge
// radius keeps the acceptance bound of 5%. sedov_slow.cpp checks that the
// variations named here fall where they are said to.
TEST(SedovBlast, SimulationNeedsTheTimestepLimiter) {
  const SimSedov on = run_sim_sedov("sedov_limiter"), off = run_sim_sedov("sedov_nolimiter", "TimestepLimiter 0");
  sph::scene::write_error_row("sedov_simulation", 32768, "shock_radius_rel_t0.05", on.err, on.wall,
                              static_cast<long>(on.steps));
  sph::scene::write_error_row("sedov_simulation", 32768, "shock_radius_interp_rel_t0.05", std::abs(on.err_lin),
                              on.wall, static_cast<long>(on.steps));
  sph::scene::write_error_row("sedov_simulation", 32768, "energy_rel_t0.05", std::abs(on.energy_drift), on.wall,
                              static_cast<long>(on.steps));
  EXPECT_LE(std::abs(on.energy_drift), kEnergyBound);
  EXPECT_LE(std::abs(on.err_lin), kShockBound);
  EXPECT_LT(on.err, 0.05);
  EXPECT_GT(std::abs(off.energy_drift), 3.0 * std::abs(on.energy_drift));
}

// The +3% energy error of the production run is the two tolerances, not a
// leak: halving CourantFac alone gives +1.9%, ngb +-0.01 alone +1.1%, both
// together +0.24% (measured). Bound 0.5%, twice that: a tolerance-independent
// error (an unpaired force, a wrong kick) above 0.5% fails, and so would
// either tolerance alone.
TEST(SedovBlast, SimulationEnergyErrorVanishesWithTheTolerances) {
  const SimSedov tight = run_sim_sedov("sedov_tight", "CourantFac 0.075\nMaxNumNgbDeviation 0.01");
  sph::scene::write_error_row("sedov_simulation_tight", 32768, "energy_rel_t0.05", std::abs(tight.energy_drift),
                              tight.wall, static_cast<long>(tight.steps));
  EXPECT_LE(std::abs(tight.energy_drift), 0.005);
  EXPECT_LE(std::abs(tight.err_lin), kShockBound);
}

// Error against run time at the two lower resolutions (the 32^3 row comes
// from ShockRadiusWithinFivePercentOfSelfSimilar): rows for
// docs/validation.md. The coarse blasts are only required to be shocks
// whose position error shrinks with resolution.
TEST(SedovBlast, ShockRadiusErrorShrinksWithResolution) {
  std::vector<double> errs;
  for (std::size_t n : {12u, 16u, 24u}) {
    ics::SedovOptions opt;
    opt.n_per_side = n;
    const auto ic = ics::make_sedov(opt);
    sph::Params p;
    p.max_num_ngb_deviation = 0.01;
    sph::scene::HydroRun run(ic.particles, p);
    const double t_end = 0.05;
    run.run_to(t_end);
    const double r_exact = kXi0 * std::pow(ic.injected_energy * t_end * t_end / opt.density, 0.2);
    const double dx = opt.box / static_cast<double>(n);
    const Shock sh = measure(run.store(), 0.5 * opt.box, 0.25 * dx, 0.5 * opt.box);
    const double err = std::abs(sh.r_half - r_exact) / r_exact;
    std::printf("Sedov %zu^3: R_exact %.4f R_half-max %.4f err %.3f\n", n, r_exact, sh.r_half, err);
    sph::scene::write_error_row("sedov", run.store().n_gas(), "shock_radius_rel_t0.05", err, run.wall_seconds(),
                                run.steps());
    errs.push_back(err);
  }
  EXPECT_LT(errs[2], errs[0]);
}
