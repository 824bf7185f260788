// The SPH loops give bit-identical results on 1, 2 and 4 threads (issue 19
// item 2): each target writes only its own fields, counts are exact and
// floating-point sums over targets are formed in target order.
#include <gtest/gtest.h>

#include <omp.h>

#include <numeric>
#include <random>
#include <vector>

#include "mpsph/sph/sph.hpp"
#include "mpsph/tree/tree.hpp"
#include "scenes.hpp"

using namespace mpsph;
using namespace mpsph::sph;

namespace {

struct Outcome {
  std::vector<double> rho, h, f, div, curl, dadt, vsig, dt;
  std::vector<Vec3> acc;
  DensityReport density;
  ForceReport forces;
  LimiterResult limiter;
};

// 4000 gas particles, clumpy (half in a dense ball) so that the h differ and
// the groups vary in size, ordered along the curve as the simulation keeps
// them; `stride` picks the active set.
Outcome run(int threads, std::size_t stride) {
  omp_set_num_threads(threads);
  ParticleStore s;
  sph::testing::fill_random(s, 4000, 1.0, 1.0, 0.25, 77);
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.n_gas(); i += 2)
    for (auto& x : s.pos()[i]) x = 0.5 + 0.1 * (x - 0.5);
  for (std::size_t i = 0; i < s.n_gas(); ++i) s.vel()[i] = {u(rng), u(rng), u(rng)};
  {
    tree::Tree t;
    t.build({s.pos(), {}, {}, s.n_gas(), {}});
    std::vector<std::size_t> order(t.order().begin(), t.order().end());
    s.permute(order);
  }
  Params p;
  GasState g = bind_gas(s);
  for (std::size_t i = 0; i < g.n; ++i) g.u[i] = 1.0 + 0.5 * u(rng);
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < g.n; i += stride) active.push_back(i);
  auto& hs = s.get<double>(field::hsml);
  tree::Tree t;
  t.build({s.pos(), {}, {}, s.n_gas(), hs});
  Outcome o;
  // Two density calls: the first starts from no h (the guess), the second
  // from the converged ones, as in a run.
  compute_density(s, t, p, all_gas(s));
  t.update_hmax(hs);
  entropy_from_internal_energy(s, p, all_gas(s));
  for (std::size_t i = 0; i < g.n; ++i) s.vel()[i][0] *= 1.01;
  o.density = compute_density(s, t, p, active);
  t.update_hmax(hs);
  std::vector<double> dt(g.n);
  for (std::size_t i = 0; i < g.n; ++i) dt[i] = 0.001 * double(1 << (i % 5));
  o.forces = compute_forces(s, t, p, active, dt);
  o.limiter = limit_timesteps(s, t, active, std::span<double>(dt));
  o.rho = s.get<double>(field::density);
  o.h = hs;
  o.f = s.get<double>(field::grad_h);
  o.div = s.get<double>(field::div_v);
  o.curl = s.get<double>(field::curl_v);
  o.dadt = s.get<double>(field::entropy_rate);
  o.vsig = s.get<double>(field::max_vsig);
  o.acc = s.get<Vec3>(field::hydro_acc);
  o.dt = dt;
  return o;
}

}  // namespace

TEST(SphThreads, DensityForcesAndLimiterAreBitIdenticalOnOneTwoAndFourThreads) {
  for (std::size_t stride : {1u, 3u}) {
    const Outcome one = run(1, stride);
    EXPECT_GT(one.limiter.n_limited, 0u) << "the scene must exercise the limiter";
    if (stride > 1) {
      EXPECT_FALSE(one.limiter.wake.empty()) << "the scene must exercise the wake-ups";
    }
    for (int threads : {2, 4}) {
      const Outcome o = run(threads, stride);
      EXPECT_EQ(omp_get_max_threads(), threads);
      const std::string at = "threads " + std::to_string(threads) + ", stride " + std::to_string(stride);
      EXPECT_EQ(o.rho, one.rho) << at;
      EXPECT_EQ(o.h, one.h) << at;
      EXPECT_EQ(o.f, one.f) << at;
      EXPECT_EQ(o.div, one.div) << at;
      EXPECT_EQ(o.curl, one.curl) << at;
      EXPECT_EQ(o.dadt, one.dadt) << at;
      EXPECT_EQ(o.vsig, one.vsig) << at;
      EXPECT_EQ(o.acc, one.acc) << at;
      EXPECT_EQ(o.dt, one.dt) << at;
      EXPECT_EQ(o.density.total_passes, one.density.total_passes) << at;
      EXPECT_EQ(o.density.max_passes, one.density.max_passes) << at;
      EXPECT_EQ(o.density.n_bisected, one.density.n_bisected) << at;
      EXPECT_EQ(o.forces.n_pairs, one.forces.n_pairs) << at;
      EXPECT_EQ(o.forces.n_limited, one.forces.n_limited) << at;
      EXPECT_EQ(o.limiter.min_neighbour_dt, one.limiter.min_neighbour_dt) << at;
      EXPECT_EQ(o.limiter.wake, one.limiter.wake) << at;
      EXPECT_EQ(o.limiter.wake_dt, one.limiter.wake_dt) << at;
      EXPECT_EQ(o.limiter.n_limited, one.limiter.n_limited) << at;
    }
  }
  omp_set_num_threads(1);
}

// A failure inside a threaded loop is the serial loop's error: the one of
// the first failing target, as an mpsph::Error, not a crash.
TEST(SphThreads, AnErrorInsideAThreadedLoopReachesTheCaller) {
  std::string serial;  // the one-thread message
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ParticleStore s;
    sph::testing::fill_random(s, 2000, 1.0, 1.0, 0.0, 5);
    Params p;
    p.max_passes = 1;  // no particle can converge in one sweep from the guess
    tree::Tree t;
    t.build({s.pos(), {}, {}, s.n_gas(), {}});
    std::string message;
    try {
      compute_density(s, t, p, all_gas(s));
    } catch (const Error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("did not converge"), std::string::npos) << threads << " threads: " << message;
    if (threads == 1) serial = message;
    else EXPECT_EQ(message, serial);
  }
  omp_set_num_threads(1);
}
