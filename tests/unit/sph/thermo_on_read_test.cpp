// Pressure, sound speed, u and Balsara factor computed on first read after a
// drift (sph::ThermoOnRead, issue 19 item 3): the same values as computing
// them for every gas particle, for the loops on any thread count, while a
// step with few targets computes them for those targets' neighbourhoods only.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/sph/decoupling.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/tree/tree.hpp"
#include "scenes.hpp"

using namespace mpsph;
using namespace mpsph::sph;

namespace {

// 3000 gas particles at converged densities, with random velocities and u,
// a quarter of them 200 times hotter (so that the decoupling excludes
// pairs), ordered along the curve; the derived columns computed for all.
struct Scene {
  ParticleStore s;
  tree::Tree t;
  Params p;
  std::vector<double> dt;
  Scene() {
    sph::testing::fill_random(s, 3000, 1.0, 1.0, 0.2, 11);
    {
      tree::Tree order;
      order.build({s.pos(), {}, {}, s.n_gas(), {}});
      s.permute(std::vector<std::size_t>(order.order().begin(), order.order().end()));
    }
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const GasState g = bind_gas(s);
    for (std::size_t i = 0; i < g.n; ++i) {
      s.vel()[i] = {u(rng), u(rng), u(rng)};
      g.u[i] = (1.0 + 0.5 * u(rng)) * (i % 4 == 0 ? 200.0 : 1.0);
    }
    auto& hs = s.get<double>(field::hsml);
    t.build({s.pos(), {}, {}, s.n_gas(), hs});
    compute_density(s, t, p, all_gas(s));
    t.update_hmax(hs);
    entropy_from_internal_energy(s, p, all_gas(s));
    dt.resize(g.n);
    for (std::size_t i = 0; i < g.n; ++i) dt[i] = 0.001 * double(1 << (i % 5));
  }
  // The derived columns as a drift leaves them now: not computed.
  void forget_derived() {
    const GasState g = bind_gas(s);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < g.n; ++i) g.pressure[i] = g.sound[i] = g.u[i] = g.balsara[i] = nan;
  }
};

std::vector<double> column(const ParticleStore& s, const char* name) { return s.get<double>(name); }

}  // namespace

TEST(ThermoOnRead, FirstReadGivesTheValuesOfUpdateThermodynamicsAndStoresThem) {
  Scene sc;
  const std::vector<double> p = column(sc.s, field::pressure), c = column(sc.s, field::sound_speed),
                            u = column(sc.s, field::internal_energy), b = column(sc.s, field::balsara);
  sc.forget_derived();
  const ThermoOnRead read(sc.s, sc.p, 2);
  for (std::size_t j = 0; j < sc.s.n_gas(); j += 7) {
    const GasThermo t = read(j);
    EXPECT_EQ(t.pressure, p[j]);
    EXPECT_EQ(t.sound, c[j]);
    EXPECT_EQ(t.u, u[j]);
    EXPECT_EQ(t.balsara, b[j]);
    EXPECT_EQ(sc.s.get<double>(field::pressure)[j], p[j]) << "stored by the first read";
    EXPECT_EQ(sc.s.get<std::uint32_t>(field::thermo_epoch)[j], 2u);
  }
  EXPECT_TRUE(std::isnan(sc.s.get<double>(field::pressure)[1])) << "particles not read stay as they were";

  // Within an epoch the first read's values stay; the next epoch computes again.
  auto& a = sc.s.get<double>(field::entropy);
  a[0] *= 2.0;
  EXPECT_EQ(read(0).pressure, p[0]);
  EXPECT_EQ(ThermoOnRead(sc.s, sc.p, 3)(0).pressure, 2.0 * p[0]);

  // update_thermodynamics marks what it computed.
  a[7] *= 3.0;
  const ThermoOnRead read4(sc.s, sc.p, 4);
  const std::size_t seven[1] = {7};
  update_thermodynamics(sc.s, sc.p, seven, &read4);
  EXPECT_EQ(sc.s.get<std::uint32_t>(field::thermo_epoch)[7], 4u);
  a[7] /= 3.0;
  EXPECT_EQ(read4(7).pressure, sc.s.get<double>(field::pressure)[7]) << "no second computation this epoch";
}

TEST(ThermoOnRead, ReservedEpochsAndBadStatesAreErrors) {
  Scene sc;
  EXPECT_THROW(ThermoOnRead(sc.s, sc.p, 0), Error);
  EXPECT_THROW(ThermoOnRead(sc.s, sc.p, ThermoOnRead::kComputing), Error);
  sc.s.get<double>(field::density)[5] = 0.0;
  const ThermoOnRead read(sc.s, sc.p, 2);
  EXPECT_THROW(read(5), Error);
  // A failed computation gives the particle back (no thread waits for it).
  const std::uint32_t five[1] = {5};
  EXPECT_THROW(read.ensure(five, 1), Error);
  EXPECT_EQ(sc.s.get<std::uint32_t>(field::thermo_epoch)[5], 0u);
  const std::uint32_t some[3] = {1, 2, 9};
  read.ensure(some, 3);
  for (const std::uint32_t j : some) EXPECT_EQ(sc.s.get<std::uint32_t>(field::thermo_epoch)[j], 2u);
}

// The force loop and the decoupling read every derived value they use
// through ThermoOnRead (a value read from the forgotten columns would be NaN
// and spread into the results), get the accelerations of the columns
// computed for all gas on 1, 2 and 4 threads, and compute the values of the
// targets' neighbourhoods only.
TEST(ThermoOnRead, DecoupledForcesEqualThoseOfUpToDateColumnsOnAnyThreadCount) {
  const DecouplingParams dec{true, 50.0, ShockTest::Abs};
  for (std::size_t stride : {1u, 97u}) {
    Scene ref;
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < ref.s.n_gas(); i += stride) active.push_back(i);
    omp_set_num_threads(1);
    const ForceReport rr = compute_forces(ref.s, ref.t, ref.p, active, ref.dt, make_decoupling(ref.s, dec, 0.0));
    EXPECT_GT(rr.n_pairs, 0u);
    for (int threads : {1, 2, 4}) {
      omp_set_num_threads(threads);
      Scene sc;
      sc.forget_derived();
      const ThermoOnRead read(sc.s, sc.p, 9);
      for (const std::size_t i : active) read(i);  // (the simulation's targets come first)
      const ForceReport r =
          compute_forces(sc.s, sc.t, sc.p, active, sc.dt, make_decoupling(sc.s, dec, 0.0, &read), nullptr, &read);
      const std::string at = "stride " + std::to_string(stride) + ", threads " + std::to_string(threads);
      EXPECT_EQ(r.n_pairs, rr.n_pairs) << at;
      EXPECT_EQ(r.unbalanced_energy, rr.unbalanced_energy) << at;
      EXPECT_EQ(sc.s.get<Vec3>(field::hydro_acc), ref.s.get<Vec3>(field::hydro_acc)) << at;
      EXPECT_EQ(column(sc.s, field::entropy_rate), column(ref.s, field::entropy_rate)) << at;
      EXPECT_EQ(column(sc.s, field::max_vsig), column(ref.s, field::max_vsig)) << at;
      std::size_t computed = 0;
      for (const std::uint32_t e : sc.s.get<std::uint32_t>(field::thermo_epoch)) computed += e == 9u;
      if (stride == 1) {
        EXPECT_EQ(computed, sc.s.n_gas()) << at;
      } else {
        // The targets and the gas within max(H_i, H_j) of one of them.
        const GasState g = bind_gas(sc.s);
        std::vector<char> near(g.n, 0);
        for (const std::size_t i : active)
          for (std::size_t j = 0; j < g.n; ++j) {
            double r2 = 0.0;
            for (int k = 0; k < 3; ++k) r2 += (g.pos[i][k] - g.pos[j][k]) * (g.pos[i][k] - g.pos[j][k]);
            const double hm = std::max(g.hsml[i], g.hsml[j]);
            near[j] |= r2 < hm * hm;
          }
        std::size_t n_near = 0;
        for (std::size_t j = 0; j < g.n; ++j) {
          n_near += near[j];
          if (!near[j]) {
            EXPECT_NE(sc.s.get<std::uint32_t>(field::thermo_epoch)[j], 9u) << at << ", particle " << j;
          }
        }
        EXPECT_GT(computed, active.size()) << at;
        EXPECT_LE(computed, n_near) << at;
        EXPECT_LT(n_near, g.n / 2) << at << ": the scene's targets must leave most of the gas alone";
      }
    }
  }
  omp_set_num_threads(1);
}
