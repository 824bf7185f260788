// Where a decoupled run's energy goes (S06 §2.1.1 with the bookkeeping of
// energy.txt): hot gas streaming at Mach 3 past a cold cloud 100x denser,
// gravity and cooling off, periodic box. Pairs couple while they approach
// faster than c_ij and decouple when they slow or recede, so hot particles'
// density sums gain and lose cold neighbours from one step to the next and
// their thermal energy jumps with no work done. energy.txt books the change
// of thermal energy whenever densities are recomputed, against the drift's
// prediction (density_renewal, column 15: the prediction error of standard
// SPH plus, with decoupling, those jumps) and the one-sided density's
// unmatched compression (decoupling_unbalanced, column 14). The decoupled
// run's extra energy change over the standard run of the same flow must be
// what these columns book beyond the standard run's. That is a check of the
// ledger, which would hold for a wrong predicate too; the second test
// predicts the energy a decoupling flip takes by direct summation, outside
// the code, so that wrong decoupling physics fails it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "gas_box.hpp"
#include "gravity_scene.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/sph/kernel.hpp"
#include "two_phase_scene.hpp"

using namespace mpsph;
using namespace mpsph::multiphase_scene;

namespace {

struct EnergyBudget {
  double e0 = 0, d_total = 0, unbalanced = 0, renewal = 0;
  double residual() const { return d_total - unbalanced - renewal; }
};

EnergyBudget run_shock_cloud(bool decoupled) {
  CloudScene sc;
  sc.n_hot_per_side = 16;
  sc.hot_velocity_x = 3.0 * std::sqrt(sc.gamma * sc.pressure / sc.rho_hot);
  ParticleStore ic;
  std::vector<char> cold;
  build_cloud(sc, ic, cold);
  io::SnapshotInfo info;
  info.box_size = 1.0;
  const auto res = scene::run_scene(decoupled ? "decoupling_energy_on" : "decoupling_energy_off", ic,
                                    "GravityOn 0\nBoxSize 1\nTimeMax 0.04\nTimeBetSnapshot 0\n"
                                    "TimeBetStatistics 0.01\nMaxSizeTimestep 0.005\nCourantFac 0.15\n"
                                    "SofteningComovingClass0 0.01\nDecouplingOn " +
                                        std::string(decoupled ? "1" : "0") + "\nDecouplingAlpha 50\n",
                                    info);
  const auto rows = scene::read_energy(res.out);
  EnergyBudget b;
  b.e0 = rows.front()[4];
  b.d_total = rows.back()[4] - rows.front()[4];
  b.unbalanced = rows.back()[13];
  b.renewal = rows.back()[14];
  std::printf("%s: %llu steps, E0 %.6e, dE %.4e, unbalanced %.4e, renewal %.4e, residual %.4e\n",
              decoupled ? "decoupled" : "standard ", static_cast<unsigned long long>(res.steps), b.e0, b.d_total,
              b.unbalanced, b.renewal, b.residual());
  return b;
}

}  // namespace

TEST(DecouplingEnergy, EnergyTxtAccountsForTheDecoupledRunsNonConservation) {
  const EnergyBudget off = run_shock_cloud(false), on = run_shock_cloud(true);
  EXPECT_EQ(off.unbalanced, 0.0);
  // Standard SPH conserves this flow's energy (measured 7e-5 of E0); the
  // decoupled run does not (measured -1.3 %).
  EXPECT_LT(std::abs(off.d_total), 1e-3 * off.e0);
  EXPECT_GT(std::abs(on.d_total), 20.0 * std::abs(off.d_total));
  // Measured: extra change -0.1190, booked extra -0.1188.
  const double extra = on.d_total - off.d_total;
  const double booked = on.renewal - off.renewal + on.unbalanced;
  EXPECT_NEAR(booked, extra, 0.05 * std::abs(extra));
}

namespace {

// Direct-summation SPH density written for this test alone (periodic
// minimum image, no tree, no shared code with src/sph): H solves
// (4 pi / 3) H^3 rho(H) = n_ngb m by bisection, counting the particles
// `counted(j)` allows besides i itself.
struct DirectDensity {
  const std::vector<Vec3>& pos;
  double mass, box, n_ngb;

  double rho_at(std::size_t i, double h, const std::vector<char>& skip) const {
    double rho = mass * sph::kernel::w(0.0, h);
    for (std::size_t j = 0; j < pos.size(); ++j) {
      if (j == i || skip[j]) continue;
      double r2 = 0;
      for (int k = 0; k < 3; ++k) {
        double d = pos[i][k] - pos[j][k];
        d -= box * std::round(d / box);
        r2 += d * d;
      }
      rho += mass * sph::kernel::w(std::sqrt(r2), h);
    }
    return rho;
  }
  double rho(std::size_t i, const std::vector<char>& skip) const {
    double lo = 1e-3 * box, hi = 0.5 * box;
    for (int it = 0; it < 60; ++it) {
      const double h = 0.5 * (lo + hi);
      (4.0 * std::numbers::pi / 3.0 * h * h * h * rho_at(i, h, skip) < n_ngb * mass ? lo : hi) = h;
    }
    return rho_at(i, 0.5 * (lo + hi), skip);
  }
};

struct FlipRun {
  std::vector<double> time, e_rad;  // energy.txt: total + radiated
  double d_total = 0, thermal0 = 0, radiated = 0, unbalanced = 0;
  ParticleStore end;  // at t = 3e-4
};

// A 8^3 lattice of gas at 2e7 K, n_H = 0.1, solar metallicity, at rest;
// eight sites 4 spacings apart start at 5e5 K (entropy ratio 40 < alpha =
// 50, so coupled) and cool through the ratio 50 within ~0.2 Myr, while the
// hot gas's cooling time is ~50 Myr and its sound crossing of a spacing
// ~20 Myr. Run for 1.7 Myr (code time 1.2e-3).
FlipRun run_flip(bool decoupled) {
  auto box = scene::make_box(0.1, 2e7, 80.0, 8);
  const auto& p = box.ics.pos();
  auto& u = box.ics.get<double>("InternalEnergy");
  const double dx = 80.0 / 8;
  for (int a : {2, 6})
    for (int b : {2, 6})
      for (int c : {2, 6}) {
        const Vec3 target{(a + 0.5) * dx, (b + 0.5) * dx, (c + 0.5) * dx};
        std::size_t best = 0;
        double best_r2 = 1e300;
        for (std::size_t i = 0; i < box.ics.n_gas(); ++i) {
          double r2 = 0;
          for (int k = 0; k < 3; ++k) r2 += (p[i][k] - target[k]) * (p[i][k] - target[k]);
          if (r2 < best_r2) best_r2 = r2, best = i;
        }
        u[best] *= 5e5 / 2e7;
      }
  const auto res = scene::run_scene(decoupled ? "decoupling_flip_on" : "decoupling_flip_off", box.ics,
                                    "GravityOn 0\nBoxSize 80\nHubbleParam 0.7\nCoolingOn 1\nInitialMetallicity 0.02\n"
                                    "TimeMax 0.0012\nTimeBetSnapshot 0.0003\nTimeBetStatistics 0.0001\n"
                                    "MaxSizeTimestep 0.0001\nMaxNumNgbDeviation 0.01\nSofteningComovingClass0 0.1\n"
                                    "DecouplingAlpha 50\nDecouplingOn " +
                                        std::string(decoupled ? "1" : "0") + "\n",
                                    box.info);
  const auto rows = scene::read_energy(res.out);
  FlipRun r;
  for (const auto& row : rows) r.time.push_back(row[0]), r.e_rad.push_back(row[12]);
  r.thermal0 = rows.front()[2];
  r.d_total = rows.back()[12] - rows.front()[12];
  r.radiated = rows.back()[11];
  r.unbalanced = rows.back()[13];
  // The first snapshot after the flips (t ~ 1.5e-4): the hot gas's entropy
  // then is the one the flips removed density at (it cools 1.4 % by the end).
  io::read_snapshot(res.out / "snapshot_001.hdf5", r.end);
  return r;
}

}  // namespace

// S06's decoupling takes a cold neighbour out of a hot particle's density
// without work being done, so the hot particle's u = A rho^(gamma-1) /
// (gamma - 1) drops at fixed entropy. Here the energy that loses is
// predicted by direct summation, independently of the code's density loop
// and of its energy ledger, and compared with the change of total +
// radiated energy that energy.txt measures from the particles.
TEST(DecouplingEnergy, CoolingNeighboursLeaveHotDensitiesWithTheEnergyDirectSummationPredicts) {
  const FlipRun off = run_flip(false), on = run_flip(true);
  const auto& pos = on.end.pos();
  const auto& rho = on.end.get<double>("Density");
  const auto& u = on.end.get<double>("InternalEnergy");
  const double m = on.end.mass()[0], g1 = constants::gamma_minus_1;
  const DirectDensity direct{pos, m, 80.0, 32.0};
  // The snapshot's order is not the ICs': the cold sites are found by their u.
  std::vector<char> none(pos.size(), 0), skip_cold(pos.size(), 0);
  const double u_max = *std::max_element(u.begin(), u.end());
  for (std::size_t i = 0; i < pos.size(); ++i) skip_cold[i] = u[i] < 1e-2 * u_max;
  ASSERT_EQ(std::count(skip_cold.begin(), skip_cold.end(), 1), 8);
  double predicted = 0, worst_rho = 0;
  std::size_t touched = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (skip_cold[i]) continue;
    const double with = direct.rho(i, none), without = direct.rho(i, skip_cold);
    worst_rho = std::max(worst_rho, std::abs(rho[i] / without - 1));
    if (with == without) continue;
    ++touched;
    const double A = g1 * u[i] / std::pow(rho[i], g1);
    predicted += m * A / g1 * (std::pow(without, g1) - std::pow(with, g1));
  }
  std::printf("flip: standard dE %.3e, decoupled dE %.4e, predicted %.4e (%zu hot particles), unbalanced %.2e, "
              "thermal0 %.4e, radiated %.4e, worst |rho/rho_direct - 1| %.2e\n",
              off.d_total, on.d_total, predicted, touched, on.unbalanced, on.thermal0, on.radiated, worst_rho);
  // Every cold site flipped: the hot gas's densities are the direct sums without them.
  EXPECT_LT(worst_rho, 2e-3);
  EXPECT_GT(touched, 8u * 20u);
  // Standard SPH conserves this flow; the decoupled run loses what the flips predict.
  EXPECT_LT(std::abs(off.d_total), 1e-5 * off.thermal0);
  EXPECT_LT(predicted, -3e-3 * on.thermal0);
  // Measured -9.8889e5 against -9.8658e5: the hot gas cools 0.2 % between
  // the flips and the snapshot whose entropies the prediction uses.
  EXPECT_NEAR(on.d_total, predicted, 0.01 * std::abs(predicted));
  // The loss comes when the cold sites cross the entropy ratio alpha, not at
  // start-up (coupled then: ratio 40) and not later.
  ASSERT_GE(on.time.size(), 13u);
  EXPECT_DOUBLE_EQ(on.time[1], 1e-4);
  EXPECT_LT(std::abs(on.e_rad[1] - on.e_rad[0]), 1e-6 * std::abs(predicted));
  EXPECT_DOUBLE_EQ(on.time[3], 3e-4);
  EXPECT_LT(std::abs(on.e_rad.back() - on.e_rad[3]), 1e-3 * std::abs(predicted));
}
