// Extreme entropy contrast (issue 21 item 4): one particle 10^10 times
// hotter than the cold gas around it, with multiphase decoupling on — the
// state supernova heating creates. Every cold neighbour is decoupled from
// it, so it has no coupled neighbour at all; it must not stop the run
// ("found no neighbours (smoothing length runs away)" before), but count all
// its neighbours (sph::kDecoupledGrowthLimit, docs/model.md).

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace mpsph
