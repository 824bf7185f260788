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

// Issue 19 item 3: the limiter reads its neighbours from the force loop's
// pairs instead of searching; the pairs that exchange forces are exactly
// its neighbours, so the result is the same, with decoupling as without,
// and lists made for other targets or invalidated are not used.
TEST(SphTimestep, LimiterOnTheForceLoopsPairsEqualsItsOwnSearch) {
  for (const bool decoupled : {false, true}) {
    ParticleStore s;
    sph::testing::fill_random(s, 1500, 1.0, 1.0, 0.2, 31);
    Params p;
    sph::testing::run_all_active(s, p, 1.0, 1.0);
    auto& a = s.get<double>(field::entropy);
    for (std::size_t i = 0; i < s.n_gas(); i += 7) a[i] *= 1e3;  // hot particles that decoupling separates
    update_thermodynamics(s, p, all_gas(s));
    const GasState g = bind_gas(s);
    const EntropyDecoupling dec(g, 50.0);
    BruteForceFinder f(s.pos(), s.n_gas(), s.get<double>(field::hsml), 1.0);
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < g.n; i += 2) active.push_back(i);
    std::vector<double> dt_force(g.n, 0.0);
    PairLists lists;
    if (decoupled) compute_forces(s, f, p, active, dt_force, dec, &lists);
    else compute_forces(s, f, p, active, dt_force, NoExclusion{}, &lists);
    ASSERT_TRUE(lists.serve(active));
    std::vector<double> dt0(g.n);
    for (std::size_t i = 0; i < g.n; ++i) dt0[i] = 0.001 * double(1 << (i % 6));
    const auto limit = [&](const PairLists* l, std::vector<double>& dt) {
      dt = dt0;
      return decoupled ? limit_timesteps(s, f, active, std::span<double>(dt), 4.0, dec, l)
                       : limit_timesteps(s, f, active, std::span<double>(dt), 4.0, NoExclusion{}, l);
    };
    std::vector<double> dt_search, dt_lists;
    const LimiterResult searched = limit(nullptr, dt_search);
    const LimiterResult listed = limit(&lists, dt_lists);
    const std::string what = decoupled ? "decoupled" : "standard";
    EXPECT_GT(searched.n_limited, 0u) << what;
    EXPECT_FALSE(searched.wake.empty()) << what;
    EXPECT_EQ(dt_lists, dt_search) << what;
    EXPECT_EQ(listed.min_neighbour_dt, searched.min_neighbour_dt) << what;
    EXPECT_EQ(listed.wake, searched.wake) << what;
    EXPECT_EQ(listed.wake_dt, searched.wake_dt) << what;
    // Lists that do not serve the targets are ignored: an empty list for
    // every target would otherwise limit nobody.
    PairLists empty;
    empty.prepare(active);
    std::vector<double> dt_empty;
    EXPECT_EQ(limit(&empty, dt_empty).n_limited, 0u) << "the lists are used when they serve";
    empty.invalidate();
    EXPECT_EQ(limit(&empty, dt_empty).n_limited, searched.n_limited) << "invalidated lists are not used";
    std::vector<std::size_t> others(active.begin() + 1, active.end());
    EXPECT_FALSE(lists.serve(others));
  }
}

// Issue 19 item 3: in a run the limiter reads each gas particle's step from
// its time bin and keeps its per-particle flags between calls, so a call
// costs O(active + woken). The result equals the per-particle-array form,
// the flags are all clear again after each call (else the next call would
// see stale active or woken particles), and a change of the gas count
// resizes them.
TEST(SphTimestep, LimiterFromTimeBinsWithKeptScratchEqualsPerParticleSteps) {
  ParticleStore s;
  sph::testing::fill_random(s, 1200, 1.0, 1.0, 0.2, 17);
  Params p;
  sph::testing::run_all_active(s, p, 1.0, 1.0);
  const GasState g = bind_gas(s);
  BruteForceFinder f(s.pos(), s.n_gas(), s.get<double>(field::hsml), 1.0);
  StepLengths::BinTable length_of_bin{};
  for (int b = 0; b <= 8; ++b) length_of_bin[b] = 1e-3 * double(1 << b);
  std::vector<std::uint8_t> bins(g.n);
  for (std::size_t i = 0; i < g.n; ++i) bins[i] = std::uint8_t((i * 7) % 9);
  std::vector<double> per_particle(g.n);
  for (std::size_t i = 0; i < g.n; ++i) per_particle[i] = length_of_bin[bins[i]];
  LimiterScratch kept;
  for (int call = 0; call < 3; ++call) {
    std::vector<std::size_t> active;
    for (std::size_t i = std::size_t(call); i < g.n; i += 3 + std::size_t(call)) active.push_back(i);
    std::vector<double> dt = per_particle;
    const LimiterResult ref = limit_timesteps(s, f, active, std::span<double>(dt));
    const LimiterResult res = limit_timesteps(s, f, active, StepLengths(bins, length_of_bin), 4.0, NoExclusion{},
                                              nullptr, &kept);
    ASSERT_GT(ref.n_limited, 0u) << call;
    ASSERT_FALSE(ref.wake.empty()) << call;
    for (std::size_t k = 0; k < active.size(); ++k) EXPECT_EQ(res.dt[k], dt[active[k]]) << call << " " << k;
    EXPECT_EQ(res.n_limited, ref.n_limited) << call;
    EXPECT_EQ(res.min_neighbour_dt, ref.min_neighbour_dt) << call;
    EXPECT_EQ(res.wake, ref.wake) << call;
    EXPECT_EQ(res.wake_dt, ref.wake_dt) << call;
    EXPECT_TRUE(std::all_of(kept.is_active.begin(), kept.is_active.end(), [](auto v) { return v == 0; })) << call;
    EXPECT_TRUE(std::all_of(kept.woken.begin(), kept.woken.end(), [](double v) { return v == 0.0; })) << call;
  }
  EXPECT_EQ(kept.is_active.size(), g.n);
  // Fewer gas particles (stars formed): the scratch follows the count.
  ParticleStore fewer;
  sph::testing::fill_random(fewer, 900, 1.0, 1.0, 0.2, 18);
  sph::testing::run_all_active(fewer, p, 1.0, 1.0);
  BruteForceFinder f2(fewer.pos(), fewer.n_gas(), fewer.get<double>(field::hsml), 1.0);
  const std::vector<double> one(fewer.n_gas(), 1e-3);
  const std::vector<std::size_t> first{0};
  limit_timesteps(fewer, f2, first, StepLengths(one), 4.0, NoExclusion{}, nullptr, &kept);
  EXPECT_EQ(kept.is_active.size(), fewer.n_gas());
}
