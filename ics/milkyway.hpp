#pragma once
// The S06 §4 equilibrium Milky-Way galaxy (physics.md §10.2; method of
// Springel, Di Matteo & Hernquist 2005): particles of the five components
// drawn from the mass model (milkyway_model.hpp) with velocities from the
// Jeans moments (milkyway_jeans.hpp). Types: gas disc + hot halo 0, dark
// halo 1, old disc stars 2, bulge 3 (never type 4, the stars formed in a
// run, so the old stars make no supernovae or metals). See docs/ics.md.

#include <map>
#include <string>
#include <vector>

#include "ic_model.hpp"
#include "milkyway_model.hpp"
#include "mpsph/core/units.hpp"

namespace mpsph::ics {

struct MilkyWayDiagnostics {
  std::size_t n_halo = 0, n_disc = 0, n_gas = 0, n_bulge = 0, n_hot = 0;
  // Internal units (1e10 h^-1 Msun, h^-1 kpc, km/s).
  double m_halo = 0, m_disc = 0, m_gas = 0, m_bulge = 0, m_hot = 0;  // particle masses
  double mass_halo = 0, mass_disc = 0, mass_gas = 0, mass_bulge = 0, mass_hot = 0;  // realised sums
  double r200 = 0, v200 = 0, m200 = 0, halo_scale = 0, halo_rmax = 0;
  double q_min = 0, r_q_min = 0;    // model Q(R) of the stellar disc (midplane sigma_R), 0.2-10 R_d
  double q_25 = 0;                  // model Q at 2.5 R_d
  double q_25_particles = 0;        // from the disc particles in 2.5 R_d +- 0.25 R_d
  std::size_t n_widening_capped = 0;  // spheroid particles whose sigma^2 > (0.95 v_esc)^2 / 5
  double virial_halo = 0, virial_disc = 0, virial_bulge = 0;    // 2K / |sum m x . grad Phi| in the model potential
  double clipped_halo = 0, clipped_disc = 0, clipped_bulge = 0;  // mass share with <v_phi^2> clipped (jeans_moments)
  double gas_disc_u = 0, hot_u_centre = 0, hot_T_r200 = 0;  // (km/s)^2, K
  std::vector<double> rc_radii;     // rotation curve V_c(R, z = 0), km/s
  std::vector<double> rc_total, rc_halo, rc_disc, rc_gas, rc_bulge, rc_hot;
  std::string report;               // what mpsph-ic prints
};

struct MilkyWayResult {
  ICParticles particles;
  MilkyWayDiagnostics diagnostics;
};

// Particle numbers after --scale-particles (each at least 1 if its mass is > 0).
std::size_t scaled_count(std::size_t n, double factor);

MilkyWayResult make_milkyway(const MilkyWayOptions& opt, const Units& units = {});

}  // namespace mpsph::ics
