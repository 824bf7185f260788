// Single-core SPH throughput: density (with the H iteration) plus
// thermodynamics plus forces for all particles of a periodic glass, after
// the smoothing lengths have converged once (as in a running simulation,
// where H changes little per step). Gas tree built once per repetition, as
// the code does at every step; its time is reported separately.
//
// The store is put in tree (Peano-Hilbert) order first, as the simulation
// keeps it. Two ways of searching are timed in the same run: targets in
// groups sharing one tree walk (tree::visit_targets, what the code uses) and
// one tree walk per target; the two must give bit-identical results.
//
// usage: bench_sph [--n 4096] [--tile 4] [--reps 3] [--ngb 32] [--mach 0.1] [--compare 1]
// --compare 0 times the grouped searches alone (for a profile of the code's path).
// Default: a 4096-particle glass tiled 4^3 = 262144 particles (64^3).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "bench_common.hpp"
#include "glass.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using mpsph::bench::arg;

namespace {
// The tree without grouped target visits: every target walks the tree.
struct OneWalkPerTarget {
  const tree::Tree& t;
  template <class F>
  void for_each_in_sphere(const Vec3& x, double r, F&& f) const { t.for_each_in_sphere(x, r, f); }
  template <class F>
  void for_each_pair_candidate(const Vec3& x, double h, F&& f) const { t.for_each_pair_candidate(x, h, f); }
};

struct Timing {
  double tree = 0, dens = 0, thermo = 0, force = 0;
  std::size_t passes = 0, pairs = 0;
  double hydro() const { return dens + thermo + force; }
};
}  // namespace

int main(int argc, char** argv) {
  ics::GlassOptions go;
  go.n = static_cast<std::size_t>(std::atof(arg(argc, argv, "--n", "4096").c_str()));
  go.tile = static_cast<std::size_t>(std::atof(arg(argc, argv, "--tile", "4").c_str()));
  const int reps = std::atoi(arg(argc, argv, "--reps", "3").c_str());
  const double mach = std::atof(arg(argc, argv, "--mach", "0.1").c_str());
  const bool compare = std::atoi(arg(argc, argv, "--compare", "1").c_str()) != 0;
  sph::Params p;
  p.des_num_ngb = std::atof(arg(argc, argv, "--ngb", "32").c_str());

  double t0 = bench::cpu_now();
  const auto glass = ics::make_glass(go);
  const double t_glass = bench::seconds_since(t0);
  const auto& gas = glass.particles.types[0];
  const double box = glass.particles.box_size;
  const std::size_t n = gas.size();
  std::printf("# %s\n# glass generation %.1f s CPU\n", glass.particles.description.c_str(), t_glass);

  ParticleStore store;
  store.reset({n, 0, 0, 0, 0, 0});
  // Random motions at a fraction of the sound speed, so the viscosity
  // branch of the force loop is exercised as in a real flow.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0.0, mach * std::sqrt(5.0 / 3.0) / std::sqrt(3.0));
  for (std::size_t i = 0; i < n; ++i) {
    store.pos()[i] = gas.pos[i];
    store.vel()[i] = {nd(rng), nd(rng), nd(rng)};
    store.mass()[i] = gas.mass[i];
    store.id()[i] = gas.ids[i];
  }
  p.mean_gas_mass = sph::mean_gas_mass(store);
  sph::GasState g = sph::bind_gas(store);
  for (std::size_t i = 0; i < n; ++i) g.u[i] = gas.u[i];
  const auto active = sph::all_gas(store);
  const std::vector<double> dt_gas(n, 1e-3);

  tree::Tree tree;
  auto build = [&] {
    tree::TreeInput in;
    in.pos = store.pos();
    in.n_gas = n;
    in.h = store.get<double>(sph::field::hsml);
    tree::TreeOptions opt;
    opt.box_size = box;
    tree.build(in, opt);
  };
  build();
  {
    const auto& ord = tree.order();
    const std::vector<std::size_t> order(ord.begin(), ord.end());
    store.permute(order);
    g = sph::bind_gas(store);
  }
  build();
  sph::compute_density(store, tree, p, active);  // H from scratch: not timed
  sph::entropy_from_internal_energy(store, p, active);
  tree.update_hmax(store.get<double>(sph::field::hsml));

  auto run = [&](const auto& finder, Timing& tm) {
    double t = bench::cpu_now();
    build();
    tm.tree += bench::seconds_since(t);
    t = bench::cpu_now();
    const auto drep = sph::compute_density(store, finder, p, active);
    tree.update_hmax(store.get<double>(sph::field::hsml));
    tm.dens += bench::seconds_since(t);
    t = bench::cpu_now();
    sph::update_thermodynamics(store, p, active);
    tm.thermo += bench::seconds_since(t);
    t = bench::cpu_now();
    const auto frep = sph::compute_forces(store, finder, p, active, dt_gas);
    tm.force += bench::seconds_since(t);
    tm.passes += drep.total_passes;
    tm.pairs += frep.n_pairs;
  };
  // Same state before every repetition, so both ways compute the same thing.
  const std::vector<double> h0(g.hsml, g.hsml + n);
  auto reset = [&] { std::copy(h0.begin(), h0.end(), g.hsml); };
  Timing grouped, single;
  std::vector<double> rho_a, rho_b;
  std::vector<Vec3> acc_a, acc_b;
  for (int r = 0; r < reps; ++r) {
    reset();
    run(tree, grouped);
    rho_a.assign(g.rho, g.rho + n);
    acc_a.assign(g.acc, g.acc + n);
    if (!compare) continue;
    reset();
    run(OneWalkPerTarget{tree}, single);
    rho_b.assign(g.rho, g.rho + n);
    acc_b.assign(g.acc, g.acc + n);
  }
  const double updates = static_cast<double>(n) * reps;
  {
    // How the grouped searches are shaped: targets per group, candidates per gather.
    const auto runs = tree::target_runs(tree, std::span<const Vec3>(g.pos, n), std::span<const double>(g.hsml, n),
                                      active);
    tree::GasGroup grp(tree);
    double cand_d = 0, cand_f = 0, grouped_targets = 0;
    for (const auto& r : runs.runs) {
      if (r.end - r.begin == 1) continue;
      grouped_targets += static_cast<double>(r.end - r.begin);
      grp.gather_spheres(r.centre, r.extent, tree::kGroupReach * r.hmax);
      cand_d += static_cast<double>(grp.size());
      grp.gather_pairs(r.centre, r.extent, r.hmax);
      cand_f += static_cast<double>(grp.size());
    }
    // The parts of the grouped searches over all targets, each pass doing
    // one part more, so that no timer runs inside the loops (a CPU-time read
    // costs about as much as a group's selection).
    for (const bool pairs : {false, true}) {
      const auto blocks = tree::run_blocks(tree, runs.runs, pairs);
      tree::GasRegion region;
      tree::GasGroup group(tree);
      double region_cand = 0, with_region = 0;
      std::size_t hits = 0;
      const auto count = [&](std::size_t, const Vec3&, double) { ++hits; };
      const auto pass = [&](int parts) {
        const double t1 = bench::cpu_now();
        for (const auto& b : blocks) {
          if (b.radius < 0) continue;
          region.gather(tree, b.centre, b.radius, b.pad, pairs);
          if (parts == 0) {
            region_cand += static_cast<double>(region.candidates().n);
            with_region += 1;
          }
          group.use_region(parts == 3 ? nullptr : &region);
          if (parts == 0) continue;
          for (std::size_t r = b.begin; r < b.end; ++r) {
            const auto& tr = runs.runs[r];
            if (tr.end - tr.begin == 1) continue;
            if (pairs) group.gather_pairs(tr.centre, tr.extent, tr.hmax);
            else group.gather_spheres(tr.centre, tr.extent, tree::kGroupReach * tr.hmax);
            if (parts == 1 || parts == 3) continue;
            for (std::size_t m = tr.begin; m < tr.end; ++m) {
              const std::size_t i = active[runs.seq[m]];
              if (pairs) group.for_each_pair_candidate(g.pos[i], g.hsml[i], count);
              else group.for_each_in_sphere(g.pos[i], g.hsml[i], count);
            }
          }
        }
        return bench::seconds_since(t1);
      };
      const double t_region = pass(0), t_select = pass(1) - t_region, t_scan = pass(2) - t_region - t_select;
      const double t_walk = pass(3) - t_region;
      const double us = 1e6 / static_cast<double>(n);
      std::printf("%s: blocks %zu (%.2f groups each; %.0f with a region of %.1f candidates on average); CPU us per "
                  "target: region walks %.3f, group selections %.3f (a tree walk per group instead: %.3f), scans "
                  "%.3f (%.1f hits each)\n",
                  pairs ? "force searches  " : "density searches", blocks.size(),
                  static_cast<double>(runs.runs.size()) / static_cast<double>(blocks.size()), with_region,
                  region_cand / std::max(1.0, with_region), t_region * us, t_select * us, t_walk * us, t_scan * us,
                  static_cast<double>(hits) / static_cast<double>(n));
    }
    const double ng = static_cast<double>(runs.runs.size());
    std::printf("groups %zu (%.2f targets each, %.1f %% of targets alone); candidates per gather: density %.1f, "
                "force %.1f\n",
                runs.runs.size(), static_cast<double>(n) / ng, 100.0 * (static_cast<double>(n) - grouped_targets) / n,
                cand_d / ng, cand_f / ng);
  }
  const auto report = [&](const char* name, const Timing& tm) {
    std::printf("%s per particle update (CPU us): tree %.3f  density %.3f  thermo %.3f  force %.3f  | "
                "density+force %.3f  (%.3g updates/s)\n",
                name, 1e6 * tm.tree / updates, 1e6 * tm.dens / updates, 1e6 * tm.thermo / updates,
                1e6 * tm.force / updates, 1e6 * tm.hydro() / updates, updates / tm.hydro());
  };
  if (!compare) {
    report("grouped targets   ", grouped);
    return 0;
  }
  const bool identical = rho_a == rho_b && acc_a == acc_b;
  // Largest difference relative to the field's scale (FMA contraction may
  // differ between the two inlined loops).
  double drho = 0, dacc = 0, rho_scale = 0, acc_scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    drho = std::max(drho, std::abs(rho_a[i] - rho_b[i]));
    rho_scale = std::max(rho_scale, std::abs(rho_a[i]));
    for (int k = 0; k < 3; ++k) {
      dacc = std::max(dacc, std::abs(acc_a[i][k] - acc_b[i][k]));
      acc_scale = std::max(acc_scale, std::abs(acc_a[i][k]));
    }
  }
  drho /= rho_scale;
  dacc /= acc_scale;

  std::printf("N %zu  reps %d  DesNumNgb %g  mean pair neighbours (r < max(H_i,H_j)) %.1f  density passes/particle %.2f\n",
              n, reps, p.des_num_ngb, static_cast<double>(grouped.pairs) / updates,
              static_cast<double>(grouped.passes) / updates);
  report("grouped targets   ", grouped);
  report("one walk / target ", single);
  std::printf("speed-up of grouping: density %.2fx  force %.2fx  density+force %.2fx\n",
              single.dens / grouped.dens, single.force / grouped.force, single.hydro() / grouped.hydro());
  std::printf("grouped vs one walk per target: bit-identical %s, max |d rho| / max rho %.1e, "
              "max |d a| / max |a| %.1e\n", identical ? "yes" : "no", drho, dacc);
  return drho < 1e-12 && dacc < 1e-12 ? 0 : 1;
}
