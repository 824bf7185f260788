// Star formation and chemical enrichment through the full Simulation
// (issue 13), in static periodic gas boxes with gravity off:
//  - the gas density follows the analytic depletion of
//    d rho_g/dt = -c rho_g / tau_dyn(rho_g) within 3 Poisson deviations;
//  - no star forms below rho* or above T*;
//  - a closed box conserves mass and every species (present = initial +
//    produced) to round-off, with metallicities never negative, and its
//    energy.txt books where its energy went;
//  - SNIa come at their delay after birth and not before;
//  - enriched gas cools at the table of its own metallicity;
//  - broken yield tables and bad parameters stop with file:line errors.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gas_box.hpp"
#include "gravity_scene.hpp"
#include "mpsph/chemistry/module.hpp"
#include "mpsph/cooling/cooling.hpp"
#include "mpsph/cooling/tables.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph {
namespace {

using scene::Box;
using scene::kUnits;
using scene::make_box;

constexpr double kRhoStarCgs = 7e-26;
// n_H of gas at `factor` x rho* (X_H = 0.76).
double nh_at(double factor) { return factor * kRhoStarCgs * constants::hydrogen_mass_fraction / constants::proton_mass_g; }

const char* kBoxKeys = "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\n";

double tau_dyn(double rho) { return 1.0 / std::sqrt(4 * M_PI * kUnits.G() * rho); }

TEST(StarFormation, GasDensityFollowsTheAnalyticDepletion) {
  const Box b = make_box(nh_at(10), 1e4);
  const double c = 0.1, tau = tau_dyn(b.rho);
  const double t1 = 4 * tau, t2 = 10 * tau;
  char keys[512];
  std::snprintf(keys, sizeof keys,
                "%sStarFormationOn 1\nStarFormationConvergentFlow 0\nStarFormationEfficiency %g\n"
                "TimeMax %.17g\nOutputListOn 0\nTimeOfFirstSnapshot %.17g\nTimeBetSnapshot %.17g\nMaxSizeTimestep %.17g\n",
                kBoxKeys, c, t2, t1, t2 - t1, tau / 20);
  const auto res = scene::run_scene("sf_depletion", b.ics, keys, b.info);
  const double m_gas0 = b.rho * 1000.0;  // box volume 10^3
  const double m_star = m_gas0 / double(b.ics.n_gas()) / 2;  // N_g = 2
  int k = 0;
  for (const double t : {t1, t2}) {
    ParticleStore s;
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%03d.hdf5", k++);
    io::read_snapshot(res.out / name, s);
    double formed = 0;
    for (std::size_t i = s.star_begin(); i < s.size(); ++i) formed += s.mass()[i];
    const double expect = m_gas0 * (1 - std::pow(1 + c * t / (2 * tau), -2));
    const double sigma = m_star * std::sqrt(expect / m_star);
    std::printf("t = %.2f tau_dyn: stellar mass %.5f, analytic %.5f (sigma %.5f), %zu stars\n", t / tau, formed, expect,
                sigma, s.n_star());
    EXPECT_LT(std::abs(formed - expect), 3 * sigma) << "t = " << t / tau << " tau_dyn";
    // IDs stay unique with the spawned stars.
    std::set<std::uint64_t> ids(s.id().begin(), s.id().end());
    EXPECT_EQ(ids.size(), s.size());
  }
}

TEST(StarFormation, NoStarsBelowTheDensityOrAboveTheTemperatureThreshold) {
  for (const auto& [factor, T] : {std::pair{0.5, 1e4}, std::pair{10.0, 5e4}}) {
    const Box b = make_box(nh_at(factor), T);
    const double tau = tau_dyn(b.rho);
    char keys[512];
    std::snprintf(keys, sizeof keys,
                  "%sStarFormationOn 1\nStarFormationConvergentFlow 0\nTimeMax %.17g\nTimeBetSnapshot %.17g\n"
                  "MaxSizeTimestep %.17g\n",
                  kBoxKeys, 10 * tau, 10 * tau, tau / 20);
    const auto res = scene::run_scene("sf_thresholds", b.ics, keys, b.info);
    const auto sfr = scene::read_log(res.out / "sfr.txt");
    ASSERT_FALSE(sfr.at("stellar_mass_formed").empty());
    EXPECT_EQ(sfr.at("stellar_mass_formed").back(), 0.0) << "rho = " << factor << " rho*, T = " << T;
    ParticleStore s;
    io::read_snapshot(res.out / "snapshot_001.hdf5", s);
    EXPECT_EQ(s.n_star(), 0u);
  }
}

// The depletion box with enrichment and SNIa delays short enough to happen.
scene::LiveScene enriched_box(const std::string& name, double delay_min_gyr, double delay_max_gyr) {
  const Box b = make_box(nh_at(10), 1e4);
  const double tau = tau_dyn(b.rho);
  char keys[768];
  std::snprintf(keys, sizeof keys,
                "%sStarFormationOn 1\nStarFormationConvergentFlow 0\nChemistryOn 1\nChemistrySNIaDelayMin %g\n"
                "ChemistrySNIaDelayMax %g\nTimeMax %.17g\nTimeBetSnapshot %.17g\nMaxSizeTimestep %.17g\n",
                kBoxKeys, delay_min_gyr, delay_max_gyr, 10 * tau, 10 * tau, tau / 20);
  auto live = scene::start_scene(name, b.ics, keys, b.info);
  live.sim->run();
  return live;
}

TEST(Enrichment, ClosedBoxConservesMassAndEverySpecies) {
  const Box b = make_box(nh_at(10), 1e4);
  // as the run read it: the IC file stores h-free masses (m / h) in float32, read back x h
  const double h = scene::kUnits.hubble;
  double m0 = 0;
  for (double m : b.ics.mass()) m0 += double(float(m / std::pow(h, 1.0))) * std::pow(h, 1.0);
  auto live = enriched_box("enrich_closed", 0.01, 0.05);
  const ParticleStore& s = live.sim->particles();
  const chemistry::ChemistryModule* chem = nullptr;
  for (const auto& m : live.sim->modules())
    if (auto* c = dynamic_cast<const chemistry::ChemistryModule*>(m.get())) chem = c;
  ASSERT_NE(chem, nullptr);
  ASSERT_GT(s.n_star(), 0u);
  double mass = 0;
  chemistry::Composition present{};
  for (std::size_t i = 0; i < s.size(); ++i) {
    mass += s.mass()[i];
    for (int k = 0; k < chemistry::kNumSpecies; ++k) {
      const std::string name = std::string(k == chemistry::species::S || k == chemistry::species::Ca ||
                                                    k == chemistry::species::Other
                                                ? "ElementAbundanceExtra/"
                                                : "ElementAbundance/") +
                               std::string(chemistry::kNames[std::size_t(k)]);
      const double x = i < s.n_gas() ? s.get<double>(name)[i] : s.get<double>("Star" + name)[i - s.star_begin()];
      present[std::size_t(k)] += s.mass()[i] * x;
      ASSERT_GE(x, 0.0) << name << " of particle " << i;
    }
  }
  EXPECT_NEAR(mass, m0, 1e-13 * m0);
  const auto& produced = chem->produced();
  for (int k = 0; k < chemistry::kNumSpecies; ++k) {
    const double initial = k == chemistry::species::H ? constants::hydrogen_mass_fraction * m0
                           : k == chemistry::species::He ? constants::helium_mass_fraction * m0
                                                          : 0.0;
    EXPECT_NEAR(present[std::size_t(k)], initial + produced[std::size_t(k)], 1e-12 * m0)
        << chemistry::kNames[std::size_t(k)];
  }
  // Metals were made and reached the gas; Metallicity is the gas's metal sum, never negative.
  EXPECT_GT(produced[chemistry::species::Fe], 0.0);
  EXPECT_GT(produced[chemistry::species::O], 0.0);
  const auto& z = s.get<double>("Metallicity");
  double z_max = 0;
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    ASSERT_GE(z[i], 0.0);
    z_max = std::max(z_max, z[i]);
  }
  EXPECT_GT(z_max, 0.0);
  std::printf("closed box: %zu stars, metals produced %.4e (Fe %.4e) of mass %.4f, max gas Z %.4f\n", s.n_star(),
              chemistry::metal_mass(produced), produced[chemistry::species::Fe], m0, z_max);
  // Momentum: the ejecta carry the stars' momentum to the gas; what moves
  // (gas pushed around the holes star formation leaves) moves with zero total,
  // to the level at which individual time steps conserve it (pairs kicked
  // over different steps).
  Vec3 p{};
  double p_abs = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      p[d] += s.mass()[i] * s.vel()[i][d];
      p_abs += std::abs(s.mass()[i] * s.vel()[i][d]);
    }
  ASSERT_GT(p_abs, 0.0);
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(p[d]), 1e-4 * p_abs) << "momentum component " << d;
  // Energy: no cooling, so the thermal energy that leaves with the gas turned
  // into stars (and comes back with the ejecta) is what energy.txt books as
  // mass_exchange, and the rest is the density renewal of the gas around the
  // holes, as in any run. Measured (this scene): drift -312.3, booked
  // -200.7 - 112.8, the remainder +1.2 (0.4 % of the drift); without the
  // mass exchange the books would miss by 64 %.
  const auto en = scene::read_log(live.out / "energy.txt");
  const auto& total = en.at("total");
  const double exchanged = en.at("mass_exchange").back(), drift = total.back() - total.front();
  std::printf("closed box energy: total %.6e -> %.6e (%+.4e), mass exchange %+.4e, kinetic %.3e, radiated %.4e, "
              "renewal %.4e\n", total.front(), total.back(), drift, exchanged, en.at("kinetic").back(),
              en.at("radiated").back(), en.at("density_renewal").back());
  EXPECT_EQ(en.at("radiated").back(), 0.0);
  EXPECT_LT(exchanged, -0.3 * std::abs(drift));
  EXPECT_NEAR(drift, exchanged + en.at("density_renewal").back(), 0.01 * std::abs(drift));
}

TEST(Enrichment, SNIaComeAtTheirDelayAfterBirthAndNotBefore) {
  const double delay_gyr = 0.05;
  auto live = enriched_box("enrich_snia", delay_gyr, delay_gyr);
  const double delay = delay_gyr * constants::seconds_per_gyr / kUnits.time_to_s(1.0);
  const auto sfr = scene::read_log(live.out / "sfr.txt");
  const auto& t = sfr.at("time");
  const auto& n2 = sfr.at("snii_events");
  const auto& n1a = sfr.at("snia_events");
  std::vector<double> cum2(t.size()), cum1a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    cum2[i] = (i ? cum2[i - 1] : 0) + n2[i];
    cum1a[i] = (i ? cum1a[i - 1] : 0) + n1a[i];
  }
  auto cum2_at = [&](double when) {  // SNII up to time `when`
    double c = 0;
    for (std::size_t i = 0; i < t.size() && t[i] <= when; ++i) c = cum2[i];
    return c;
  };
  ASSERT_GT(cum1a.back(), 0.0) << "the run must reach the first SNIa";
  for (std::size_t i = 0; i < t.size(); ++i) {
    // not before: every SNIa so far belongs to a star born at least `delay` ago
    // (sfr.txt prints 9 digits; one star's events are ~1e-3 of these sums)
    EXPECT_LE(cum1a[i], 0.3 * cum2_at(t[i] - delay) * (1 + 1e-6) + 1e-9) << "t = " << t[i];
    // and at its time, to the module's resolution of 1e-2 of the delay
    EXPECT_GE(cum1a[i], 0.3 * cum2_at(t[i] - delay * (1 + 1.001e-2)) * (1 - 1e-6) - 1e-9) << "t = " << t[i];
  }
}

TEST(Enrichment, EnrichedGasCoolsAtTheTableOfItsMetallicity) {
  const auto tables = cooling::CoolingTables::load(std::filesystem::path(MPSPH_TEST_DATA_DIR) / "cooling/sd93");
  const cooling::Cooling cool(tables, kUnits);
  const Box b = make_box(0.1, 1e6);
  const double t_cool = cool.cooling_time(b.u, b.rho, 0.02);
  const double dt = 0.1 * t_cool;
  char keys[512];
  std::snprintf(keys, sizeof keys,
                "%sCoolingOn 1\nChemistryOn 1\nInitialMetallicity 0.02\nTimeMax %.17g\nTimeBetSnapshot %.17g\n"
                "MaxSizeTimestep %.17g\n",
                kBoxKeys, dt, dt, 1.001 * dt);
  auto live = scene::start_scene("enrich_cooling", b.ics, keys, b.info);
  live.sim->run();
  const ParticleStore& s = live.sim->particles();
  const auto& z = s.get<double>("Metallicity");
  const auto& rho = s.get<double>("Density");
  const auto& u = s.get<double>("InternalEnergy");
  const double u0 = double(float(b.u));  // as the run read it: the IC file stores float32
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    double metals = 0;
    for (int k = chemistry::species::C; k < chemistry::kNumSpecies; ++k) {
      const bool extra = k == chemistry::species::S || k == chemistry::species::Ca || k == chemistry::species::Other;
      metals += s.get<double>(std::string(extra ? "ElementAbundanceExtra/" : "ElementAbundance/") +
                              std::string(chemistry::kNames[std::size_t(k)]))[i];
    }
    ASSERT_NEAR(z[i], metals, 1e-15);  // the cooling reads the chemistry's metal sum
    ASSERT_NEAR(z[i], 0.02, 1e-15);
    ASSERT_NEAR(u[i], cool.cool(u0, rho[i], dt, 0.02), 1e-12 * u0) << "particle " << i;
  }
  // ... and that is not the metal-free answer.
  EXPECT_LT(u[0], cool.cool(u0, rho[0], dt, 0.0) * (1 - 1e-3));
}

TEST(Enrichment, BrokenYieldTableAndBadParametersNameFileAndLine) {
  namespace fs = std::filesystem;
  const fs::path dir = scene::scene_dir("broken_yields") / "yields";
  fs::create_directories(dir);
  for (const char* f : {"snii_ww95.txt", "snia_w7.txt", "solar_ag89.txt"})
    fs::copy_file(fs::path(MPSPH_TEST_DATA_DIR) / "yields" / f, dir / f);
  // Line 20 of the SNII table: a letter in a number.
  {
    std::ifstream in(dir / "snii_ww95.txt");
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_GT(lines.size(), 25u);
    const auto at = lines[19].find("E+0");
    ASSERT_NE(at, std::string::npos);
    lines[19][at] = 'X';
    std::ofstream out(dir / "snii_ww95.txt");
    for (const auto& l : lines) out << l << '\n';
  }
  const Box b = make_box(nh_at(10), 1e4);
  const std::string keys = std::string(kBoxKeys) + "ChemistryOn 1\nTimeMax 0.01\nYieldTableDir " + dir.string() + "\n";
  try {
    auto live = scene::start_scene("broken_yields_run", b.ics, keys, b.info);
    ADD_FAILURE() << "a broken yield table was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("snii_ww95.txt:20"), std::string::npos) << e.what();
  }
  // Parameters out of range: every problem as file:line: Key.
  const sim::ModuleCatalog& mods = sim::standard_modules();
  const ParameterRegistry reg = sim::build_parameter_registry(mods);
  try {
    (void)ParameterSet::parse_text("InitCondFile x\nOutputDir y\nTimeMax 1\nStarFormationEfficiency 2\n"
                                   "StarFormationGenerations 0\n", "bad.param", reg);
    ADD_FAILURE() << "out-of-range star-formation parameters were accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.param:4: StarFormationEfficiency"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.param:5: StarFormationGenerations"), std::string::npos) << m;
  }
  // Stars need a softening when gravity is on.
  try {
    auto live = scene::start_scene("sf_no_star_softening", make_box(nh_at(10), 1e4, 10.0, 4).ics,
                                   "BoxSize 0\nGravityOn 1\nStarFormationOn 1\nTimeMax 0.01\nSofteningComovingClass0 0.1\n"
                                   "SofteningComovingClass1 0.1\n",
                                   io::SnapshotInfo{});
    ADD_FAILURE() << "star formation without a star softening was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SofteningComovingClass4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpsph
