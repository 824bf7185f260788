// Courant step (physics.md §2.7) and the Saitoh-Makino limiter scan (§3.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "brute_force_finder.hpp"
#include "mpsph/sph/decoupling.hpp"
#include "mpsph/sph/sph.hpp"
#include "pipeline.hpp"
#include "scenes.hpp"

using namespace mpsph;
using namespace mpsph::sph;
using sph::testing::BruteForceFinder;

TEST(SphTimestep, CourantStepOfMediumAtRest) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 8, 1.0, 1.0);
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 2.0);
  const GasState g = bind_gas(s);
  const auto active = all_gas(s);
  std::vector<double> dt(active.size());
  courant_timesteps(s, p, active, dt);
  for (std::size_t i = 0; i < g.n; ++i) {
    // At rest v_sig,max = 2c: dt = 2 C H / (2 c).
    EXPECT_NEAR(dt[i], p.courant * g.hsml[i] / g.sound[i], 1e-12 * dt[i]);
  }
  EXPECT_TRUE(std::isinf(courant_timestep(1.0, 0.0, 0.15)));
}

TEST(SphTimestep, ApproachingFlowShortensCourantStep) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 8, 1.0, 1.0);
  for (std::size_t i = 0; i < s.n_gas(); ++i) s.vel()[i] = {s.pos()[i][0] < 0.5 ? 1.0 : -1.0, 0.0, 0.0};
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 1.0);
  const GasState g = bind_gas(s);
  // Particles next to the x = 0.5 collision plane: neighbours approach at
  // |w| up to 2, so v_sig,max = 2c + 3*2 exactly (a pair on the x axis).
  for (std::size_t i = 0; i < g.n; ++i) {
    if (std::abs(g.pos[i][0] - 0.5) < 0.1) {
      EXPECT_NEAR(g.vsig_max[i], 2.0 * g.sound[i] + 6.0, 1e-12 * g.vsig_max[i]) << i;
    }
  }
}

TEST(SphTimestep, LimiterCapsNeighboursOfShortStepAndIsOrderIndependent) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 8, 1.0, 1.0);
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 1.0);
  const GasState g = bind_gas(s);
  BruteForceFinder f(s.pos(), s.n_gas(), s.get<double>(field::hsml), 1.0);
  const std::size_t hot = 100;
  std::vector<double> dt(g.n, 1.0);
  dt[hot] = 1.0 / 64.0;
  auto active = all_gas(s);
  std::vector<double> dt_rev = dt;
  const auto res = limit_timesteps(s, f, active, std::span<double>(dt));
  std::set<std::size_t> ngb;
  f.for_each_pair_candidate(g.pos[hot], g.hsml[hot], [&](std::size_t j, const Vec3&, double) {
    if (j != hot) ngb.insert(j);
  });
  ASSERT_GT(ngb.size(), 20u);
  for (std::size_t i = 0; i < g.n; ++i) {
    if (i == hot) EXPECT_EQ(dt[i], 1.0 / 64.0);
    else if (ngb.count(i)) {
      EXPECT_EQ(dt[i], 4.0 / 64.0) << i;
      EXPECT_EQ(res.min_neighbour_dt[i], 1.0 / 64.0);
    } else EXPECT_EQ(dt[i], 1.0) << i;
  }
  EXPECT_EQ(res.n_limited, ngb.size());
  EXPECT_TRUE(res.wake.empty());  // everyone was active
  std::reverse(active.begin(), active.end());
  limit_timesteps(s, f, active, std::span<double>(dt_rev));
  EXPECT_EQ(dt, dt_rev);
}

TEST(SphTimestep, InactiveNeighboursWithLongStepsAreWoken) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 8, 1.0, 1.0);
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 1.0);
  const GasState g = bind_gas(s);
  BruteForceFinder f(s.pos(), s.n_gas(), s.get<double>(field::hsml), 1.0);
  const std::size_t hot = 77;
  std::vector<double> dt(g.n, 1.0);
  dt[hot] = 1.0 / 16.0;
  // One neighbour already sits within a factor 4: it must not be woken.
  std::size_t close = g.n;
  std::set<std::size_t> expect;
  f.for_each_pair_candidate(g.pos[hot], g.hsml[hot], [&](std::size_t j, const Vec3&, double) {
    if (j == hot) return;
    if (close == g.n) {
      close = j;
      dt[j] = 4.0 / 16.0;
    } else expect.insert(j);
  });
  const std::vector<std::size_t> active{hot};
  const auto res = limit_timesteps(s, f, active, std::span<double>(dt));
  EXPECT_EQ(std::set<std::size_t>(res.wake.begin(), res.wake.end()), expect);
  EXPECT_TRUE(std::is_sorted(res.wake.begin(), res.wake.end()));
  EXPECT_EQ(res.min_neighbour_dt[0], 4.0 / 16.0);
  EXPECT_EQ(dt[hot], 1.0 / 16.0);  // 1/16 <= 4 * 1/4: not capped
}

// A pair that decoupling excludes exchanges no force: the super-hot
// particle's short step neither caps nor wakes its cold neighbours, while
// the coupled neighbours of the same configuration are capped.
TEST(SphTimestep, DecoupledNeighboursAreNeitherLimitedNorWoken) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 8, 1.0, 1.0);
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 1.0);
  const std::size_t hot = 100;
  auto& a = s.get<double>(field::entropy);
  a[hot] *= 1e4;  // > alpha = 50 times every neighbour's entropy; all at rest: no shock
  const GasState g = bind_gas(s);
  const EntropyDecoupling dec(g, 50.0);
  BruteForceFinder f(s.pos(), s.n_gas(), s.get<double>(field::hsml), 1.0);
  std::vector<double> dt(g.n, 1.0);
  dt[hot] = 1.0 / 64.0;
  const auto active = all_gas(s);
  const auto res = limit_timesteps(s, f, active, std::span<double>(dt), 4.0, dec);
  for (std::size_t i = 0; i < g.n; ++i) EXPECT_EQ(dt[i], i == hot ? 1.0 / 64.0 : 1.0) << i;
  EXPECT_EQ(res.n_limited, 0u);
  // inactive cold neighbours with long steps: not woken either
  const std::vector<std::size_t> only_hot{hot};
  std::vector<double> dt2(g.n, 1.0);
  dt2[hot] = 1.0 / 64.0;
  EXPECT_TRUE(limit_timesteps(s, f, only_hot, std::span<double>(dt2), 4.0, dec).wake.empty());
  // the same step without decoupling caps its neighbours
  std::vector<double> dt3(g.n, 1.0);
  dt3[hot] = 1.0 / 64.0;
  EXPECT_GT(limit_timesteps(s, f, active, std::span<double>(dt3)).n_limited, 20u);
}
