#pragma once
// Velocity moments of the Milky-Way model from the axisymmetric Jeans
// equations (physics.md §10.2, SDH05), the disc's epicyclic quantities and
// Toomre Q, and the hot halo's hydrostatic temperature.

#include <functional>
#include <vector>

#include "milkyway_model.hpp"

namespace mpsph::ics {

// Second moments of one component on the potential grid (bilinear fields,
// clipped to >= 0):
//   sigma2   = <v_z^2> = <v_R^2> = (1/rho) int_z^inf rho dPhi/dz' dz'
//   vphi2    = <v_phi^2> = sigma2 + (R/rho) d(rho sigma2)/dR + V_c^2
// and the split of <v_phi^2> into streaming and dispersion:
//   disc (epicyclic): sigma_phi^2 = sigma2 kappa^2 / (4 Omega^2),
//                     mean_vphi = sqrt(max(0, vphi2 - sigma_phi^2));
//   otherwise (bulge, halo): mean_vphi = 0, sigma_phi^2 = vphi2.
struct ComponentMoments {
  GridField sigma2, mean_vphi, sigma_phi2;
  // Share of the component's mass (grid-cell weights 2 pi R dR dz) where the
  // Jeans <v_phi^2> came out negative and was clipped to 0: there the
  // sigma_R = sigma_z closure has no solution and the sample is out of equilibrium.
  double clipped_mass_fraction = 0;
};

// `density(R, z)` may be any positive multiple of the component's density.
ComponentMoments jeans_moments(const PotentialGrid& g, const GridField& dphi_dR,
                               const std::function<double(double, double)>& density, bool epicyclic);

// Midplane epicyclic frequency squared and Omega^2 from the tabulated dPhi/dR
// (central difference of dPhi/dR at R (1 +- 1e-2)).
double kappa2(const GridField& dphi_dR, double R);
double omega2(const GridField& dphi_dR, double R);

// Toomre Q of the stellar disc: sigma_R kappa / (3.36 G Sigma_*).
double toomre_q(double sigma_R, double kappa2, double sigma_star, double G);

// Isotropic spherical Jeans / hydrostatic equilibrium of one spherical
// component in the spherically averaged total mass:
//   rho p_over_rho(r) = int_r^inf rho G M(<r')/r'^2 dr'
// = P/rho (k T / mu m_p) for the hot halo, sigma_r^2 for stars. The
// component's density is continued beyond its truncation in the integral (the
// hot gas inside r200 is held by the pressure of the profile's continuation,
// so T does not drop to 0 at r200; docs/ics.md). Tabulated on a log grid.
class SphericalJeans {
 public:
  SphericalJeans(const MassModel& m, const Spherical& component);
  double p_over_rho(double r) const;
 private:
  std::vector<double> lnr_, lnq_;
};

}  // namespace mpsph::ics
