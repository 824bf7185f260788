// Supernova energy feedback through the full Simulation (issue 14,
// physics.md §8), gravity off:
//  - a point explosion from one star with eps_h = 1 in a uniform hot medium
//    follows the Sedov-Taylor radius, and the run conserves
//    E_total - injected;
//  - a two-phase box (a cold dense slab in hot diffuse gas) with a
//    starburst: reservoirs fill, particles are promoted, promoted particles
//    end hot and move away from the slab; feedback.txt's two identities hold
//    to round-off; with eps_c = 0 no reservoir ever fills; in standard SPH
//    the box conserves E_total - injected;
//  - bad parameters stop with file:line errors.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "gas_box.hpp"
#include "gravity_scene.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/feedback/module.hpp"
#include "sedov_scene.hpp"

namespace mpsph {
namespace {

using scene::kUnits;
using scene::read_log;

// ---------------------------------------------------------------- point explosion
// A uniform lattice at n_H = 10, T = 1000 K (hot: T >= 2 T* with T* = 300 K)
// with one particle at 100 K that forms a star within the first steps
// (c = 1, N_g = 1: it converts whole); its SNII energy (EnergyPerSN raised
// so that the blast is strong, Mach > 10 when measured) goes to its hot
// neighbours only.
constexpr const char* kBlastKeys =
    "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\nDesNumNgb 32\n"
    "StarFormationOn 1\nStarFormationConvergentFlow 0\nStarFormationEfficiency 1\nStarFormationGenerations 1\n"
    "StarFormationTemperatureThreshold 300\nStarFormationDensityThreshold 1e-26\nChemistryOn 1\n"
    "FeedbackOn 1\nFeedbackEpsilonC 0\nFeedbackEpsilonR 0\nEnergyPerSN 1e52\n"
    "TimeMax 0.03\nOutputListOn 0\nTimeOfFirstSnapshot 0.03\nTimeBetSnapshot 0.03\nTimeBetStatistics 0.005\n"
    "MaxSizeTimestep 0.005\n";

struct Blast {
  double e_sn, drift, err, mach;
};

// The blast at the given tolerances; checks the ledger and returns the
// Sedov-Taylor radius error and the drift of E_total - injected.
Blast run_blast(const std::string& name, const std::string& tolerances) {
  constexpr int kSide = 20;
  scene::Box b = scene::make_box(10.0, 1e3, 10.0, kSide);
  ParticleStore& ics = b.ics;
  // the seed: the lattice site at (4.75, 4.75, 4.75)
  std::size_t seed = 0;
  for (std::size_t i = 0; i < ics.n_gas(); ++i) {
    const auto& x = ics.pos()[i];
    if (std::abs(x[0] - 4.75) < 1e-6 && std::abs(x[1] - 4.75) < 1e-6 && std::abs(x[2] - 4.75) < 1e-6) seed = i;
  }
  EXPECT_NEAR(ics.pos()[seed][0], 4.75, 1e-6);
  ics.get<double>("InternalEnergy")[seed] = kUnits.gas_u(100.0);
  const auto res = scene::run_scene(name, ics, std::string(kBlastKeys) + tolerances, b.info);

  ParticleStore end;
  scene::read_last_snapshot(res.out, end);
  EXPECT_EQ(end.n_star(), 1u);
  const double t_birth = end.get<double>("StellarFormationTime")[0];
  const auto fb = read_log(res.out / "feedback.txt");
  Blast r{};
  r.e_sn = fb.at("E_snii").back();
  EXPECT_GT(r.e_sn, 0.0);
  EXPECT_EQ(fb.at("E_to_reservoirs").back(), 0.0);
  EXPECT_NEAR(fb.at("E_hot").back(), r.e_sn, 1e-12 * r.e_sn);
  // Radial profile about the star, in units of the background density.
  auto& rho = end.get<double>(sph::field::density);
  for (double& x : rho) x /= b.rho;
  const Vec3 c = end.pos()[end.star_begin()];
  EXPECT_NEAR(c[0], 4.75, 0.05);
  const double dx = 10.0 / kSide, t = 0.03 - t_birth;
  EXPECT_GT(t, 0.015) << "the seed formed its star late (t = " << t_birth << ")";
  const sedov_scene::Shock sh = sedov_scene::measure(end, c[0], 0.25 * dx, 4.5);
  const double r_exact = sedov_scene::kXi0 * std::pow(r.e_sn * t * t / b.rho, 0.2);
  r.err = (sh.r_half_lin - r_exact) / r_exact;
  // Mach number of the shock against the background sound speed.
  const double c_s = std::sqrt(constants::gamma * constants::gamma_minus_1 * b.u);
  r.mach = 0.4 * r_exact / t / c_s;
  // E_total(t) - E_total(0) = injected: the drift of the difference, in
  // units of what the supernova put in.
  const auto en = read_log(res.out / "energy.txt");
  const auto& cons = en.at("total+radiated-injected");
  r.drift = (cons.back() - cons.front()) / r.e_sn;
  EXPECT_NEAR(en.at("injected").back(), r.e_sn, 1e-9 * r.e_sn);
  std::printf("%s: star born at t = %.5f, E = %.4e, after %.4f: R_ST %.4f, R_half-max %.4f (err %+.4f), "
              "peak %.2f rho0, Mach %.1f; (E_total - injected) drift %+.4e of E; %llu steps, %.1f s\n",
              name.c_str(), t_birth, r.e_sn, t, r_exact, sh.r_half_lin, r.err, sh.rho_peak, r.mach, r.drift,
              static_cast<unsigned long long>(res.steps), res.wall_seconds);
  return r;
}

// At the production tolerances (CourantFac 0.15, ngb +-2) the blast drifts
// by +2.3 % of E (measured; the Sedov scene of sedov_quick.cpp, with no
// feedback, drifts +3.0 % at the same tolerances): bound 3 %. The drift is
// the integrator's, not a leak of the injection: with both tolerances
// tightened it falls to +0.33 % (measured), bound 0.5 %. (Before the
// ejecta mass was deposited ahead of the energy, the injection step alone
// gained +0.64 % of E at any tolerance: the ejecta joined the gas at its
// heated specific energy.)
TEST(Feedback, PointExplosionFollowsSedovTaylorAndConservesEnergy) {
  const Blast prod = run_blast("feedback_blast", "MaxNumNgbDeviation 2\n");
  EXPECT_GT(prod.mach, 10.0);
  EXPECT_LT(std::abs(prod.err), 0.10);
  EXPECT_LT(std::abs(prod.drift), 0.03);
  const Blast tight = run_blast("feedback_blast_tight", "MaxNumNgbDeviation 0.01\nCourantFac 0.075\n");
  EXPECT_LT(std::abs(tight.err), 0.10);
  EXPECT_LT(std::abs(tight.drift), 0.005);
}

// ---------------------------------------------------------------- two-phase slab
// A periodic box of hot diffuse gas (n_H = 0.1, T = 2.7e5 K, lattice
// spacing 1) around a slab |x - 5| < 0.5 of cold dense gas in pressure
// equilibrium (n_H = 2.7, T = 1e4 K, lattice spacing 1/3, same particle
// mass). The slab is eligible for star formation (default rho*, T*); the
// hot gas is not.
ParticleStore slab_ics(io::SnapshotInfo& info) {
  ics::ICParticles ic;
  ic.box_size = 10.0;
  auto& g = ic.types[0];
  const double rho_hot = scene::code_density(0.1);
  const double m = rho_hot * 1.0;
  auto add = [&](const std::array<double, 3>& x, double u) {
    g.pos.push_back(x);
    g.vel.push_back({0, 0, 0});
    g.mass.push_back(m);
    g.u.push_back(u);
    g.ids.push_back(g.ids.size() + 1);
  };
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) {
        const std::array<double, 3> x{i + 0.5, j + 0.5, k + 0.5};
        if (std::abs(x[0] - 5.0) > 0.5) add(x, kUnits.gas_u(2.7e5));
      }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 30; ++j)
      for (int k = 0; k < 30; ++k) add({4.5 + (i + 0.5) / 3.0, (j + 0.5) / 3.0, (k + 0.5) / 3.0}, kUnits.gas_u(1e4));
  ParticleStore s;
  ics::to_store(ic, s);
  info.units = kUnits;
  info.box_size = ic.box_size;
  return s;
}

struct SlabRun {
  std::filesystem::path out;
  ParticleStore end;
  std::map<std::string, std::vector<double>> fb, energy;
};

SlabRun run_slab(const std::string& name, double eps_c, bool decoupling = true) {
  io::SnapshotInfo info;
  const ParticleStore ics = slab_ics(info);
  char keys[1024];
  std::snprintf(keys, sizeof keys,
                "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\nDesNumNgb 32\n"
                "MaxNumNgbDeviation 2\nDecouplingOn %d\nStarFormationOn 1\nStarFormationConvergentFlow 0\n"
                "ChemistryOn 1\nFeedbackOn 1\nFeedbackEpsilonC %g\nFeedbackEpsilonR 0\n"
                "TimeMax 0.04\nOutputListOn 0\nTimeOfFirstSnapshot 0.002\nTimeBetSnapshot 0.002\n"
                "TimeBetStatistics 0.005\nMaxSizeTimestep 0.002\n",
                decoupling ? 1 : 0, eps_c);
  const auto res = scene::run_scene(name, ics, keys, info);
  SlabRun r;
  r.out = res.out;
  scene::read_last_snapshot(res.out, r.end);
  r.fb = read_log(res.out / "feedback.txt");
  r.energy = read_log(res.out / "energy.txt");
  std::printf("%s: %zu stars, %llu steps, %.1f s\n", name.c_str(), r.end.n_star(),
              static_cast<unsigned long long>(res.steps), res.wall_seconds);
  return r;
}

TEST(Feedback, TwoPhaseSlabFillsReservoirsAndPromotesParticlesThatLeaveHot) {
  const SlabRun r = run_slab("feedback_slab", 0.9);
  const auto& fb = r.fb;
  auto last = [&](const char* c) { return fb.at(c).back(); };
  const double e_sn = last("E_snii") + last("E_snia");
  ASSERT_GT(e_sn, 0.0);
  std::printf("slab ledger: E_SN %.6e = radiated %.6e + hot %.6e + reservoirs %.6e + lost %.6e; reservoirs: "
              "total %.6e promoted %.6e (heating %.6e) noise %.6e SF passed %.6e lost %.6e; %g promotions, mass %.4e\n",
              e_sn, last("E_radiated"), last("E_hot"), last("E_to_reservoirs"), last("E_lost_no_gas"),
              last("E_reservoir_total"), last("E_promoted"), last("E_promotion_heating"), last("E_noise"),
              last("E_sf_passed"), last("E_sf_lost"), last("promotions"), last("promoted_mass"));
  // The identities of physics.md §8.4, on every line of feedback.txt.
  for (std::size_t k = 0; k < fb.at("time").size(); ++k) {
    auto at = [&](const char* c) { return fb.at(c)[k]; };
    const double e = at("E_snii") + at("E_snia");
    ASSERT_NEAR(e, at("E_radiated") + at("E_hot") + at("E_to_reservoirs") + at("E_lost_no_gas"), 1e-12 * e_sn);
    ASSERT_NEAR(at("E_to_reservoirs"), at("E_reservoir_total") + at("E_promoted") + at("E_sf_lost") + at("E_noise"),
                1e-10 * e_sn)
        << "line " << k;
  }
  EXPECT_NEAR(last("E_hot"), 0.1 * e_sn, 1e-9 * e_sn);  // eps_h = 0.1, every event found hot neighbours
  EXPECT_GT(last("E_to_reservoirs"), 0.0);
  EXPECT_GT(last("promotions"), 10.0);
  EXPECT_GT(last("E_promoted"), 0.0);
  EXPECT_LT(last("E_noise"), 0.05 * e_sn);
  // Promoted particles, followed by ID through the snapshots (every 0.002):
  // every one is hot in every snapshot after its promotion, and leaves the
  // slab moving away from it. Right after promotion they move toward the
  // midplane: decoupled from the cold slab they feel only the hot gas, and
  // the nearer hot layer pushes them inward (measured: 10 of 12 at
  // t = 0.004); they cross the slab and leave it on the far side. At the
  // end, in the periodic box of 10, particles at 200-600 km/s have crossed
  // it more than once, so "moving away" is judged when each first leaves
  // the slab (|x - 5| > 0.5 + the slab's spacing, so that a particle on the
  // surface does not count), within 0.02 of its promotion, before the
  // fastest (600 km/s) can have come back through the periodic boundary.
  // Measured (eps_c = 0.9, 645c0be): 169 promoted before t = 0.02, 127
  // (75 %) left the slab within 0.02, all 127 moving away; at 8f957fa 164 /
  // 131 (80 %) / 129, and with MaxSizeTimestep 0.001 298 / 244 (82 %) / 240.
  // The rest stay in the slab's volume, which by then is itself mostly
  // stars and heated gas. The run is chaotic (a build for another CPU
  // rounds differently), so the bounds sit below that range: 60 % and 95 %. (At eps_c = 0.5 the hot
  // environment is heated as fast as the reservoirs fill, and only 3-17
  // particles were promoted, depending on the output times.)
  const double u_2tstar = kUnits.gas_u(8e4);
  struct Track {
    double t_prom = -1;
    bool left = false, moving_away = false, always_hot = true;
  };
  std::map<std::uint64_t, Track> tracks;
  int snaps = 0;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "snapshot_%03d.hdf5", k);
    if (!std::filesystem::exists(r.out / name)) break;
    ++snaps;
    ParticleStore s;
    const io::SnapshotInfo info = io::read_snapshot(r.out / name, s);
    const std::vector<double> count = scene::read_gas_column(r.out / name, "PromotionCount");
    const std::vector<double> t_prom = scene::read_gas_column(r.out / name, "LastPromotionTime");
    const auto& a = s.get<double>(sph::field::entropy);
    const auto& rho = s.get<double>(sph::field::density);
    for (std::size_t i = 0; i < s.n_gas(); ++i) {
      if (count[i] == 0) continue;
      Track& tr = tracks[s.id()[i]];
      if (tr.t_prom < 0) tr.t_prom = t_prom[i];
      if (sph::u_from_entropy(a[i], rho[i], constants::gamma) < u_2tstar) tr.always_hot = false;
      const double d = s.pos()[i][0] - 5.0;
      if (!tr.left && std::abs(d) > 0.5 + 1.0 / 3.0 && info.time <= tr.t_prom + 0.02) {
        tr.left = true;
        tr.moving_away = d * s.vel()[i][0] > 0;
      }
    }
  }
  ASSERT_EQ(snaps, 20);
  int promoted = 0, judged = 0, left = 0, away = 0, hot = 0;
  for (const auto& [id, tr] : tracks) {
    ++promoted;
    hot += tr.always_hot;
    if (tr.t_prom > 0.04 - 0.02) continue;  // too late to be judged
    ++judged;
    left += tr.left;
    away += tr.moving_away;
  }
  std::printf("slab: %d particles promoted, %d always hot after promotion; of the %d promoted before t = 0.02, "
              "%d left the slab within 0.02, %d of them moving away\n",
              promoted, hot, judged, left, away);
  ASSERT_GT(judged, 50);
  EXPECT_EQ(hot, promoted);
  EXPECT_GE(left, 0.6 * judged);
  EXPECT_GE(away, 0.95 * left);
  // (with decoupling the sum E_total - injected is not conserved: reported in docs/validation.md)
  const auto& cons = r.energy.at("total+radiated-injected");
  const double inj = r.energy.at("injected").back();
  std::printf("slab: (E_total - injected) drift %+.4e of the injected %.4e; booked: density renewal %+.4e, "
              "decoupling unbalanced %+.4e\n",
              (cons.back() - cons.front()) / inj, inj, r.energy.at("density_renewal").back() / inj,
              r.energy.at("decoupling_unbalanced").back() / inj);
}

// Adiabatic closed box in standard SPH: E_total(t) - E_total(0) = injected,
// reservoirs and promotions included, to the integration error.
TEST(Feedback, StandardSphSlabConservesTotalMinusInjected) {
  const SlabRun r = run_slab("feedback_slab_standard", 0.5, false);
  EXPECT_GT(r.fb.at("promotions").back(), 0.0);
  const auto& cons = r.energy.at("total+radiated-injected");
  const double injected = r.energy.at("injected").back();
  const double drift = (cons.back() - cons.front()) / injected;
  std::printf("standard-SPH slab: (E_total - injected) drift %+.4e of the injected %.4e (E_total(0) %.4e)\n", drift,
              injected, cons.front());
  ASSERT_GT(injected, 10 * cons.front());
  EXPECT_LT(std::abs(drift), 0.03);
}

TEST(Feedback, WithoutColdShareNoReservoirEverFills) {
  const SlabRun r = run_slab("feedback_slab_epsc0", 0.0);
  ASSERT_GT(r.fb.at("E_snii").back(), 0.0);
  for (double e : r.fb.at("E_to_reservoirs")) ASSERT_EQ(e, 0.0);
  for (double e : r.fb.at("E_reservoir_total")) ASSERT_EQ(e, 0.0);
  EXPECT_EQ(r.fb.at("promotions").back(), 0.0);
  for (const char* snap : {"snapshot_000.hdf5", "snapshot_009.hdf5", "snapshot_019.hdf5"})
    for (double e : scene::read_gas_column(r.out / snap, "HotPhaseReservoirEnergy")) ASSERT_EQ(e, 0.0);
}

// ---------------------------------------------------------------- bad input
void expect_error(const std::string& keys, const std::string& what) {
  const scene::Box b = scene::make_box(1.0, 1e4, 10.0, 4);
  try {
    scene::run_scene("feedback_bad", b.ics, "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nTimeMax 1\n" + keys, b.info);
    ADD_FAILURE() << "no error for:\n" << keys;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(Feedback, BadParametersNameFileAndLine) {
  expect_error("ChemistryOn 1\nFeedbackOn 1\nFeedbackEpsilonC 0.7\nFeedbackEpsilonR 0.5\n",
               "feedback_bad.param:10: FeedbackEpsilonC: FeedbackEpsilonC + FeedbackEpsilonR = 1.2");
  expect_error("ChemistryOn 1\nFeedbackOn 1\nEnergyPerSN -1e51\n", "feedback_bad.param:10: EnergyPerSN:");
  expect_error("ChemistryOn 1\nFeedbackOn 1\nFeedbackEpsilonC -0.1\n", "feedback_bad.param:10: FeedbackEpsilonC:");
  expect_error("FeedbackOn 1\n", "feedback_bad.param:8: FeedbackOn: needs ChemistryOn 1");
}

}  // namespace
}  // namespace mpsph
