// Grouped target visits (tree/gas_group.hpp) answer every query exactly as
// the tree does: same neighbours, same order, same dx and r2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using namespace mpsph::tree;

namespace {

using Hit = std::tuple<std::size_t, double, double, double, double>;

template <class Finder>
std::vector<Hit> sphere_hits(const Finder& f, const Vec3& x, double r) {
  std::vector<Hit> out;
  f.for_each_in_sphere(x, r, [&](std::size_t j, const Vec3& dx, double r2) { out.emplace_back(j, dx[0], dx[1], dx[2], r2); });
  return out;
}
template <class Finder>
std::vector<Hit> pair_hits(const Finder& f, const Vec3& x, double h) {
  std::vector<Hit> out;
  f.for_each_pair_candidate(x, h, [&](std::size_t j, const Vec3& dx, double r2) { out.emplace_back(j, dx[0], dx[1], dx[2], r2); });
  return out;
}

struct Gas {
  std::vector<Vec3> pos;
  std::vector<double> h;
};

// A uniform part and a dense clump; h grows from 0.025 at the clump centre to
// ~0.1 at the box edge with 10 % jitter, smooth as in a real flow (groups
// form) yet wide-ranged (some neighbours reach a target only through their
// own h); in curve order as the code keeps it.
Gas make_gas(std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box > 0 ? box : 1.0), jitter(0.95, 1.05);
  std::normal_distribution<double> g(0.5, 0.04);
  Gas gas;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x = i % 2 ? Vec3{u(rng), u(rng), u(rng)} : Vec3{g(rng), g(rng), g(rng)};
    if (box > 0)
      for (auto& v : x) v = std::clamp(v, 0.0, std::nextafter(box, 0.0));
    gas.pos.push_back(x);
    const double d = std::sqrt((x[0] - 0.5) * (x[0] - 0.5) + (x[1] - 0.5) * (x[1] - 0.5) + (x[2] - 0.5) * (x[2] - 0.5));
    gas.h.push_back((0.025 + 0.1 * d) * jitter(rng));
  }
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, n, gas.h}, {16, box, false});
  Gas sorted;
  for (const auto k : t.order()) {
    sorted.pos.push_back(gas.pos[k]);
    sorted.h.push_back(gas.h[k]);
  }
  return sorted;
}

void check_grouped_equals_tree(double box) {
  const Gas gas = make_gas(4000, box, box > 0 ? 7 : 8);
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, gas.pos.size(), gas.h}, {16, box, false});
  // Every other particle is a target, as with individual time steps.
  std::vector<std::size_t> targets;
  for (std::size_t i = 0; i < gas.pos.size(); i += 2) targets.push_back(i);
  for (const bool pairs : {false, true}) {
    std::vector<int> visits(gas.pos.size(), 0);
    std::size_t served_by_groups = 0, served_by_regions = 0, grown = 0;
    visit_targets(t, gas.pos, gas.h, targets, pairs, /*threads=*/false, [&](const auto& near, std::size_t k) {
      const std::size_t i = targets[k];
      ++visits[i];
      if constexpr (std::is_same_v<std::decay_t<decltype(near)>, GasGroup>) {
        ++served_by_groups;
        served_by_regions += near.from_region();
      }
      if (pairs) {
        ASSERT_EQ(pair_hits(near, gas.pos[i], gas.h[i]), pair_hits(t, gas.pos[i], gas.h[i])) << "target " << i;
      } else {
        // The density's h iteration also asks with h beyond the gathered
        // reach: those queries go to the tree, with the same answer.
        for (const double f : {1.0, 0.8, 1.09, 1.3, 2.0}) {
          ASSERT_EQ(sphere_hits(near, gas.pos[i], f * gas.h[i]), sphere_hits(t, gas.pos[i], f * gas.h[i]))
              << "target " << i << " h factor " << f;
          if (f > kGroupReach) ++grown;
        }
      }
    });
    for (const std::size_t i : targets) EXPECT_EQ(visits[i], 1) << "target " << i;
    EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), static_cast<long>(targets.size()));
    // The groups must actually serve most targets, or nothing is tested.
    EXPECT_GT(served_by_groups, targets.size() / 2) << (pairs ? "pairs" : "spheres");
    // ... and most groups take their candidates from a block's region.
    EXPECT_GT(served_by_regions, served_by_groups / 2) << (pairs ? "pairs" : "spheres");
    if (!pairs) {
      EXPECT_GT(grown, 0u);
    }
  }
}

}  // namespace

TEST(GasGroup, GroupedQueriesEqualTreeQueriesOpenBox) { check_grouped_equals_tree(0.0); }
TEST(GasGroup, GroupedQueriesEqualTreeQueriesPeriodicBox) { check_grouped_equals_tree(1.0); }

// Between synchronisation points the store drifts out of curve order (in a
// collapse it is soon shuffled): the runs follow the tree's curve, not the
// store, so the groups still serve most targets, each exactly once.
TEST(GasGroup, TargetsOutOfCurveOrderStillShareGroups) {
  const Gas sorted = make_gas(4000, 0.0, 11);
  std::vector<std::size_t> perm(sorted.pos.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(12));
  Gas gas;
  for (const std::size_t k : perm) {
    gas.pos.push_back(sorted.pos[k]);
    gas.h.push_back(sorted.h[k]);
  }
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, gas.pos.size(), gas.h}, {16, 0.0, false});
  std::vector<std::size_t> targets;
  for (std::size_t i = 0; i < gas.pos.size(); i += 2) targets.push_back(i);
  std::vector<int> visits(gas.pos.size(), 0);
  std::size_t served_by_groups = 0;
  visit_targets(t, gas.pos, gas.h, targets, true, /*threads=*/false, [&](const auto& near, std::size_t k) {
    const std::size_t i = targets[k];
    ++visits[i];
    if constexpr (std::is_same_v<std::decay_t<decltype(near)>, GasGroup>) ++served_by_groups;
    ASSERT_EQ(pair_hits(near, gas.pos[i], gas.h[i]), pair_hits(t, gas.pos[i], gas.h[i])) << "target " << i;
  });
  for (const std::size_t i : targets) EXPECT_EQ(visits[i], 1) << "target " << i;
  EXPECT_GT(served_by_groups, targets.size() / 2);
}

TEST(GasGroup, TargetsWithoutSmoothingLengthWalkTheTree) {
  const Gas gas = make_gas(500, 0.0, 9);
  std::vector<double> h = gas.h;
  for (std::size_t i = 0; i < h.size(); i += 3) h[i] = 0.0;  // not yet known (start-up)
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, gas.pos.size(), gas.h}, {16, 0.0, false});
  std::vector<std::size_t> targets(h.size());
  for (std::size_t i = 0; i < targets.size(); ++i) targets[i] = i;
  std::size_t n = 0;
  visit_targets(t, gas.pos, h, targets, false, /*threads=*/false, [&](const auto& near, std::size_t k) {
    const std::size_t i = targets[k];
    ++n;
    if (h[i] == 0.0) {
      EXPECT_TRUE((std::is_same_v<std::decay_t<decltype(near)>, Tree>)) << i;
    }
  });
  EXPECT_EQ(n, targets.size());
}

TEST(GasGroup, QueriesOutsideTheGatheredRegionGoToTheTree) {
  const Gas gas = make_gas(4000, 1.0, 10);
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, gas.pos.size(), gas.h}, {16, 1.0, false});
  GasGroup group(t);
  const Vec3 c{0.5, 0.5, 0.5};
  group.gather_pairs(c, 0.01, 0.03);  // targets within 0.01 of c with h <= 0.03
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int k = 0; k < 300; ++k) {
    const Vec3 x{c[0] + u(rng), c[1] + u(rng), c[2] + u(rng)};
    for (const double h : {0.005, 0.03, 0.06}) {
      ASSERT_EQ(pair_hits(group, x, h), pair_hits(t, x, h)) << k;
      ASSERT_EQ(sphere_hits(group, x, h), sphere_hits(t, x, h)) << k;
    }
  }
  group.clear();
  EXPECT_EQ(group.size(), 0u);
  EXPECT_EQ(pair_hits(group, c, 0.03), pair_hits(t, c, 0.03));
}

namespace {
// A region's selections (Tree::filter_gas) equal the tree's own gathers,
// entry for entry, whenever the region covers them; near the faces of a
// periodic box the minimum image is exercised.
void check_region_selections_equal_tree_gathers(double box) {
  const Gas gas = make_gas(4000, box, 13);
  Tree t;
  t.build(TreeInput{gas.pos, {}, {}, gas.pos.size(), gas.h}, {16, box, false});
  const Vec3 centre = box > 0 ? Vec3{0.98, 0.5, 0.02} : Vec3{0.45, 0.5, 0.55};
  const double radius = 0.25, pad = 0.08;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-0.04, 0.04), ur(0.0, 0.2), up(0.0, 0.04);
  for (const bool region_scatter : {false, true}) {
    GasRegion region;
    region.gather(t, centre, radius, pad, region_scatter);
    ASSERT_GT(region.candidates().n, 100u);
    std::size_t covered = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec3 c{centre[0] + u(rng), centre[1] + u(rng), centre[2] + u(rng)};
      const double r = ur(rng), p = up(rng);
      for (const bool scatter : {false, true}) {
        if (!region.covers(t, c, r, p, scatter)) {
          // Only a selection the region cannot answer may be refused.
          const double d = std::sqrt(std::pow(t.minimum_image(c[0] - centre[0]), 2) +
                                     std::pow(t.minimum_image(c[1] - centre[1]), 2) +
                                     std::pow(t.minimum_image(c[2] - centre[2]), 2));
          EXPECT_TRUE(d + r > radius * (1 - 1e-9) || (scatter && (!region_scatter || d + p > pad * (1 - 1e-9))));
          continue;
        }
        ++covered;
        GasCandidates from_tree, from_region;
        t.collect_gas(c, r, p, scatter, from_tree);
        t.filter_gas(region.candidates(), c, r, p, scatter, from_region);
        ASSERT_EQ(from_region.n, from_tree.n) << k;
        for (std::size_t m = 0; m < from_tree.n; ++m) {
          ASSERT_EQ(from_region.j[m], from_tree.j[m]) << k << " " << m;
          ASSERT_EQ(from_region.x[m], from_tree.x[m]);
          ASSERT_EQ(from_region.y[m], from_tree.y[m]);
          ASSERT_EQ(from_region.z[m], from_tree.z[m]);
          ASSERT_EQ(from_region.h[m], from_tree.h[m]);
        }
      }
    }
    EXPECT_GT(covered, 200u);
    // Beyond its radius the region refuses.
    EXPECT_FALSE(region.covers(t, centre, radius * 1.01, 0.0, false));
    EXPECT_FALSE(region.covers(t, Vec3{centre[0] + 0.02, centre[1], centre[2]}, radius - 0.01, 0.0, false));
  }
}

}  // namespace

TEST(GasRegion, SelectionsEqualTreeGathersOpenBox) { check_region_selections_equal_tree_gathers(0.0); }
TEST(GasRegion, SelectionsEqualTreeGathersPeriodicBox) { check_region_selections_equal_tree_gathers(1.0); }
