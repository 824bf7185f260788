// Tree::refit: the topology of an old build with drifted positions. The
// searches must stay exact, the node moments must be those of the particles
// now, and the gravity walk as accurate as on a fresh build.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "../gravity/hernquist_positions.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/gravity/gravity.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using namespace mpsph::tree;

namespace {

struct Cloud {
  std::vector<Vec3> pos;
  std::vector<double> mass, hsoft, h;
  std::size_t n_gas = 0;
};

// Clumpy cloud (half uniform, half a tight Gaussian clump), so the tree has
// cells from the box size down to ~1e-3 of it.
Cloud make_cloud(std::size_t n, std::size_t n_gas, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.5, 0.03);
  Cloud c;
  c.n_gas = n_gas;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x = i % 2 ? Vec3{u(rng), u(rng), u(rng)} : Vec3{g(rng), g(rng), g(rng)};
    for (auto& v : x) v = std::clamp(v, 0.0, std::nextafter(1.0, 0.0));
    c.pos.push_back(x);
    c.mass.push_back(0.5 + u(rng));
    c.hsoft.push_back(i % 3 ? 0.01 : 0.02);
  }
  for (std::size_t i = 0; i < n_gas; ++i) c.h.push_back(0.02 + 0.1 * u(rng));
  return c;
}

TreeInput input(const Cloud& c) { return TreeInput{c.pos, c.mass, c.hsoft, c.n_gas, c.h}; }

double wrapd(double d, double box) { return box > 0 ? d - box * std::round(d / box) : d; }

// Every particle moves by up to `dmax` per axis (periodic: wrapped back into
// the box like Simulation::drift_to), and every h changes by up to x2.
void drift(Cloud& c, double dmax, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& x : c.pos)
    for (auto& v : x) {
      v += dmax * u(rng);
      if (box > 0) v -= box * std::floor(v / box);
    }
  for (auto& h : c.h) h *= std::pow(2.0, u(rng));
}

// Smallest side of a leaf with more than one particle: the scale of the drift.
double smallest_leaf(const Tree& t) {
  double s = std::numeric_limits<double>::infinity();
  for (const Node& nd : t.nodes())
    if (nd.leaf && nd.count > 1) s = std::min(s, nd.side);
  return s;
}

void expect_searches_exact(const Tree& t, const Cloud& c, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    // Targets at particles (dense regions) and anywhere in the box.
    const Vec3 x = trial % 2 ? c.pos[static_cast<std::size_t>(trial) * 7 % c.pos.size()] : Vec3{u(rng), u(rng), u(rng)};
    const double r = trial % 3 ? 0.005 + 0.03 * u(rng) : 0.02 + 0.15 * u(rng);
    std::vector<std::size_t> got, want, got_pair, want_pair;
    t.for_each_in_sphere(x, r, [&](std::size_t j, const Vec3& dx, double r2) {
      got.push_back(j);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(dx[a], wrapd(c.pos[j][a] - x[a], box), 1e-12);
      EXPECT_NEAR(r2, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2], 1e-14);
    });
    t.for_each_pair_candidate(x, r, [&](std::size_t j, const Vec3&, double) { got_pair.push_back(j); });
    for (std::size_t j = 0; j < c.n_gas; ++j) {
      double r2 = 0;
      for (int a = 0; a < 3; ++a) r2 += std::pow(wrapd(c.pos[j][a] - x[a], box), 2);
      if (r2 < r * r) want.push_back(j);
      const double m = std::max(r, c.h[j]);
      if (r2 < m * m) want_pair.push_back(j);
    }
    std::sort(got.begin(), got.end());
    std::sort(got_pair.begin(), got_pair.end());
    ASSERT_EQ(got, want) << "trial " << trial;
    ASSERT_EQ(got_pair, want_pair) << "trial " << trial;
  }
}

void check_refit_searches(double box) {
  Cloud c = make_cloud(6000, 3000, 21);
  Tree t;
  t.build(input(c), {8, box, false});
  // Displacements of several of the smallest cells, and, in a second pass,
  // of the order of the uniform half's cells.
  const double leaf = smallest_leaf(t);
  for (double dmax : {3.0 * leaf, 0.05}) {
    drift(c, dmax, box, 22);
    t.refit(c.pos, c.h);
    expect_searches_exact(t, c, box, 23);
  }
}

}  // namespace

TEST(TreeRefit, SearchesAfterDriftEqualBruteForce) { check_refit_searches(0.0); }

TEST(TreeRefit, PeriodicSearchesAfterDriftAcrossTheFacesEqualBruteForce) { check_refit_searches(1.0); }

// A particle that drifts through a face of the periodic box comes back at
// the other side; its node's gas box must use the image near the node, or
// it would span the box and never be pruned.
TEST(TreeRefit, PeriodicGasBoxesStayTightAcrossTheFaces) {
  Cloud c = make_cloud(4000, 4000, 24);
  Tree t;
  t.build(input(c), {8, 1.0, false});
  const std::vector<Node> built = t.nodes();
  const double dmax = 0.01;
  drift(c, dmax, 1.0, 25);
  t.refit(c.pos, c.h);
  int crossing = 0;
  for (std::size_t n = 0; n < built.size(); ++n) {
    const Node& nd = t.nodes()[n];
    if (!nd.leaf || nd.n_gas == 0) continue;
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(nd.gas_hi[a] - nd.gas_lo[a], built[n].side + 2 * dmax) << "leaf at " << nd.centre[a];
      crossing += nd.gas_lo[a] < 0.0 || nd.gas_hi[a] >= 1.0;
    }
  }
  EXPECT_GT(crossing, 0) << "no particle crossed a face: the test tests nothing";
}

TEST(TreeRefit, NodeMomentsAndExtentsEqualThoseOfTheirParticles) {
  Cloud c = make_cloud(3000, 1000, 26);
  Tree t;
  t.build(input(c), {4, 0.0, true});
  const std::vector<Node> built = t.nodes();
  drift(c, 3.0 * smallest_leaf(t), 0.0, 27);
  drift(c, 0.02, 0.0, 28);
  t.refit(c.pos, c.h);
  ASSERT_EQ(t.nodes().size(), built.size());
  for (std::size_t n = 0; n < t.nodes().size(); ++n) {
    const Node& nd = t.nodes()[n];
    // Topology and cell geometry kept.
    EXPECT_EQ(nd.first, built[n].first);
    EXPECT_EQ(nd.count, built[n].count);
    EXPECT_EQ(nd.next, built[n].next);
    EXPECT_EQ(nd.centre, built[n].centre);
    EXPECT_GE(nd.side, built[n].side);
    double m = 0, smax = 0, smin = 1e300, hmax = 0, reach = 0;
    Vec3 mx{0, 0, 0};
    std::uint32_t ng = 0;
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
      const std::size_t i = t.order()[k];
      EXPECT_EQ(t.sorted_pos()[k], c.pos[i]);
      m += c.mass[i];
      for (int a = 0; a < 3; ++a) {
        mx[a] += c.mass[i] * c.pos[i][a];
        reach = std::max(reach, std::abs(c.pos[i][a] - nd.centre[a]));
      }
      smax = std::max(smax, c.hsoft[i]);
      smin = std::min(smin, c.hsoft[i]);
      if (i < c.n_gas) {
        hmax = std::max(hmax, c.h[i]);
        ++ng;
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(c.pos[i][a], nd.gas_lo[a]);
          EXPECT_LE(c.pos[i][a], nd.gas_hi[a]);
        }
      }
    }
    EXPECT_NEAR(nd.mass, m, 1e-12 * m);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(nd.com[a], mx[a] / m, 1e-12);
    EXPECT_EQ(nd.hsoft_max, smax);
    EXPECT_EQ(nd.hsoft_min, smin);
    EXPECT_EQ(nd.hmax, hmax);
    EXPECT_EQ(nd.n_gas, ng);
    // The extent is the smallest cube around the cell centre holding every
    // particle, but never below the cell.
    EXPECT_DOUBLE_EQ(nd.side, std::max(built[n].side, 2.0 * reach));
    // Quadrupole about the new centre of mass.
    Quadrupole q{};
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
      const std::size_t i = t.order()[k];
      const double dx = c.pos[i][0] - nd.com[0], dy = c.pos[i][1] - nd.com[1], dz = c.pos[i][2] - nd.com[2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      q[0] += c.mass[i] * (3 * dx * dx - r2);
      q[1] += c.mass[i] * (3 * dy * dy - r2);
      q[2] += c.mass[i] * (3 * dz * dz - r2);
      q[3] += c.mass[i] * 3 * dx * dy;
      q[4] += c.mass[i] * 3 * dx * dz;
      q[5] += c.mass[i] * 3 * dy * dz;
    }
    for (int a = 0; a < 6; ++a) EXPECT_NEAR(t.quadrupoles()[n][a], q[a], 1e-10 * m) << "node " << n << " comp " << a;
  }
}

TEST(TreeRefit, RefitAtTheBuildPositionsChangesNothing) {
  const Cloud c = make_cloud(3000, 1500, 29);
  Tree t;
  t.build(input(c), {8, 0.0, true});
  const std::vector<Node> built = t.nodes();
  const auto quad = t.quadrupoles();
  t.refit(c.pos);
  for (std::size_t n = 0; n < built.size(); ++n) {
    const Node &a = t.nodes()[n], &b = built[n];
    EXPECT_EQ(a.com, b.com);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_EQ(a.hmax, b.hmax);  // h not given: kept
    EXPECT_EQ(a.gas_lo, b.gas_lo);
    EXPECT_EQ(a.gas_hi, b.gas_hi);
    EXPECT_NEAR(a.side, b.side, 1e-12 * b.side);
    EXPECT_EQ(t.quadrupoles()[n], quad[n]);
  }
}

TEST(TreeRefit, BadInputIsAnError) {
  Cloud c = make_cloud(100, 10, 30);
  Tree t;
  EXPECT_THROW(t.refit(c.pos), Error);  // never built
  t.build(input(c));
  EXPECT_THROW(t.refit(std::vector<Vec3>(c.pos.begin(), c.pos.end() - 1)), Error);
  EXPECT_THROW(t.refit(c.pos, std::vector<double>(3, 0.1)), Error);
  Cloud bad = c;
  bad.pos[17][2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(t.refit(bad.pos), Error);
  bad = c;
  bad.h[4] = -1.0;
  EXPECT_THROW(t.refit(bad.pos, bad.h), Error);
}

namespace {
double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

struct Accuracy {
  double p50, p99, cost;
};

// Relative force error at `sample` against direct summation, at
// ErrTolForceAcc alpha with |a_old| = |a_direct| (what the previous step
// would give), and the mean number of interactions per target.
Accuracy accuracy(const Tree& t, const std::vector<Vec3>& pos, const std::vector<double>& m,
                  const std::vector<double>& hs, const std::vector<std::size_t>& sample, double alpha, bool quad) {
  const std::size_t n = pos.size();
  std::vector<Vec3> ref(n), acc(n);
  gravity::direct_gravity(pos, m, hs, sample, 1.0, ref);
  std::vector<double> aold(n, 0.0);
  for (std::size_t i : sample) aold[i] = norm(ref[i]);
  gravity::GravityParams p;
  p.opening = gravity::Opening::Relative;
  p.alpha = alpha;
  p.quadrupole = quad;
  std::vector<std::uint32_t> cost(n);
  gravity::tree_gravity(t, pos, hs, sample, aold, p, {acc, {}, cost});
  std::vector<double> e;
  double c = 0;
  for (std::size_t i : sample) {
    e.push_back(norm({acc[i][0] - ref[i][0], acc[i][1] - ref[i][1], acc[i][2] - ref[i][2]}) / norm(ref[i]));
    c += cost[i];
  }
  std::sort(e.begin(), e.end());
  return {e[e.size() / 2], e[static_cast<std::size_t>(0.99 * static_cast<double>(e.size() - 1))],
          c / static_cast<double>(sample.size())};
}


// Hernquist halo (M = a = G = 1, eps = 0.01 a); every particle moves by up
// to `frac` of the half-mass radius (1 + sqrt 2) a in a random direction
// (an isotropic halo's particles do not move together), which mixes the
// central cells (sides ~0.01 a) over many cell sizes.
void expect_refit_as_accurate_as_build(double frac, bool assert_bound) {
  const std::size_t n = 20000;
  std::vector<Vec3> pos = mpsph::testing::hernquist_positions(n, 1.0, 100.0, 31);
  const std::vector<double> m(n, 1.0 / static_cast<double>(n)), hs(n, gravity::spline_support(0.01));
  for (bool quad : {false, true}) {
    Tree t;
    t.build(TreeInput{pos, m, hs, 0, {}}, {8, 0.0, quad});
    std::vector<Vec3> moved = pos;
    std::mt19937_64 rng(32);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double dmax = frac * (1.0 + std::sqrt(2.0));
    for (auto& x : moved) {
      const Vec3 d{g(rng), g(rng), g(rng)};
      const double s = dmax * std::cbrt(u(rng)) / norm(d);
      for (int a = 0; a < 3; ++a) x[a] += s * d[a];
    }
    t.refit(moved);
    Tree fresh;
    fresh.build(TreeInput{moved, m, hs, 0, {}}, {8, 0.0, quad});
    std::vector<std::size_t> sample(n);
    std::iota(sample.begin(), sample.end(), 0);
    std::shuffle(sample.begin(), sample.end(), rng);
    sample.resize(2000);
    const Accuracy r = accuracy(t, moved, m, hs, sample, 0.005, quad);
    const Accuracy f = accuracy(fresh, moved, m, hs, sample, 0.005, quad);
    std::printf("drift %.2f r_half, %s: refit median %.2e 99%% %.2e (%.0f interactions); fresh median %.2e 99%% %.2e (%.0f)\n",
                frac, quad ? "quadrupole" : "monopole", r.p50, r.p99, r.cost, f.p50, f.p99, f.cost);
    if (!assert_bound) continue;
    EXPECT_LT(f.p99, 0.01);
    EXPECT_LT(r.p99, 0.01);
    // A tree walk, not a disguised direct sum.
    EXPECT_LT(r.cost, 0.2 * static_cast<double>(n));
  }
}
}  // namespace

// The same 1% bound (99th percentile at ErrTolForceAcc 0.005) as a fresh
// build; without the refreshed extent (l = the old cell side) the 99th
// percentile is ~40% at 0.1 r_half.
TEST(TreeRefit, GravityAfterDriftIsAsAccurateAsAFreshBuild) { expect_refit_as_accurate_as_build(0.03, true); }

// Measured, not asserted: at 0.1 r_half of random drift the overlapping
// nodes raise the monopole 99th percentile to ~1.5% (docs/gravity.md); the
// rebuild every TreeDomainUpdateFrequency N force computations keeps runs
// far below such drifts.
TEST(TreeRefit, GravityAfterALargeDriftIsMeasured) { expect_refit_as_accurate_as_build(0.1, false); }
