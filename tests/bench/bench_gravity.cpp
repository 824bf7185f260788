// Single-core timings of the collisionless core on a Hernquist halo
// (G = M = a = 1, eps = 0.01): PH-key tree build, gravity walk (relative
// criterion alpha = 0.005 after a geometric theta = 0.5 pass for a_old, as
// at start-up), and the SPH neighbour search through one tree over all
// particles vs a gas-only tree.
//
// usage: bench_gravity [--n 1e4,1e5,1e6] [--walk 100000] [--bucket 8]
//                      [--alpha 0.005] [--quad 0|1] [--search 0|1] [--group 128]
// --walk caps the number of target particles walked (random subset; rates
// are per walked particle, so they do not depend on the subset).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>

#include "../unit/gravity/hernquist_positions.hpp"
#include "bench_common.hpp"
#include "mpsph/gravity/gravity.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using mpsph::bench::arg;
using mpsph::bench::list_arg;

namespace {

void search_bench(const std::vector<Vec3>& pos, int bucket) {
  // Half the particles are gas (the first half, as in the store), h set for ~64 neighbours
  // from a first gather pass with a generous radius.
  const std::size_t n = pos.size(), ng = n / 2;
  std::vector<double> h(ng);
  tree::Tree all, gas;
  all.build({pos, {}, {}, ng, {}}, {bucket, 0.0, false});
  for (std::size_t i = 0; i < ng; ++i) {
    // Local density estimate from the Hernquist profile: rho ~ 1/(r (1+r)^3)/(2 pi).
    const double r = std::max(1e-3, bench::norm(pos[i]));
    const double rho_gas = 0.5 / (2.0 * M_PI * r * std::pow(1.0 + r, 3));
    h[i] = std::cbrt(3.0 * 64.0 / (4.0 * M_PI * rho_gas * static_cast<double>(n)));
  }
  all.update_hmax(h);
  auto t0 = bench::cpu_now();
  gas.build({std::span<const Vec3>(pos).subspan(0, ng), {}, {}, ng, h}, {bucket, 0.0, false});
  const double tb_gas = bench::seconds_since(t0);
  t0 = bench::cpu_now();
  tree::Tree tmp;
  tmp.build({pos, {}, {}, ng, h}, {bucket, 0.0, false});
  const double tb_all = bench::seconds_since(t0);
  for (const tree::Tree* t : {&all, &gas}) {
    std::size_t found = 0;
    const auto start = bench::cpu_now();
    // Queries along the curve (gas-tree order = gas order of `all`'s curve restricted to gas).
    for (std::uint32_t k = 0; k < t->size(); ++k) {
      const std::size_t i = t->order()[k];
      if (i >= ng) continue;
      t->for_each_pair_candidate(pos[i], h[i], [&](std::size_t, const Vec3&, double) { ++found; });
    }
    const double s = bench::seconds_since(start);
    std::printf("  search %-9s build %.3f s, pair search for %zu gas: %.3f s (%.2f us/particle, %.1f candidates)\n",
                t == &all ? "one-tree" : "gas-tree", t == &all ? tb_all : tb_gas, ng, s,
                1e6 * s / static_cast<double>(ng), static_cast<double>(found) / static_cast<double>(ng));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto ns = list_arg(argc, argv, "--n", "1e4,1e5,1e6");
    const auto walk_cap = static_cast<std::size_t>(std::atof(arg(argc, argv, "--walk", "100000").c_str()));
    const int bucket = std::atoi(arg(argc, argv, "--bucket", "16").c_str());
    const double alpha = std::atof(arg(argc, argv, "--alpha", "0.005").c_str());
    const bool quad = arg(argc, argv, "--quad", "0") == "1";
    const auto group = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--group", "128").c_str()));
    const bool search = arg(argc, argv, "--search", "1") == "1";
    std::printf("bucket %d, alpha %.4g, %s, walks shared by groups of <= %u\n", bucket, alpha, quad ? "quadrupole" : "monopole", group);
    for (double nd : ns) {
      const auto n = static_cast<std::size_t>(nd);
      const auto pos = mpsph::testing::hernquist_positions(n, 1.0, 100.0, 99);
      const std::vector<double> mass(n, 1.0 / static_cast<double>(n)), hsoft(n, gravity::spline_support(0.01));
      tree::Tree t;
      auto t0 = bench::cpu_now();
      t.build({pos, mass, hsoft, 0, {}}, {bucket, 0.0, quad});
      const double tb = bench::seconds_since(t0);
      std::vector<std::size_t> act(n);
      std::iota(act.begin(), act.end(), 0);
      if (n > walk_cap) {
        std::mt19937_64 rng(3);
        std::shuffle(act.begin(), act.end(), rng);
        act.resize(walk_cap);
        std::sort(act.begin(), act.end());
      }
      std::vector<Vec3> acc(n);
      std::vector<std::uint32_t> cost(n);
      gravity::GravityParams p;
      p.group_size = group;
      p.opening = gravity::Opening::Geometric;
      t0 = bench::cpu_now();
      gravity::tree_gravity(t, pos, hsoft, act, {}, p, {acc, {}, cost});
      const double tg = bench::seconds_since(t0);
      std::vector<double> aold(n);
      for (std::size_t i : act) aold[i] = bench::norm(acc[i]);
      p.opening = gravity::Opening::Relative;
      p.alpha = alpha;
      p.quadrupole = quad;
      t0 = bench::cpu_now();
      gravity::tree_gravity(t, pos, hsoft, act, aold, p, {acc, {}, cost});
      const double tw = bench::seconds_since(t0);
      double inter = 0;
      for (std::size_t i : act) inter += cost[i];
      const double na = static_cast<double>(act.size());
      std::printf(
          "N %8zu: build %.4f s (%zu nodes, %.2f Mpart/s); geometric walk %.3f s; relative walk %zu targets %.3f s = "
          "%.2f us/particle, %.0f interactions/particle, %.1f M interactions/s\n",
          n, tb, t.nodes().size(), 1e-6 * static_cast<double>(n) / tb, tg, act.size(), tw, 1e6 * tw / na, inter / na,
          1e-6 * inter / tw);
      if (search) search_bench(pos, bucket);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_gravity: " << e.what() << '\n';
    return 1;
  }
}
