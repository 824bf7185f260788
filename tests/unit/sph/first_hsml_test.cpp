// First smoothing lengths for ICs without them (sph/first_hsml.hpp): close to
// the converged ones in a uniform cube, a thin slab and a dense clump inside a
// sparse cube (where one guess from the extent of all the gas, the previous
// start, is 80 times too large), and given smoothing lengths are kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mpsph/sph/first_hsml.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/tree/tree.hpp"

using namespace mpsph;
using namespace mpsph::sph;

namespace {

// The guesses, then the converged smoothing lengths of the same particles (ratio guess / converged).
std::vector<double> guess_over_converged(ParticleStore& s, std::size_t* n_set = nullptr) {
  Params p;
  auto& h = s.get<double>(field::hsml);
  tree::Tree t;
  t.build({s.pos(), {}, {}, s.n_gas(), h});
  const std::size_t n = fill_missing_smoothing_lengths(t, h, p.des_num_ngb);
  if (n_set) *n_set = n;
  const std::vector<double> guess(h.begin(), h.end());
  t.update_hmax(h);
  compute_density(s, t, p, all_gas(s));
  std::vector<double> r(guess.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = guess[i] / h[i];
  return r;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}

void fill_box(ParticleStore& s, std::size_t n, double lx, double ly, double lz, unsigned seed) {
  s.reset({n, 0, 0, 0, 0, 0});
  s.add<double>(field::hsml, Family::Gas);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    s.pos()[k] = {lx * u(rng), ly * u(rng), lz * u(rng)};
    s.vel()[k] = {0, 0, 0};
    s.mass()[k] = 1.0 / double(n);
    s.id()[k] = 1 + k;
  }
}

}  // namespace

TEST(FirstSmoothingLength, UniformCubeGuessesAreWithinAFewTensOfPercent) {
  ParticleStore s;
  fill_box(s, 8000, 1, 1, 1, 3);
  std::size_t n = 0;
  const auto r = guess_over_converged(s, &n);
  EXPECT_EQ(n, 8000u);
  EXPECT_GT(quantile(r, 0.05), 0.7);
  EXPECT_LT(quantile(r, 0.95), 1.5);
}

TEST(FirstSmoothingLength, ThinSlabGuessesFollowTheSlabNotItsExtent) {
  // 20 x 20 x 0.2: the converged H (~0.7) is larger than the layer is thick
  ParticleStore s;
  fill_box(s, 8000, 20, 20, 0.2, 5);
  const auto r = guess_over_converged(s);
  EXPECT_GT(quantile(r, 0.05), 0.5);
  EXPECT_LT(quantile(r, 0.95), 2.0);
}

TEST(FirstSmoothingLength, GivenSmoothingLengthsAreKept) {
  ParticleStore s;
  fill_box(s, 1000, 1, 1, 1, 7);
  auto& h = s.get<double>(field::hsml);
  for (std::size_t i = 0; i < h.size(); i += 2) h[i] = 0.123;
  tree::Tree t;
  t.build({s.pos(), {}, {}, s.n_gas(), h});
  EXPECT_EQ(fill_missing_smoothing_lengths(t, h, 32), 500u);
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (i % 2 == 0) EXPECT_EQ(h[i], 0.123);
    else EXPECT_GT(h[i], 0.0);
  }
}

TEST(FirstSmoothingLength, ANestedClumpGetsItsOwnScale) {
  // 4000 particles in a unit cube and 4000 in a cube 100 times smaller at its
  // centre: one guess from the extent of all gas is 10x too large for the clump.
  ParticleStore s;
  fill_box(s, 8000, 1, 1, 1, 9);
  for (std::size_t k = 4000; k < 8000; ++k)
    for (double& x : s.pos()[k]) x = 0.495 + 0.01 * (x - 0.5) + 0.005;
  const auto r = guess_over_converged(s);
  std::vector<double> clump(r.begin() + 4000, r.end());
  EXPECT_GT(quantile(clump, 0.05), 0.5);
  EXPECT_LT(quantile(clump, 0.95), 2.0);
}
