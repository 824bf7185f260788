// A uniform periodic box of hot gas cooling radiatively through the full
// Simulation (issue 7): total energy + radiated is conserved to round-off at
// every step, no particle goes below the 10^4 K floor, and (issue 20) the
// thermal energy follows an independent integration of the cooling ODE, so
// that wrong rates fail the test, not only a broken energy ledger.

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
      // The history against RK4 on du/dt = -Lambda(u, rho, Z)/rho at the box's
      // SPH density (a static lattice: nothing else changes u), compared in
      // time: for each energy.txt line, when the reference reaches the same
      // u. Implicit steps of dt_max lag by about a step; a rate off by a
      // factor f moves every crossing by (1 - 1/f) of its time.
      const auto& rho = b.end.get<double>("Density");
      double m = 0, rho_mean = 0;
      for (std::size_t i = 0; i < b.end.n_gas(); ++i) {
        m += b.end.mass()[i];
        rho_mean += rho[i] / double(b.end.n_gas());
      }
      std::vector<double> t_ref{b.rows.front()[0]}, u_ref{b.rows.front()[2] / m};
      const double h = 1e-6;
      while (u_ref.back() > 1.2 * cool.u_floor() && t_ref.back() < b.rows.back()[0]) {
        const double uu = u_ref.back();
        const double k1 = cool.cooling_rate(uu, rho_mean, z);
        const double k2 = cool.cooling_rate(uu + 0.5 * h * k1, rho_mean, z);
        const double k3 = cool.cooling_rate(uu + 0.5 * h * k2, rho_mean, z);
        const double k4 = cool.cooling_rate(uu + h * k3, rho_mean, z);
        u_ref.push_back(uu + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
        t_ref.push_back(t_ref.back() + h);
      }
      double worst_lag = 0;
      int compared = 0;
      for (const auto& r : b.rows) {
        const double us = r[2] / m;
        if (us < 1.5 * cool.u_floor()) break;
        std::size_t k = 0;
        while (k + 1 < u_ref.size() && u_ref[k + 1] > us) ++k;
        if (k + 1 >= u_ref.size()) break;
        const double tc = t_ref[k] + (u_ref[k] - us) / (u_ref[k] - u_ref[k + 1]) * h;
        worst_lag = std::max(worst_lag, std::abs(tc - r[0]));
        ++compared;
      }
      const double t_half = t_ref.back();
      std::printf("  history vs RK4: worst time lag %.3e over %d lines (dt_max %.0e, reference reaches 1.2 u_floor "
                  "at t = %.3e)\n", worst_lag, compared, dt_max, t_half);
      // Only the metal-free box with short steps has enough energy.txt lines
      // (every 5e-4) on the way down; measured lag 6.4e-5 (commit 3700087+),
      // bound a step and a half plus 2 % of the cooling time (4.2e-4), while a
      // 10 % rate error would lag by ~1e-3.
      if (z == 0.0 && dt_max < 1e-3) {
        ASSERT_GE(compared, 10);
        EXPECT_LT(worst_lag, 1.5 * dt_max + 0.02 * t_half);
      }
    }
  }
}

}  // namespace
}  // namespace mpsph
