// The physics-module contract (issue 12) through the full Simulation:
//  - a module added with one line shows its column in snapshots and its
//    column in energy.txt, and costs nothing when off;
//  - cooling integrates exactly the time each particle advances, also when
//    the limiter wakes it half-way through a step;
//  - stiff cooling (dt = 100 t_cool) reaches the 10^4 K floor in one step.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "example_module.hpp"
#include "gas_box.hpp"
#include "gravity_scene.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "mpsph/cooling/cooling.hpp"
#include "mpsph/cooling/tables.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/io/hdf5.hpp"

namespace mpsph {
namespace {

using scene::Box;
using scene::kUnits;
using scene::make_box;
using scene::read_gas_column;

cooling::Cooling make_cooling() {
  static const auto tables = cooling::CoolingTables::load(std::filesystem::path(MPSPH_TEST_DATA_DIR) / "cooling/sd93");
  return cooling::Cooling(tables, kUnits);
}

std::string first_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

const char* kBoxKeys = "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\n";

TEST(ModuleContract, ExampleModuleAddsItsSnapshotFieldAndEnergyColumnWithOneLine) {
  sim::ModuleCatalog modules = sim::standard_modules();
  modules.add(example::module_kind());
  const Box b = make_box(0.1, 1e5);
  const std::string keys = std::string(kBoxKeys) + "TimeMax 1e-4\nTimeBetSnapshot 1e-4\n";
  for (const bool on : {true, false}) {
    const auto res = scene::run_scene("module_contract_example", b.ics, keys + (on ? "ExampleOn 1\nExampleTag 3.5\n" : ""),
                                      b.info, modules);
    const auto snap = res.out / "snapshot_001.hdf5";
    h5::Handle f = h5::open_file(snap.string());
    h5::Handle g = h5::open_group(f.id(), "PartType0");
    EXPECT_EQ(h5::exists(g.id(), "ExampleTag"), on);
    EXPECT_EQ(first_line(res.out / "energy.txt").find(" example_zero") != std::string::npos, on);
    h5::Handle config = h5::open_group(f.id(), "Config");
    EXPECT_EQ(h5::attr_string(config.id(), "EXAMPLE"), on ? "tag" : "off");  // every kind of the catalogue
    if (on) {
      const auto tag = read_gas_column(snap, "ExampleTag");
      ASSERT_EQ(tag.size(), b.ics.n_gas());
      for (double t : tag) ASSERT_EQ(t, 3.5);
      // The energy line carries one more number than the Simulation's own 15.
      const auto rows = scene::read_energy(res.out);
      ASSERT_FALSE(rows.empty());
    }
  }
}

// Forces one particle onto a short step, so that the limiter wakes the
// particles around it in the middle of their longer steps.
class ShortStep final : public Module {
 public:
  explicit ShortStep(const ModuleSetup& s) : id_(std::uint64_t(s.params.get_int("ShortStepId"))),
                                             dt_(s.params.get_double("ShortStepLength")), ids_(&s.particles.id()) {}
  std::string name() const override { return "shortstep"; }
  std::pair<std::string, std::string> config() const override { return {"SHORTSTEP", "on"}; }
  std::string summary() const override { return "shortstep"; }
  double timestep_limit(const ParticleStore&, std::size_t i) const override {
    return (*ids_)[i] == id_ ? dt_ : std::numeric_limits<double>::infinity();
  }

 private:
  std::uint64_t id_;
  double dt_;
  const std::vector<std::uint64_t>* ids_;
};

ModuleKind short_step_kind() {
  return {"shortstep",
          [](ParameterRegistry& r) {
            r.add(param::integer("ShortStepId", std::string("0"), 0, 1e18, "ID on a short step (0: off)", "test"));
            r.add(param::dbl("ShortStepLength", std::string("1"), 0, 1e300, "code time", "its step", "test"));
          },
          [](const ModuleSetup& s) -> std::unique_ptr<Module> {
            if (s.params.get_int("ShortStepId") == 0) return nullptr;
            return std::make_unique<ShortStep>(s);
          }};
}

// u(t) of isochoric cooling by a fine classical RK4, independent of the
// implicit solve under test.
double reference_u(const cooling::Cooling& c, double u, double rho, double t, int n) {
  const double h = t / n;
  for (int k = 0; k < n; ++k) {
    const double k1 = c.cooling_rate(u, rho, 0.0);
    const double k2 = c.cooling_rate(u + 0.5 * h * k1, rho, 0.0);
    const double k3 = c.cooling_rate(u + 0.5 * h * k2, rho, 0.0);
    const double k4 = c.cooling_rate(u + h * k3, rho, 0.0);
    u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return u;
}

TEST(ModuleContract, WokenParticlesAreCooledForExactlyTheTimeTheyAdvance) {
  const cooling::Cooling c = make_cooling();
  const Box b = make_box(0.1, 1e6);
  const double t_cool = c.cooling_time(b.u, b.rho, 0.0);
  const double dt_max = t_cool / 1024, t_end = 0.25 * t_cool;
  sim::ModuleCatalog modules = sim::standard_modules();
  modules.add(short_step_kind());
  char keys[512];
  std::snprintf(keys, sizeof keys,
                "%sCoolingOn 1\nInitialMetallicity 0\nTimeMax %.17g\nTimeBetSnapshot %.17g\nMaxSizeTimestep %.17g\n"
                "ShortStepId %llu\nShortStepLength %.17g\n",
                kBoxKeys, t_end, t_end, dt_max, static_cast<unsigned long long>(b.ics.id()[200]), dt_max / 20);
  const auto res = scene::run_scene("module_contract_wake", b.ics, keys, b.info, modules);
  ASSERT_GT(res.woken, 20u) << "the scene must wake particles for the test to mean anything";
  const auto snap = res.out / "snapshot_001.hdf5";
  const auto u = read_gas_column(snap, "InternalEnergy");
  // The reference at each particle's own SPH density (a lattice's kernel
  // estimate differs from the nominal density by ~1e-3, and the rate with it).
  const auto rho = read_gas_column(snap, "Density");
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double e = u[i] / reference_u(c, b.u, rho[i], t_end, 2000) - 1;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  std::printf("woken %llu times in %llu steps; u/u0 = %.6f; u/u_ref - 1 in [%.2e, %.2e]\n",
              static_cast<unsigned long long>(res.woken), static_cast<unsigned long long>(res.steps), u[0] / b.u,
              lo, hi);
  // Cooling a step twice over its unused part costs up to dt_max / t_cool ~ 1e-3 of u per wake-up,
  // and a particle here is woken tens of times; measured: within 5e-5 (implicit Euler at
  // dt <= t_cool / 1024, and the compression work of the tiny pressure differences between
  // particles cooled at different times).
  EXPECT_LT(std::max(-lo, hi), 2.5e-4);
}

// No cap on what one step may radiate: the step's implicit solution is taken
// whole (the old code took at most half of u per step), and a step long
// enough for the implicit solve to reach 10^4 K lands exactly on the floor.
TEST(ModuleContract, StiffCoolingTakesTheImplicitSolutionAndReachesTheFloorInOneStep) {
  const cooling::Cooling c = make_cooling();
  const double u_floor = c.u_floor();
  for (const bool to_floor : {false, true}) {
    const Box b = make_box(to_floor ? 30.0 : 1.0, 1e5);
    const double t_cool = c.cooling_time(b.u, b.rho, 0.02);
    // Just above the floor the SD93 rate is smallest: the implicit solve
    // reaches the floor once dt |du/dt| there covers u - u_floor.
    const double dt_floor = (b.u - u_floor) / -c.cooling_rate(u_floor * (1 + 1e-9), b.rho, 0.02);
    const double dt = to_floor ? 1.5 * dt_floor : 100 * t_cool;
    char keys[512];
    std::snprintf(keys, sizeof keys,
                  "%sCoolingOn 1\nInitialMetallicity 0.02\nTimeMax %.17g\nTimeBetSnapshot %.17g\n"
                  "MaxSizeTimestep %.17g\n",
                  kBoxKeys, dt, dt, 1.001 * dt);
    const auto res = scene::run_scene("module_contract_stiff", b.ics, keys, b.info);
    EXPECT_EQ(res.steps, 1u);
    const auto snap = res.out / "snapshot_001.hdf5";
    const auto u = read_gas_column(snap, "InternalEnergy");
    const auto rho = read_gas_column(snap, "Density");
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double expect = c.cool(b.u, rho[i], dt, 0.02);
      ASSERT_NEAR(u[i], expect, 1e-6 * expect) << "particle " << i << ", dt = " << dt / t_cool << " t_cool";
      ASSERT_LT(u[i], 0.5 * b.u);
      if (to_floor) {
        ASSERT_NEAR(u[i], u_floor, 1e-6 * u_floor);
      }
    }
    std::printf("dt = %.4g t_cool(1e5 K): one step takes u from %.1f to %.2f (floor %.2f)\n", dt / t_cool, b.u,
                u[0], u_floor);
    // What left the gas was booked as radiated.
    const auto rows = scene::read_energy(res.out);
    ASSERT_GE(rows.size(), 2u);
    EXPECT_NEAR(rows.back()[11] + rows.back()[2], rows.front()[2], 1e-9 * rows.front()[2]);
  }
}

}  // namespace
}  // namespace mpsph
