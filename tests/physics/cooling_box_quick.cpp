// A uniform periodic box of hot gas cooling radiatively through the full
// Simulation (issue 7): total energy + radiated is conserved to round-off at
// every step, and no particle goes below the 10^4 K floor.

#include <gtest/gtest.h>

#include <cmath>

#include "gravity_scene.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "mpsph/cooling/cooling.hpp"
#include "mpsph/cooling/tables.hpp"
#include "mpsph/core/constants.hpp"

namespace mpsph {
namespace {

struct CoolingBox {
  scene::SceneResult res;
  std::vector<scene::EnergyRow> rows;
  ParticleStore end;
};

// n_H = 0.1 cm^-3 at T = 1e6 K, h = 0.7 units (kpc/h, 1e10 Msun/h, km/s): the
// cooling time is ~ 1 Myr, so a run of ~ 20 Myr passes through the whole
// curve down to the floor.
CoolingBox run_box(const std::string& name, double metallicity, double dt_max) {
  const Units units{3.085678e21, 1.989e43, 1e5, 0.7};
  const double nh = 0.1;
  const double rho_cgs = nh * constants::proton_mass_g / constants::hydrogen_mass_fraction;
  ics::LatticeOptions opt;
  opt.n_per_side = 8;
  opt.box = 1.0;
  opt.density = rho_cgs / (units.density_cgs() * units.hubble * units.hubble);
  // pressure for u(T = 1e6 K) with the ionised mean molecular weight
  const double u = units.u_from_temperature(1e6, constants::mu_ionised);
  opt.pressure = constants::gamma_minus_1 * opt.density * u;
  ParticleStore s;
  ics::to_store(ics::make_lattice(opt), s);
  io::SnapshotInfo info;
  info.units = units;
  info.box_size = opt.box;
  char keys[512];
  std::snprintf(keys, sizeof keys,
                "GravityOn 0\nBoxSize 1\nHubbleParam 0.7\nCoolingOn 1\nInitialMetallicity %g\nTimeMax 0.03\n"
                "TimeBetSnapshot 0.03\nTimeBetStatistics 0.0005\nMaxSizeTimestep %g\nSofteningComovingClass0 0.01\n",
                metallicity, dt_max);
  CoolingBox b;
  b.res = scene::run_scene(name, s, keys, info);
  b.rows = scene::read_energy(b.res.out);
  scene::read_last_snapshot(b.res.out, b.end);
  return b;
}

TEST(CoolingBox, TotalPlusRadiatedIsConservedAndNothingCrossesTheFloor) {
  for (double z : {0.0, 0.02}) {
    for (double dt_max : {1e-4, 1e-2}) {
      const auto b = run_box("cooling_box", z, dt_max);
      ASSERT_GE(b.rows.size(), 50u);
      const double e0 = b.rows.front()[12];
      double worst = 0;
      for (const auto& r : b.rows) worst = std::max(worst, std::abs(r[12] / e0 - 1));
      const double radiated = b.rows.back()[11];
      const double thermal0 = b.rows.front()[2];
      std::printf("cooling box Z=%g dt_max=%g: %llu steps, radiated %.4f of the initial thermal energy, "
                  "max |d(E+radiated)/E| = %.2e\n",
                  z, dt_max, static_cast<unsigned long long>(b.res.steps), radiated / thermal0, worst);
      EXPECT_LT(worst, 1e-12);
      EXPECT_GT(radiated, 0.9 * thermal0 * (1 - 1e4 / 1e6 * 0.5));  // cooled essentially to the floor
      // The floor: T >= 1e4 K with the table's own mean molecular weight (to the
      // float32 precision of the snapshot's InternalEnergy).
      const Units units{3.085678e21, 1.989e43, 1e5, 0.7};
      const auto tables = cooling::CoolingTables::load(std::filesystem::path(MPSPH_TEST_DATA_DIR) / "cooling/sd93");
      const cooling::Cooling cool(tables, units);
      const auto& u = b.end.get<double>("InternalEnergy");
      for (std::size_t i = 0; i < b.end.n_gas(); ++i)
        ASSERT_GE(cool.temperature(u[i]), 1e4 * (1 - 1e-6)) << "particle " << i;
      EXPECT_LT(cool.temperature(u[0]), 1.5e4);
    }
  }
}

}  // namespace
}  // namespace mpsph
