// Tree-force accuracy against direct summation for a Hernquist halo
// (G = M = a = 1, Plummer softening eps), swept over the opening criterion,
// its parameter and the multipole order. One CSV row per setting:
//   criterion,parameter,moments,bucket,n,median_err,p90_err,p99_err,max_err,
//   interactions_per_particle,walk_seconds
// walk_seconds is the walk over the `--sample` targets only.
//
// usage: gravity_accuracy [--n 100000] [--sample 2000] [--eps 0.01] [--bucket 8] [--group 128]
//                         [--alpha 0.02,0.01,...] [--theta 1,0.8,...] [--csv file]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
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

int main(int argc, char** argv) {
  try {
    const auto n = static_cast<std::size_t>(std::atof(arg(argc, argv, "--n", "100000").c_str()));
    const auto ns = std::min(n, static_cast<std::size_t>(std::atof(arg(argc, argv, "--sample", "2000").c_str())));
    const double eps = std::atof(arg(argc, argv, "--eps", "0.01").c_str());
    const int bucket = std::atoi(arg(argc, argv, "--bucket", "16").c_str());
    const auto group = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--group", "128").c_str()));
    const auto alphas = list_arg(argc, argv, "--alpha", "0.04,0.02,0.01,0.005,0.0025,0.001,0.0005");
    const auto thetas = list_arg(argc, argv, "--theta", "1.0,0.8,0.7,0.6,0.5,0.4,0.3");
    const std::string csv = arg(argc, argv, "--csv", "gravity_accuracy.csv");

    const auto pos = mpsph::testing::hernquist_positions(n, 1.0, 100.0, 2024);
    const std::vector<double> mass(n, 1.0 / static_cast<double>(n)), hsoft(n, gravity::spline_support(eps));
    std::vector<std::size_t> sample(n);
    std::iota(sample.begin(), sample.end(), 0);
    std::mt19937_64 rng(17);
    std::shuffle(sample.begin(), sample.end(), rng);
    sample.resize(ns);
    std::sort(sample.begin(), sample.end());

    std::vector<Vec3> ref(n), acc(n);
    auto t0 = bench::cpu_now();
    gravity::direct_gravity(pos, mass, hsoft, sample, 1.0, ref);
    std::fprintf(stderr, "direct sum: %zu targets x %zu sources in %.2f s\n", ns, n, bench::seconds_since(t0));

    tree::Tree mono, quad;
    t0 = bench::cpu_now();
    mono.build({pos, mass, hsoft, 0, {}}, {bucket, 0.0, false});
    const double tb_mono = bench::seconds_since(t0);
    t0 = bench::cpu_now();
    quad.build({pos, mass, hsoft, 0, {}}, {bucket, 0.0, true});
    std::fprintf(stderr, "tree build: %.3f s monopole, %.3f s with quadrupoles, %zu nodes\n", tb_mono,
                 bench::seconds_since(t0), mono.nodes().size());

    // a_old as in GADGET's start-up: the geometric (theta = 0.5) force, for
    // every particle (a target's walk uses the smallest a_old of its group).
    std::vector<double> aold(n, 0.0);
    {
      std::vector<std::size_t> all(n);
      std::iota(all.begin(), all.end(), 0);
      gravity::GravityParams p;
      p.group_size = group;
      p.opening = gravity::Opening::Geometric;
      p.theta = 0.5;
      gravity::tree_gravity(mono, pos, hsoft, all, {}, p, {acc, {}, {}});
      for (std::size_t i = 0; i < n; ++i) aold[i] = bench::norm(acc[i]);
    }

    std::ofstream out(csv);
    out << "criterion,parameter,moments,bucket,n,median_err,p90_err,p99_err,max_err,interactions_per_particle,"
           "walk_seconds\n";
    std::printf("%-10s %8s %5s %10s %10s %10s %10s %10s %9s\n", "criterion", "param", "mom", "median", "p90", "p99",
                "max", "inter/part", "walk_s");
    std::vector<std::uint32_t> cost(n);
    auto run = [&](gravity::Opening op, double param, bool use_quad) {
      gravity::GravityParams p;
      p.group_size = group;
      p.opening = op;
      (op == gravity::Opening::Geometric ? p.theta : p.alpha) = param;
      p.quadrupole = use_quad;
      const auto start = bench::cpu_now();
      gravity::tree_gravity(use_quad ? quad : mono, pos, hsoft, sample, aold, p, {acc, {}, cost});
      const double walk = bench::seconds_since(start);
      std::vector<double> err;
      double inter = 0;
      for (std::size_t i : sample) {
        const Vec3 d{acc[i][0] - ref[i][0], acc[i][1] - ref[i][1], acc[i][2] - ref[i][2]};
        err.push_back(bench::norm(d) / bench::norm(ref[i]));
        inter += cost[i];
      }
      std::sort(err.begin(), err.end());
      auto q = [&](double f) { return err[static_cast<std::size_t>(f * static_cast<double>(err.size() - 1))]; };
      inter /= static_cast<double>(ns);
      const char* crit = op == gravity::Opening::Geometric ? "geometric" : "relative";
      const char* mom = use_quad ? "quad" : "mono";
      std::printf("%-10s %8.4g %5s %10.3e %10.3e %10.3e %10.3e %10.1f %9.4f\n", crit, param, mom, q(0.5), q(0.9),
                  q(0.99), err.back(), inter, walk);
      out << crit << ',' << param << ',' << mom << ',' << bucket << ',' << n << ',' << q(0.5) << ',' << q(0.9) << ','
          << q(0.99) << ',' << err.back() << ',' << inter << ',' << walk << '\n';
    };
    for (bool uq : {false, true}) {
      for (double a : alphas) run(gravity::Opening::Relative, a, uq);
      for (double t : thetas) run(gravity::Opening::Geometric, t, uq);
    }
    std::fprintf(stderr, "wrote %s\n", csv.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gravity_accuracy: " << e.what() << '\n';
    return 1;
  }
}
