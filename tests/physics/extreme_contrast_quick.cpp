// Extreme entropy contrast (issue 21 item 4): one particle 10^10 times
// hotter than the cold gas around it, with multiphase decoupling on — the
// state supernova heating creates. Every cold neighbour is decoupled from
// it, so it has no coupled neighbour at all; it must not stop the run
// ("found no neighbours (smoothing length runs away)" before), but count all
// its neighbours (sph::kDecoupledGrowthLimit, docs/model.md).

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <set>
#include <vector>
#include <string>

#include "gas_box.hpp"
#include "gravity_scene.hpp"

namespace mpsph {
namespace {

TEST(ExtremeContrast, HotParticleAmongColdGasRunsWithDecoupling) {
  scene::Box b = scene::make_box(0.1, 1e4);
  auto& u = b.ics.get<double>("InternalEnergy");
  const std::size_t hot = 219;  // an inner lattice site
  u[hot] *= 1e10;
  const std::string keys =
      "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\nDecouplingOn 1\n"
      "TimeMax 2e-6\nTimeBetSnapshot 2e-6\n";
  auto live = scene::start_scene("extreme_contrast", b.ics, keys, b.info);
  ASSERT_NO_THROW(live.sim->run());
  const ParticleStore& s = live.sim->particles();
  const auto& h = s.get<double>("SmoothingLength");
  const auto& rho = s.get<double>("Density");
  const auto& a = s.get<double>("Entropy");
  double h_cold_max = 0;
  std::size_t i_hot = s.n_gas();
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    ASSERT_TRUE(std::isfinite(h[i]) && std::isfinite(rho[i]) && std::isfinite(a[i]) && a[i] > 0) << i;
    if (s.id()[i] == b.ics.id()[hot]) i_hot = i;
    else h_cold_max = std::max(h_cold_max, h[i]);
  }
  ASSERT_LT(i_hot, s.n_gas());
  // It found its neighbours nearby (not the whole box) and has a density like the cold gas's.
  EXPECT_LT(h[i_hot], 2 * h_cold_max);
  EXPECT_NEAR(rho[i_hot] / b.rho, 1.0, 0.2);
  EXPECT_TRUE(live.sim->finished());
  // Its Courant step follows its own sound speed although it has no coupled
  // pair (H / c = 2.5e-7 here): several steps, not one of 2e-6.
  EXPECT_GE(live.sim->steps(), 5u);
}

// A clump of 20 such particles around one that received 17 times its mass
// in ejecta (supernova ejecta go to a star's few hot neighbours): the heavy
// one wants DesNumNgb times its own mass inside its kernel, and its 19
// coupled neighbours hold far less at any H, though more than the
// DesNumNgb/4 of the rule's first form. Its h iteration searched the whole
// box and stopped the run ("smoothing length runs away": a 40 000 + 40 000
// F12-0.5 with IC seed 2, H = 18195, 27 coupled neighbours, 17.4 times the
// mean gas mass). Now it counts everyone too.
TEST(ExtremeContrast, HeavyHotParticleInASmallHotClumpRunsWithDecoupling) {
  constexpr double kHeavy = 12.0;  // 19 coupled neighbours of 1 m hold < DesNumNgb x 12 m at any H
  scene::Box b = scene::make_box(0.1, 1e4, 10.0, 12);
  auto& u = b.ics.get<double>("InternalEnergy");
  const auto& x = b.ics.pos();
  const auto d2 = [&](std::size_t i) {
    double s2 = 0;
    for (int k = 0; k < 3; ++k) s2 += (x[i][k] - 5.0) * (x[i][k] - 5.0);
    return s2;
  };
  std::vector<std::size_t> order(b.ics.n_gas());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return d2(i) < d2(j); });
  constexpr std::size_t kClump = 20;
  for (std::size_t k = 0; k < kClump; ++k) u[order[k]] *= 1e10;
  b.ics.mass()[order[0]] *= kHeavy;
  b.info.box_size = 0;  // (isolated: no periodic images to complete a kernel)
  const std::string keys =
      "GravityOn 0\nBoxSize 0\nHubbleParam 0.7\nSofteningComovingClass0 0.01\nDecouplingOn 1\n"
      "TimeMax 2e-6\nTimeBetSnapshot 2e-6\n";
  auto live = scene::start_scene("extreme_contrast_clump", b.ics, keys, b.info);
  ASSERT_NO_THROW(live.sim->run());
  EXPECT_TRUE(live.sim->finished());
  const ParticleStore& s = live.sim->particles();
  const auto& h = s.get<double>("SmoothingLength");
  const auto& rho = s.get<double>("Density");
  std::set<std::uint64_t> hot_ids;
  for (std::size_t k = 1; k < kClump; ++k) hot_ids.insert(b.ics.id()[order[k]]);
  double h_cold_max = 0, h_hot_max = 0, h_heavy = 0, rho_heavy = 0;
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    ASSERT_TRUE(std::isfinite(h[i]) && std::isfinite(rho[i]) && rho[i] > 0) << i;
    if (s.id()[i] == b.ics.id()[order[0]]) {
      h_heavy = h[i];
      rho_heavy = rho[i];
      continue;
    }
    double& m = hot_ids.count(s.id()[i]) ? h_hot_max : h_cold_max;
    m = std::max(m, h[i]);
  }
  std::printf("clump: h heavy %.4g (rho / box %.3g), other hot max %.4g, cold max %.4g, %llu steps\n", h_heavy,
              rho_heavy / b.rho, h_hot_max, h_cold_max, static_cast<unsigned long long>(live.sim->steps()));
  // The call whose H would have run away counts everyone; later calls start
  // from that H and find enough coupled mass within 100x of it: measured
  // H = 3.6 times the cold gas's (before: H = 34 470 and the run stopped).
  EXPECT_GT(h_heavy, 1.5 * h_cold_max);
  EXPECT_LT(h_heavy, 5.0 * h_cold_max);
  EXPECT_LT(h_hot_max, 3.0 * h_cold_max);
}

// The same particle without decoupling: a point explosion with a contrast of
// 10^10 (issue 21 item 4 found +3 % in total energy by t = 0.02 in its scene,
// also with MaxSizeTimestep 1e-5). The gain is the integration error of the
// two tolerances, as in the Sedov blast (sedov_quick.cpp): to t = 0.002,
// +8.4 % with the production CourantFac 0.15 and MaxNumNgbDeviation 2, +5.6 %
// with CourantFac 0.075, +2.3 % with the neighbour number held to +-0.01,
// +0.9 % with both (docs/model.md). MaxSizeTimestep does not enter: every
// step here is Courant-limited (2.5e-7 at the start). Bounded at t = 2e-4,
// where the production run is at +9.7 % and the tight one at +1.2 %.
double explosion_energy_error(const std::string& name, const std::string& tolerances) {
  scene::Box b = scene::make_box(0.1, 1e4);
  b.ics.get<double>("InternalEnergy")[219] *= 1e10;
  const auto res = scene::run_scene(name, b.ics,
                                    "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\n"
                                    "TimeMax 2e-4\nTimeBetSnapshot 1e-4\nTimeBetStatistics 5e-5\n" + tolerances,
                                    b.info);
  const auto rows = scene::read_energy(res.out);
  const double e0 = rows.front()[12], e1 = rows.back()[12];  // total + radiated
  std::printf("%s: %llu steps, d(total + radiated)/E0 = %+.4f\n", name.c_str(),
              static_cast<unsigned long long>(res.steps), (e1 - e0) / e0);
  return (e1 - e0) / e0;
}

TEST(ExtremeContrast, HotParticleWithoutDecouplingGainsOnlyTheTolerancesEnergyError) {
  const double production = explosion_energy_error("extreme_contrast_production", "");
  const double tight =
      explosion_energy_error("extreme_contrast_tight", "CourantFac 0.075\nMaxNumNgbDeviation 0.01\n");
  // Bounds: the measurements + ~25 %; the error must fall at least 5x when
  // both tolerances tighten (measured 7.9x), so a tolerance-independent
  // error (an unpaired force, a wrong kick) of more than 2 % fails.
  EXPECT_GT(production, 0.0);
  EXPECT_LT(production, 0.12);
  EXPECT_LT(std::abs(tight), 0.02);
  EXPECT_LT(std::abs(tight), production / 5);
}

}  // namespace
}  // namespace mpsph
