#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using namespace mpsph::tree;

namespace {

struct Cloud {
  std::vector<Vec3> pos;
  std::vector<double> mass, hsoft, h;
  std::size_t n_gas = 0;
};

// Clumpy cloud: half uniform, half in a tight Gaussian clump, so the tree is deep.
Cloud make_cloud(std::size_t n, std::size_t n_gas, unsigned seed, double box = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box);
  std::normal_distribution<double> g(0.5 * box, 0.03 * box);
  Cloud c;
  c.n_gas = n_gas;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x = i % 2 ? Vec3{u(rng), u(rng), u(rng)} : Vec3{g(rng), g(rng), g(rng)};
    for (auto& v : x) v = std::clamp(v, 0.0, std::nextafter(box, 0.0));
    c.pos.push_back(x);
    c.mass.push_back(0.5 + std::uniform_real_distribution<double>(0, 1)(rng));
    c.hsoft.push_back(i % 3 ? 0.01 : 0.02);
  }
  for (std::size_t i = 0; i < n_gas; ++i) c.h.push_back(0.02 + 0.1 * std::uniform_real_distribution<double>(0, 1)(rng));
  return c;
}

TreeInput input(const Cloud& c) { return TreeInput{c.pos, c.mass, c.hsoft, c.n_gas, c.h}; }

double wrapd(double d, double box) {
  if (box > 0) d -= box * std::round(d / box);
  return d;
}

}  // namespace

TEST(Tree, EveryParticleInExactlyOneLeafAndRangesNest) {
  const Cloud c = make_cloud(5000, 2000, 1);
  for (int bucket : {1, 4, 8, 16}) {
    Tree t;
    t.build(input(c), {bucket, 0.0, false});
    const auto& nodes = t.nodes();
    std::vector<int> hits(c.pos.size(), 0);
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const Node& nd = nodes[n];
      ASSERT_GT(nd.count, 0u);
      ASSERT_GT(nd.next, n);
      if (nd.leaf) {
        ASSERT_EQ(nd.next, n + 1);
        for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) ++hits[t.order()[k]];
      } else {
        // Children tile the parent's range in order and lie inside its cell.
        std::uint32_t expect = nd.first;
        for (std::uint32_t ch = n + 1; ch < nd.next; ch = nodes[ch].next) {
          EXPECT_EQ(nodes[ch].first, expect);
          expect += nodes[ch].count;
          EXPECT_LT(nodes[ch].side, nd.side);
          for (int a = 0; a < 3; ++a)
            EXPECT_LE(std::abs(nodes[ch].centre[a] - nd.centre[a]), 0.5 * (nd.side - nodes[ch].side) * (1 + 1e-12));
        }
        EXPECT_EQ(expect, nd.first + nd.count);
      }
      // Every particle lies in its node's cell.
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k)
        for (int a = 0; a < 3; ++a) ASSERT_LE(std::abs(t.sorted_pos()[k][a] - nd.centre[a]), 0.5 * nd.side * (1 + 1e-12));
      if (nd.leaf && nd.count > static_cast<std::uint32_t>(bucket)) ADD_FAILURE() << "leaf over bucket size";
    }
    for (int h : hits) ASSERT_EQ(h, 1);
    EXPECT_EQ(nodes[0].count, c.pos.size());
    EXPECT_EQ(nodes[0].next, nodes.size());
  }
}

TEST(Tree, NodeMomentsEqualSumsOverTheirParticles) {
  const Cloud c = make_cloud(3000, 1000, 2);
  Tree t;
  t.build(input(c), {4, 0.0, true});
  for (std::size_t n = 0; n < t.nodes().size(); ++n) {
    const Node& nd = t.nodes()[n];
    double m = 0, smax = 0, smin = 1e300, hmax = 0;
    Vec3 mx{0, 0, 0};
    std::uint32_t ng = 0;
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
      const std::size_t i = t.order()[k];
      m += c.mass[i];
      for (int a = 0; a < 3; ++a) mx[a] += c.mass[i] * c.pos[i][a];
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
    // Quadrupole is traceless.
    const auto& q = t.quadrupoles()[n];
    EXPECT_NEAR(q[0] + q[1] + q[2], 0.0, 1e-10 * m);
  }
}

TEST(Tree, UpdateHmaxMatchesRebuild) {
  Cloud c = make_cloud(4000, 1500, 3);
  Tree t;
  t.build(input(c));
  for (auto& h : c.h) h *= 0.5 + (&h - c.h.data()) % 7 * 0.3;
  t.update_hmax(c.h);
  Tree fresh;
  fresh.build(input(c));
  ASSERT_EQ(t.nodes().size(), fresh.nodes().size());
  for (std::size_t n = 0; n < t.nodes().size(); ++n) EXPECT_EQ(t.nodes()[n].hmax, fresh.nodes()[n].hmax);
  EXPECT_THROW(t.update_hmax(std::vector<double>(3, 0.1)), Error);
}

namespace {
void check_searches(const Cloud& c, double box, unsigned seed) {
  Tree t;
  t.build(input(c), {8, box, false});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box > 0 ? box : 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 x = trial % 2 ? c.pos[trial] : Vec3{u(rng), u(rng), u(rng)};
    const double r = 0.02 + 0.15 * std::uniform_real_distribution<double>(0, 1)(rng);
    std::vector<std::size_t> got, want, got_pair, want_pair;
    t.for_each_in_sphere(x, r, [&](std::size_t j, const Vec3& dx, double r2) {
      got.push_back(j);
      double s = 0;
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(dx[a], wrapd(c.pos[j][a] - x[a], box), 1e-12);
        s += dx[a] * dx[a];
      }
      EXPECT_NEAR(r2, s, 1e-14);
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
}  // namespace

TEST(TreeSearch, GatherAndPairCandidatesEqualBruteForce) { check_searches(make_cloud(6000, 3000, 4), 0.0, 11); }

TEST(TreeSearch, PeriodicMinimumImageEqualsBruteForce) { check_searches(make_cloud(6000, 3000, 5, 1.0), 1.0, 12); }

TEST(TreeSearch, GasOnlyTreeAndAllGasInput) {
  Cloud c = make_cloud(3000, 3000, 6);
  check_searches(c, 0.0, 13);
}

TEST(TreeSearch, NoGasFindsNothing) {
  Cloud c = make_cloud(1000, 0, 7);
  Tree t;
  t.build(input(c));
  int n = 0;
  t.for_each_in_sphere({0.5, 0.5, 0.5}, 10.0, [&](std::size_t, const Vec3&, double) { ++n; });
  EXPECT_EQ(n, 0);
}

TEST(Tree, CoincidentParticlesTerminateInOneFinestLeaf) {
  Cloud c = make_cloud(100, 0, 8);
  for (int i = 0; i < 500; ++i) {
    c.pos.push_back({0.25, 0.25, 0.25});
    c.mass.push_back(1.0);
    c.hsoft.push_back(0.01);
  }
  Tree t;
  t.build(input(c), {4, 0.0, false});
  std::uint32_t biggest = 0;
  for (const auto& nd : t.nodes())
    if (nd.leaf) biggest = std::max(biggest, nd.count);
  EXPECT_GE(biggest, 500u);
  double m = 0;
  for (double x : c.mass) m += x;
  EXPECT_NEAR(t.nodes()[0].mass, m, 1e-9);
}

TEST(Tree, BadInputIsAnError) {
  Cloud c = make_cloud(100, 10, 9);
  Tree t;
  Cloud bad = c;
  bad.pos[17][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.build(input(bad)), Error);
  bad = c;
  bad.hsoft[3] = 0.0;
  EXPECT_THROW(t.build(input(bad)), Error);
  bad = c;
  bad.hsoft[3] = -1.0;
  EXPECT_THROW(t.build(input(bad)), Error);
  bad = c;
  bad.mass[5] = -1.0;
  EXPECT_THROW(t.build(input(bad)), Error);
  bad = c;
  for (auto& p : bad.pos) p = {1.0, 2.0, 3.0};
  EXPECT_THROW(t.build(input(bad)), Error);
  bad = c;
  bad.h.pop_back();
  EXPECT_THROW(t.build(input(bad)), Error);
  // A single particle is fine.
  std::vector<Vec3> one{{1, 2, 3}};
  std::vector<double> m1{1.0};
  t.build(TreeInput{one, m1, {}, 0, {}});
  EXPECT_EQ(t.nodes().size(), 1u);
}

// The pruned search (the promotion test's hot environment): with keep(n) =
// "the node's largest value exceeds a threshold", it must visit exactly the
// particles of the full search whose value exceeds it, in the same order,
// and gas_node_max must bound every gas particle below each node.
TEST(Tree, SearchPrunedByNodeMaximaKeepsTheQualifyingVisitsInOrder) {
  for (double box : {0.0, 1.0}) {
    const Cloud c = make_cloud(6000, 3000, 17, 1.0);
    Tree t;
    t.build(input(c), {8, box, false});
    std::vector<double> value(c.n_gas);
    std::mt19937_64 rng(5);
    // mostly "cold" (< 1) with a few hot particles, as in a disc
    for (double& v : value) v = std::uniform_real_distribution<double>(0, 1)(rng) < 0.02 ? 100.0 : 0.5;
    std::vector<double> node_max;
    t.gas_node_max(value, node_max);
    ASSERT_EQ(node_max.size(), t.nodes().size());
    for (std::size_t n = 0; n < t.nodes().size(); ++n) {
      const Node& nd = t.nodes()[n];
      double m = -std::numeric_limits<double>::infinity();
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k)
        if (t.order()[k] < c.n_gas) m = std::max(m, value[t.order()[k]]);
      ASSERT_EQ(node_max[n], m) << "node " << n;
    }
    std::size_t skipped_some = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const Vec3 x = c.pos[std::size_t(trial) * 7];
      const double r = 0.05 + 0.003 * trial;
      std::vector<std::size_t> full, pruned;
      std::size_t visits = 0, pruned_visits = 0;
      t.for_each_in_sphere(x, r, [&](std::size_t j, const Vec3&, double) {
        ++visits;
        if (value[j] > 1.0) full.push_back(j);
      });
      t.for_each_in_sphere_if(
          x, r, [&](std::size_t n) { return node_max[n] > 1.0; },
          [&](std::size_t j, const Vec3&, double) {
            ++pruned_visits;
            if (value[j] > 1.0) pruned.push_back(j);
          });
      ASSERT_EQ(pruned, full) << "trial " << trial << " (box " << box << ")";
      if (pruned_visits < visits) ++skipped_some;
    }
    EXPECT_GT(skipped_some, 50u) << "the pruning never skipped a node";
  }
  Tree t;
  t.build(input(make_cloud(100, 50, 3)));
  std::vector<double> out;
  EXPECT_THROW(t.gas_node_max(std::vector<double>(7, 0.0), out), Error);
}
