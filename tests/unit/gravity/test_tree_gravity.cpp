#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "hernquist_positions.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/gravity/gravity.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using namespace mpsph::gravity;

namespace {

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

struct Halo {
  std::vector<Vec3> pos;
  std::vector<double> mass, hsoft;
  std::vector<std::size_t> all, sample;
  tree::Tree tree;
  std::vector<Vec3> direct;  // reference at `sample`
};

// Hernquist halo, M = 1, a = 1, G = 1, eps = 0.01 a.
Halo make_halo(std::size_t n, bool quad, std::size_t n_sample) {
  Halo h;
  h.pos = mpsph::testing::hernquist_positions(n, 1.0, 100.0, 42);
  h.mass.assign(n, 1.0 / static_cast<double>(n));
  h.hsoft.assign(n, spline_support(0.01));
  h.all.resize(n);
  std::iota(h.all.begin(), h.all.end(), 0);
  std::mt19937_64 rng(5);
  h.sample = h.all;
  std::shuffle(h.sample.begin(), h.sample.end(), rng);
  h.sample.resize(std::min(n, n_sample));
  h.tree.build(tree::TreeInput{h.pos, h.mass, h.hsoft, 0, {}}, {8, 0.0, quad});
  h.direct.assign(n, Vec3{});
  direct_gravity(h.pos, h.mass, h.hsoft, h.sample, 1.0, h.direct);
  return h;
}

std::vector<double> errors(const Halo& h, const std::vector<Vec3>& acc) {
  std::vector<double> e;
  for (std::size_t i : h.sample) {
    const Vec3 d{acc[i][0] - h.direct[i][0], acc[i][1] - h.direct[i][1], acc[i][2] - h.direct[i][2]};
    e.push_back(norm(d) / norm(h.direct[i]));
  }
  std::sort(e.begin(), e.end());
  return e;
}
double quantile(const std::vector<double>& e, double q) { return e[static_cast<std::size_t>(q * (e.size() - 1))]; }

// |a| of a geometric (theta = 0.5) pass over every particle: GADGET's a_old at start-up.
std::vector<double> start_up_a_old(const Halo& h) {
  const std::size_t n = h.pos.size();
  std::vector<Vec3> acc(n);
  GravityParams p;
  p.opening = Opening::Geometric;
  p.theta = 0.5;
  tree_gravity(h.tree, h.pos, h.hsoft, h.all, {}, p, {acc, {}, {}});
  std::vector<double> aold(n);
  for (std::size_t i = 0; i < n; ++i) aold[i] = norm(acc[i]);
  return aold;
}

// GADGET's start-up: geometric pass, then the relative criterion with those |a|.
std::vector<Vec3> relative_force(const Halo& h, double alpha, bool quad, std::vector<std::uint32_t>* cost = nullptr) {
  const std::size_t n = h.pos.size();
  std::vector<Vec3> acc(n);
  const std::vector<double> aold = start_up_a_old(h);
  GravityParams p;
  p.opening = Opening::Relative;
  p.alpha = alpha;
  p.quadrupole = quad;
  std::vector<std::uint32_t> c(n);
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, aold, p, {acc, {}, c});
  if (cost) *cost = c;
  return acc;
}

}  // namespace

TEST(TreeGravity, PairForcesAreEqualAndOppositeAndMatchDirect) {
  std::vector<Vec3> pos{{0.1, 0.2, 0.3}, {0.15, 0.18, 0.33}};
  std::vector<double> m{2.0, 0.5}, hs{0.02, 0.05};
  std::vector<std::size_t> act{0, 1};
  tree::Tree t;
  t.build({pos, m, hs, 0, {}});
  for (auto op : {Opening::Geometric, Opening::Relative}) {
    std::vector<Vec3> acc(2), ref(2);
    std::vector<double> pot(2), refpot(2), aold{1.0, 1.0};
    GravityParams p;
    p.G = 43007.1;
    p.opening = op;
    tree_gravity(t, pos, hs, act, aold, p, {acc, pot, {}});
    direct_gravity(pos, m, hs, act, p.G, ref, refpot);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m[0] * acc[0][a], -m[1] * acc[1][a], 1e-12 * m[0] * norm(acc[0]));
      EXPECT_NEAR(acc[0][a], ref[0][a], 1e-12 * norm(ref[0]));
    }
    EXPECT_NEAR(pot[0], refpot[0], 1e-12 * std::abs(refpot[0]));
    // Pair softening is the larger one: r = 0.0616 > 0.05, so Newtonian.
    const double r = std::sqrt(0.05 * 0.05 + 0.02 * 0.02 + 0.03 * 0.03);
    EXPECT_NEAR(norm(acc[0]), p.G * m[1] / (r * r), 1e-10 * norm(acc[0]));
  }
}

TEST(TreeGravity, DirectSumPotentialExcludesSelfAndMatchesPairSum) {
  std::vector<Vec3> pos{{0, 0, 0}, {0.01, 0, 0}, {1, 1, 0}};
  std::vector<double> m{1, 2, 3}, hs{0.1, 0.1, 0.1};
  std::vector<std::size_t> act{0};
  std::vector<Vec3> acc(3);
  std::vector<double> pot(3);
  direct_gravity(pos, m, hs, act, 1.0, acc, pot);
  EXPECT_NEAR(pot[0], 2 * spline_potential(1e-4, 0.1) + 3 * spline_potential(2.0, 0.1), 1e-12);
}

// physics.md §3.2 accuracy target, quick version: N = 2e4, all particles
// walked, 2000 random targets against direct summation.
// The acceptance case of issue 3: N = 1e5, 2000 random targets against
// direct summation over all 1e5 sources (cheap: 2e8 pairs).
TEST(TreeGravity, Hernquist1e5MeetsOnePercentAt99thAtDefaultTolerance) {
  const Halo h = make_halo(100000, false, 2000);
  const auto e = errors(h, relative_force(h, 0.005, false));
  std::printf("Hernquist N=1e5, ErrTolForceAcc 0.005: median %.3e, 90%% %.3e, 99%% %.3e, max %.3e\n",
              quantile(e, 0.5), quantile(e, 0.9), quantile(e, 0.99), quantile(e, 1.0));
  EXPECT_LT(quantile(e, 0.99), 0.01);
}

TEST(TreeGravity, HernquistRelativeCriterionMeetsOnePercentAt99th) {
  const Halo h = make_halo(20000, false, 2000);
  std::vector<std::uint32_t> cost;
  const auto acc = relative_force(h, 0.005, false, &cost);
  const auto e = errors(h, acc);
  EXPECT_LT(quantile(e, 0.99), 0.01) << "median " << quantile(e, 0.5);
  double mean_cost = 0;
  for (std::size_t i : h.sample) mean_cost += cost[i];
  mean_cost /= static_cast<double>(h.sample.size());
  // A tree walk, not a disguised direct sum.
  EXPECT_LT(mean_cost, 0.2 * 20000);
  EXPECT_GT(mean_cost, 10);
}

TEST(TreeGravity, ErrorFallsAsOpeningTightens) {
  const Halo h = make_halo(20000, true, 1000);
  double prev = 1e9;
  for (double alpha : {0.05, 0.01, 0.002, 0.0005}) {
    const double med = quantile(errors(h, relative_force(h, alpha, false)), 0.5);
    EXPECT_LT(med, prev) << "alpha " << alpha;
    prev = med;
  }
  prev = 1e9;
  for (double theta : {1.0, 0.7, 0.5, 0.3}) {
    std::vector<Vec3> acc(h.pos.size());
    GravityParams p;
    p.opening = Opening::Geometric;
    p.theta = theta;
    tree_gravity(h.tree, h.pos, h.hsoft, h.sample, {}, p, {acc, {}, {}});
    const double med = quantile(errors(h, acc), 0.5);
    EXPECT_LT(med, prev) << "theta " << theta;
    prev = med;
  }
}

TEST(TreeGravity, QuadrupoleMomentsReduceTheErrorAtFixedTheta) {
  const Halo h = make_halo(20000, true, 1000);
  std::vector<Vec3> mono(h.pos.size()), quad(h.pos.size());
  GravityParams p;
  p.opening = Opening::Geometric;
  p.theta = 0.7;
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, {}, p, {mono, {}, {}});
  p.quadrupole = true;
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, {}, p, {quad, {}, {}});
  const double em = quantile(errors(h, mono), 0.5), eq = quantile(errors(h, quad), 0.5);
  EXPECT_LT(eq, 0.5 * em) << "monopole " << em << " quadrupole " << eq;
}

TEST(TreeGravity, PotentialMatchesDirectSum) {
  const Halo h = make_halo(5000, false, 300);
  std::vector<Vec3> acc(h.pos.size()), ref(h.pos.size());
  std::vector<double> pot(h.pos.size()), refpot(h.pos.size());
  GravityParams p;
  p.opening = Opening::Geometric;
  p.theta = 0.4;
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, {}, p, {acc, pot, {}});
  direct_gravity(h.pos, h.mass, h.hsoft, h.sample, 1.0, ref, refpot);
  for (std::size_t i : h.sample) EXPECT_NEAR(pot[i], refpot[i], 3e-3 * std::abs(refpot[i]));
}

TEST(TreeGravity, MixedSofteningsMatchDirectSumClosely) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t n = 3000;
  std::vector<Vec3> pos(n);
  std::vector<double> m(n), hs(n);
  std::vector<std::size_t> act(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = {u(rng), u(rng), u(rng)};
    m[i] = 1.0 / n;
    hs[i] = i % 2 ? 0.05 : 0.2;  // kernels overlap many neighbours
    act[i] = i;
  }
  tree::Tree t;
  t.build({pos, m, hs, 0, {}});
  std::vector<Vec3> acc(n), ref(n);
  GravityParams p;
  p.opening = Opening::Geometric;
  p.theta = 0.3;
  tree_gravity(t, pos, hs, act, {}, p, {acc, {}, {}});
  direct_gravity(pos, m, hs, act, 1.0, ref);
  std::vector<double> e;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d{acc[i][0] - ref[i][0], acc[i][1] - ref[i][1], acc[i][2] - ref[i][2]};
    e.push_back(norm(d) / norm(ref[i]));
  }
  std::sort(e.begin(), e.end());
  EXPECT_LT(e[n / 2], 2e-3);
}

// Grouped walks (docs/gravity.md): the criterion is applied to the group
// node's box, so every group size must keep the accuracy target whether all
// particles or a sparse few are active.
TEST(TreeGravity, EveryGroupSizeMeetsOnePercentAt99thAllActiveAndSparse) {
  const Halo h = make_halo(20000, false, 2000);
  const std::size_t n = h.pos.size();
  const std::vector<double> aold = start_up_a_old(h);
  GravityParams p;
  p.alpha = 0.005;
  for (std::uint32_t g : {1u, 16u, 128u, 2000u}) {
    p.group_size = g;
    for (const auto* targets : {&h.all, &h.sample}) {
      std::vector<Vec3> a(n);
      tree_gravity(h.tree, h.pos, h.hsoft, *targets, aold, p, {a, {}, {}});
      const auto e = errors(h, a);
      EXPECT_LT(quantile(e, 0.99), 0.01) << "group " << g << (targets == &h.all ? ", all active" : ", sparse");
      EXPECT_LT(quantile(e, 0.5), 0.003) << "group " << g;
    }
  }
}

// What a particle feels is fixed by its group node, not by which other
// particles are active: bit-identical forces with every particle active and
// with a random tenth (the property that keeps 1- and 2-rank runs identical).
TEST(TreeGravity, ForceDoesNotDependOnWhichOthersAreActive) {
  const Halo h = make_halo(20000, false, 2000);
  const std::size_t n = h.pos.size();
  std::vector<double> aold(n);
  for (std::size_t i = 0; i < n; ++i) aold[i] = 1.0 / (1.0 + norm(h.pos[i]));
  for (bool quad : {false, true}) {
    tree::Tree t;
    t.build({h.pos, h.mass, h.hsoft, 0, {}}, {16, 0.0, quad});
    GravityParams p;
    p.quadrupole = quad;
    std::vector<Vec3> all(n), some(n);
    std::vector<double> pot_all(n), pot_some(n);
    tree_gravity(t, h.pos, h.hsoft, h.all, aold, p, {all, pot_all, {}});
    std::vector<std::size_t> tenth(h.all.begin(), h.all.end());
    std::mt19937_64 rng(3);
    std::shuffle(tenth.begin(), tenth.end(), rng);
    tenth.resize(n / 10);
    tree_gravity(t, h.pos, h.hsoft, tenth, aold, p, {some, pot_some, {}});
    std::size_t differ = 0;
    for (std::size_t i : tenth) differ += all[i] != some[i] || pot_all[i] != pot_some[i];
    EXPECT_EQ(differ, 0u) << (quad ? "quadrupole" : "monopole");
  }
}

// A particle without a previous force (a_old = 0) takes its group's
// criterion; a group without any a_old uses the geometric one.
TEST(TreeGravity, MissingOldAccelerationsUseTheGroupsOrTheGeometricCriterion) {
  const Halo h = make_halo(20000, false, 2000);
  const std::size_t n = h.pos.size();
  const std::vector<double> aold = start_up_a_old(h);
  GravityParams p;
  std::vector<double> holes = aold;
  for (std::size_t k = 0; k < h.sample.size(); k += 2) holes[h.sample[k]] = 0.0;
  p.opening = Opening::Relative;
  std::vector<Vec3> a(n), b(n), c(n);
  std::vector<std::uint32_t> cost_a(n), cost_c(n);
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, aold, p, {a, {}, cost_a});
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, holes, p, {b, {}, {}});
  EXPECT_LT(quantile(errors(h, b), 0.99), 0.01);
  std::vector<double> none(n, 0.0);
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, none, p, {c, {}, cost_c});
  std::vector<Vec3> geo(n);
  p.opening = Opening::Geometric;
  tree_gravity(h.tree, h.pos, h.hsoft, h.sample, {}, p, {geo, {}, {}});
  for (std::size_t i : h.sample) EXPECT_EQ(c[i], geo[i]);
  double ca = 0, cc = 0;
  for (std::size_t i : h.sample) ca += cost_a[i], cc += cost_c[i];
  EXPECT_GT(cc, 1.5 * ca) << "the geometric fallback opens more than the relative criterion";
}

// Groups are shared between threads; each writes only its members, so the
// forces are bit-identical on 1, 2 and 4 threads.
TEST(TreeGravity, ForcesAreBitIdenticalOnOneTwoAndFourThreads) {
  const Halo h = make_halo(20000, true, 2000);
  const std::size_t n = h.pos.size();
  std::vector<double> aold(n);
  for (std::size_t i = 0; i < n; ++i) aold[i] = 1.0 / (1.0 + norm(h.pos[i]));
  GravityParams p;
  p.quadrupole = true;
  std::vector<Vec3> ref(n);
  std::vector<double> ref_pot(n);
  std::vector<std::uint32_t> ref_cost(n);
  omp_set_num_threads(1);
  tree_gravity(h.tree, h.pos, h.hsoft, h.all, aold, p, {ref, ref_pot, ref_cost});
  for (int threads : {2, 4}) {
    omp_set_num_threads(threads);
    std::vector<Vec3> acc(n);
    std::vector<double> pot(n);
    std::vector<std::uint32_t> cost(n);
    tree_gravity(h.tree, h.pos, h.hsoft, h.all, aold, p, {acc, pot, cost});
    EXPECT_EQ(acc, ref) << threads << " threads";
    EXPECT_EQ(pot, ref_pot) << threads << " threads";
    EXPECT_EQ(cost, ref_cost) << threads << " threads";
  }
  omp_set_num_threads(1);
}

TEST(TreeGravity, BadInputIsAnError) {
  std::vector<Vec3> pos{{0, 0, 0}, {1, 0, 0}};
  std::vector<double> m{1, 1}, hs{0.1, 0.1};
  std::vector<std::size_t> act{0, 1};
  std::vector<Vec3> acc(2);
  tree::Tree t;
  t.build({pos, m, hs, 0, {}});
  GravityParams p;
  p.opening = Opening::Relative;
  EXPECT_THROW(tree_gravity(t, pos, hs, act, {}, p, {acc, {}, {}}), Error);  // no a_old
  std::vector<double> bad_hs{0.1, 0.0};
  EXPECT_THROW(tree_gravity(t, pos, bad_hs, act, std::vector<double>{1, 1}, p, {acc, {}, {}}), Error);
  EXPECT_THROW(direct_gravity(pos, m, bad_hs, act, 1.0, acc), Error);
  std::vector<Vec3> nanpos{{0, 0, 0}, {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  EXPECT_THROW(direct_gravity(nanpos, m, hs, act, 1.0, acc), Error);
  std::vector<std::size_t> out_of_range{5};
  p.opening = Opening::Geometric;
  EXPECT_THROW(tree_gravity(t, pos, hs, out_of_range, {}, p, {acc, {}, {}}), Error);
  p.quadrupole = true;
  EXPECT_THROW(tree_gravity(t, pos, hs, act, {}, p, {acc, {}, {}}), Error);  // tree without quadrupoles
  tree::Tree search_only;
  search_only.build({pos, {}, {}, 2, {}});
  p.quadrupole = false;
  EXPECT_THROW(tree_gravity(search_only, pos, hs, act, {}, p, {acc, {}, {}}), Error);
}
