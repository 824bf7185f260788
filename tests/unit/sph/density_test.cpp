// SPH density and smoothing-length iteration (physics.md §2.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "brute_force_finder.hpp"
#include "mpsph/sph/sph.hpp"
#include "scenes.hpp"

using namespace mpsph;
using namespace mpsph::sph;
using sph::testing::BruteForceFinder;

namespace {
// The count the H iteration targets: kernel mass over the reference mass max(m_bar, m_i).
double neighbour_number(const GasState& g, std::size_t i, double m_bar) {
  return 4.0 * std::numbers::pi / 3.0 * std::pow(g.hsml[i], 3) * g.rho[i] / std::max(m_bar, g.mass[i]);
}
}  // namespace

TEST(SphDensity, UniformLatticeRecoversInputDensity) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 12, 1.0, 2.5);
  Params p;
  const auto active = all_gas(s);
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  const auto rep = compute_density(s, f, p, active);
  const GasState g = bind_gas(s);
  for (std::size_t i = 0; i < g.n; ++i) {
    EXPECT_NEAR(g.rho[i], 2.5, 0.02 * 2.5) << i;
    // Every lattice site is equivalent: the same H and density everywhere.
    EXPECT_NEAR(g.rho[i], g.rho[0], 1e-9 * g.rho[0]);
    EXPECT_NEAR(g.grad_h[i], g.grad_h[0], 1e-9);
  }
  EXPECT_EQ(rep.n_particles, g.n);
  EXPECT_LE(rep.max_passes, 20);
}

TEST(SphDensity, JitteredLatticeDensityWithinFewPercent) {
  // Sites displaced uniformly by up to +-0.05 lattice spacings. With 32
  // neighbours the six nearest sit at q ~ 0.5, where d ln W / d q = -6 and each
  // carries ~8% of rho; the displacements then give ~2% rms, so a worst case
  // over 1728 particles below 8% and a mean bias below 1%.
  ParticleStore s;
  sph::testing::fill_lattice(s, 12, 1.0, 1.0, 0.1, 7);
  Params p;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  compute_density(s, f, p, all_gas(s));
  const GasState g = bind_gas(s);
  double mean = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < g.n; ++i) {
    mean += g.rho[i] / g.n;
    worst = std::max(worst, std::abs(g.rho[i] - 1.0));
  }
  std::printf("jittered lattice: mean rho %.5f, worst deviation %.4f\n", mean, worst);
  EXPECT_NEAR(mean, 1.0, 0.01);
  EXPECT_LT(worst, 0.08);
}

TEST(SphDensity, SmoothingLengthConvergesToDesiredNeighbourNumber) {
  // Poisson points with unequal masses: the mass form of the constraint must hold.
  ParticleStore s;
  sph::testing::fill_random(s, 1500, 1.0, 1.0, 0.3, 11);
  Params p;
  const double m_bar = mean_gas_mass(s);
  p.mean_gas_mass = m_bar;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  const auto rep = compute_density(s, f, p, all_gas(s));  // H = 0 on entry: first guess path
  const GasState g = bind_gas(s);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < g.n; ++i) {
    const double n = neighbour_number(g, i, m_bar);
    if (std::abs(n - p.des_num_ngb) > p.max_num_ngb_deviation) ++outside;
  }
  // Only particles accepted through a collapsed bracket may sit outside, and
  // then by less than the bracket width allows (N ~ H^3: 0.3% of 32).
  EXPECT_LE(outside, rep.n_bracket_collapsed);
  for (std::size_t i = 0; i < g.n; ++i)
    EXPECT_NEAR(neighbour_number(g, i, m_bar), p.des_num_ngb, p.max_num_ngb_deviation + 0.1) << i;
  EXPECT_LT(rep.max_passes, p.max_passes);
  std::printf("random box: passes total %zu max %d, bisected %zu, collapsed %zu\n", rep.total_passes,
              rep.max_passes, rep.n_bisected, rep.n_bracket_collapsed);

  // Second call from the converged H needs a single pass per particle.
  const auto rep2 = compute_density(s, f, p, all_gas(s));
  EXPECT_EQ(rep2.max_passes, 1);
}

TEST(SphDensity, TightToleranceForcesBisectionAndStillConverges) {
  ParticleStore s;
  sph::testing::fill_random(s, 800, 1.0, 1.0, 0.0, 5);
  Params p;
  p.max_num_ngb_deviation = 0.01;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  const auto rep = compute_density(s, f, p, all_gas(s));
  const GasState g = bind_gas(s);
  const double m_bar = mean_gas_mass(s);
  for (std::size_t i = 0; i < g.n; ++i)
    EXPECT_NEAR(neighbour_number(g, i, m_bar), 32.0, 0.01 + 32.0 * 3.1e-3) << i;
  EXPECT_LT(rep.max_passes, p.max_passes);
  std::printf("tight tolerance: passes total %zu max %d, bisected %zu, collapsed %zu\n", rep.total_passes,
              rep.max_passes, rep.n_bisected, rep.n_bracket_collapsed);
}

TEST(SphDensity, GradHFactorMatchesFiniteDifferenceOfDensity) {
  ParticleStore s;
  sph::testing::fill_random(s, 600, 1.0, 1.0, 0.2, 3);
  Params p;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  compute_density(s, f, p, all_gas(s));
  const GasState g = bind_gas(s);
  auto rho_at = [&](std::size_t i, double h) {
    double rho = 0.0;
    f.for_each_in_sphere(g.pos[i], h, [&](std::size_t j, const Vec3&, double r2) {
      rho += g.mass[j] * kernel::w(std::sqrt(r2), h);
    });
    return rho;
  };
  for (std::size_t i = 0; i < g.n; i += 37) {
    const double h = g.hsml[i], d = 1e-6 * h;
    EXPECT_NEAR(rho_at(i, h), g.rho[i], 1e-12 * g.rho[i]);
    const double drho = (rho_at(i, h + d) - rho_at(i, h - d)) / (2.0 * d);
    const double f_fd = 1.0 / (1.0 + h / (3.0 * g.rho[i]) * drho);
    EXPECT_NEAR(g.grad_h[i], f_fd, 1e-6) << i;
  }
}

TEST(SphDensity, IsolatedParticleIsAnErrorNamingIt) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 6, 1.0, 1.0);
  s.pos()[17] = {1e9, 1e9, 1e9};  // far outside the cloud
  Params p;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 0.0);
  auto& hs = s.get<double>(field::hsml);
  for (auto& x : hs) x = 0.3;
  const std::vector<std::size_t> one{17};
  try {
    compute_density(s, f, p, one);
    FAIL() << "expected mpsph::Error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ID 1017"), std::string::npos) << msg;
    EXPECT_NE(msg.find("index 17"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no neighbours"), std::string::npos) << msg;
  }
}

TEST(SphDensity, VelocityDivergenceAndCurlOfLinearFields) {
  // Non-periodic lattice; interior particles only (kernel fully inside).
  ParticleStore s;
  sph::testing::fill_lattice(s, 16, 1.0, 1.0);
  Params p;
  const double rate = 0.7;
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    const auto& x = s.pos()[i];
    // Compression (div = -3 rate) plus rigid rotation about z (|curl| = 2 omega).
    s.vel()[i] = {-rate * (x[0] - 0.5) - 0.4 * (x[1] - 0.5), -rate * (x[1] - 0.5) + 0.4 * (x[0] - 0.5),
                  -rate * (x[2] - 0.5)};
  }
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 0.0);
  compute_density(s, f, p, all_gas(s));
  const GasState g = bind_gas(s);
  int checked = 0;
  for (std::size_t i = 0; i < g.n; ++i) {
    const auto& x = g.pos[i];
    const double h = g.hsml[i];
    if (std::min({x[0], x[1], x[2], 1 - x[0], 1 - x[1], 1 - x[2]}) < 1.05 * h) continue;
    EXPECT_NEAR(g.div_v[i], -3.0 * rate, 0.03 * 3.0 * rate) << i;
    EXPECT_NEAR(g.curl_v[i], 0.8, 0.03 * 0.8) << i;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(SphDensity, SteepNeighbourCountUsesBisectionAndConverges) {
  // One particle at the centre of a shell of 60 particles of 10 times its
  // mass at radius 1: N(H) is flat (self term only, 32/3) up to H = 1 and then
  // rises as 12800 (1 - 1/H)^3. Starting from H = 1.9 the 1.26 steps jump from
  // N = 57 to N = 32/3, both too far from 32 for Newton: the bracket
  // [0.95, 1.197] is bisected once, then Newton finishes.
  ParticleStore s;
  const std::size_t n_shell = 60;
  s.reset({n_shell + 1, 0, 0, 0, 0, 0});
  s.pos()[0] = {0.0, 0.0, 0.0};
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t k = 0; k < n_shell; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n_shell, rho = std::sqrt(1.0 - z * z);
    s.pos()[k + 1] = {rho * std::cos(golden * k), rho * std::sin(golden * k), z};
  }
  for (std::size_t k = 0; k <= n_shell; ++k) {
    s.mass()[k] = k == 0 ? 1.0 : 10.0;
    s.id()[k] = 1000 + k;
  }
  Params p;
  p.mean_gas_mass = 1.0;
  p.max_num_ngb_deviation = 0.0;  // exact target: accepted at round-off or by a collapsed bracket
  auto& hs = s.add<double>(field::hsml, Family::Gas);
  hs[0] = 1.9;
  BruteForceFinder f(s.pos(), s.n_gas(), hs, 0.0);
  const std::vector<std::size_t> centre{0};
  const auto rep = compute_density(s, f, p, centre);
  const GasState g = bind_gas(s);
  const double h_exact = 1.0 / (1.0 - std::cbrt((32.0 - 32.0 / 3.0) / 12800.0));
  EXPECT_NEAR(g.hsml[0], h_exact, 1e-3 * h_exact);
  EXPECT_EQ(rep.n_bisected, 1u);
  EXPECT_LT(rep.max_passes, 40);
  std::printf("shell: H = %.6f (exact %.6f), passes %d, bisected %zu, collapsed %zu\n", g.hsml[0], h_exact,
              rep.max_passes, rep.n_bisected, rep.n_bracket_collapsed);
}

// A gas particle grown to 3 times the mean mass (mass return onto a few hot
// particles does this near a starburst): against DesNumNgb mean masses its
// own self term, (4pi/3) H^3 m W(0, H) = (32/3) m / m_bar = 32, met the
// target at any H and the iteration ended with no neighbour (an F12-0.5 run
// stopped so). Against its own mass it keeps ~DesNumNgb m/m_bar of them.
TEST(SphDensity, HeavyParticleKeepsItsNeighbours) {
  ParticleStore s;
  sph::testing::fill_lattice(s, 10, 1.0, 1.0);
  Params p;
  p.mean_gas_mass = mean_gas_mass(s);
  const std::size_t heavy = 444;
  s.mass()[heavy] *= 3.0;
  BruteForceFinder f(s.pos(), s.n_gas(), s.add<double>(field::hsml, Family::Gas), 1.0);
  compute_density(s, f, p, all_gas(s));
  const GasState g = bind_gas(s);
  std::size_t ngb = 0;
  f.for_each_in_sphere(g.pos[heavy], g.hsml[heavy], [&](std::size_t j, const Vec3&, double) { ngb += j != heavy; });
  EXPECT_NEAR(neighbour_number(g, heavy, p.mean_gas_mass), p.des_num_ngb, p.max_num_ngb_deviation + 0.1);
  std::printf("heavy particle: %zu neighbours, H %.4f (lattice neighbour's %.4f)\n", ngb, g.hsml[heavy],
              g.hsml[heavy + 1]);
  EXPECT_GT(ngb, 40u);
}
