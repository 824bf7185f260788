#pragma once
// The mass model of the S06 §4 Milky-Way galaxy (physics.md §10.2, the
// method of Springel, Di Matteo & Hernquist 2005): dark halo, stellar + gas
// disc, bulge and hot gas halo, their densities, enclosed masses and
// potentials, and the total potential and forces tabulated on an (R, z) grid.
// See docs/ics.md section "Milky-Way galaxy".
//
// Units: internal (h^-1 kpc, 1e10 h^-1 Msun, km/s); G from the caller.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mpsph::ics {

enum class HaloProfile { hernquist, nfw };
enum class BulgeProfile { exponential, hernquist };
// How the bulge's velocity moments are found: the axisymmetric Jeans equations
// with sigma_R = sigma_z (SDH05, like the halo), or the isotropic spherical
// Jeans equation in the spherically averaged mass (no <v_phi^2> < 0 to clip).
enum class BulgeJeans { axisymmetric, spherical };

struct MilkyWayOptions {
  // Masses in h^-1 Msun (the paper's numbers; converted to 1e10 h^-1 Msun inside).
  double halo_mass = 9.0e11;
  double disc_mass = 3.9e10;        // stars + gas
  double gas_fraction = 0.1;        // of the disc mass
  double bulge_mass = 1.3e10;
  double hot_halo_mass = 5.9e9;     // inside r200
  double concentration = 9.0;       // c = r200 / r_s of the NFW halo the model is matched to
  double disc_scale_length = 2.5;   // R_d, h^-1 kpc
  double disc_scale_height = 0.5;   // z0 of sech^2(z/z0), h^-1 kpc (stars and gas)
  double bulge_scale = 0.5;         // b (exponential) or a_b (Hernquist), h^-1 kpc
  double gas_temperature = 1e4;     // K, gas disc
  HaloProfile halo = HaloProfile::hernquist;
  BulgeProfile bulge = BulgeProfile::exponential;
  BulgeJeans bulge_jeans = BulgeJeans::axisymmetric;
  double halo_rmax = 10.0;          // halo and bulge particles are drawn inside halo_rmax x r200
  std::size_t n_halo = 30000, n_disc = 23400, n_gas = 19500, n_bulge = 8667, n_hot = 29500;
  double scale_particles = 1.0;     // multiplies every particle number
  std::size_t grid_cells = 256;     // nodes per axis of the (R, z) grid
  double velocity_scale = 1.0;      // multiplies every velocity: 1 for equilibrium; < 1 a test that must fail
  std::uint64_t seed = 1;
  double G = 0;                     // <= 0: Units{}.G()
};

// A spherical component: closed-form density, enclosed mass and potential
// (zero at infinity), all in internal units.
struct Spherical {
  enum Kind { hernquist, nfw_truncated, exponential } kind = hernquist;
  double mass = 0;    // hernquist, exponential: total; nfw_truncated: mass inside rcut
  double scale = 1;   // a, r_s or b
  double rcut = 0;    // hernquist: > 0 truncates at rcut (mass then = mass inside rcut, profile renormalised)
  double density(double r) const;
  double density_continued(double r) const;  // the same formula ignoring rcut
  double enclosed(double r) const;
  double potential(double r, double G) const;  // Phi(r)
  double total() const;                        // mass of the whole (truncated) profile
  // Inverse of enclosed(r)/total() at fraction f in [0, 1).
  double radius_of_fraction(double f) const;
};

// Exponential disc with a sech^2 vertical profile,
// rho = M / (4 pi z0 Rd^2) exp(-R/Rd) sech^2(z/z0). Its potential is not
// closed-form; see DiscPotential.
struct Disc {
  double mass = 0, Rd = 1, z0 = 0.1;
  double surface_density(double R) const;   // Sigma(R)
  double vertical(double z) const;          // zeta(z), integral 1
  double density(double R, double z) const;
  double spherical_enclosed(double r) const;  // mass inside the sphere of radius r (1-D integral)
};

// Potential and forces of the disc by the splitting of Kuijken & Dubinski
// (1995) and Dehnen & Binney (1998): Phi = 4 pi G Sigma(r) H(z) + Phi_res,
// with H'' = zeta and r the spherical radius. The first term carries the
// thin, sharp vertical structure in closed form; the residual density it
// leaves is smooth in angle, so a modest multipole expansion (even l up to
// l_max, radial integrals on a log grid) gives Phi_res to ~1e-3. Chosen over
// the Bessel-integral form because it needs no oscillatory k integrals at
// large R, and over a pure multipole because that converges only with
// l ~ R/z0 near a thin disc.
class DiscPotential {
 public:
  DiscPotential(const Disc& d, double G, int l_max = 32);
  ~DiscPotential();
  DiscPotential(const DiscPotential&) = delete;
  DiscPotential& operator=(const DiscPotential&) = delete;
  // Phi, and dPhi/dR, dPhi/dz (gradients, not forces).
  void evaluate(double R, double z, double& phi, double& dphi_dR, double& dphi_dz) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Everything the Jeans solver and the sampler need of the mass model.
class MassModel {
 public:
  MassModel(const MilkyWayOptions& opt, double G);
  double G() const { return G_; }
  double r200() const { return r200_; }
  double v200() const { return v200_; }
  double m200() const { return m200_; }
  const Spherical& halo() const { return halo_; }
  const Spherical& bulge() const { return bulge_; }
  const Spherical& hot() const { return hot_; }
  const Disc& disc() const { return disc_; }  // stars + gas, one profile
  double gas_fraction() const { return gas_fraction_; }
  const DiscPotential& disc_potential() const { return *disc_pot_; }
  // Total potential and gradient from the closed forms and the disc expansion (not the grid).
  void exact(double R, double z, double& phi, double& dphi_dR, double& dphi_dz) const;
  // Spherically averaged total mass inside r (the hot halo's hydrostatics).
  double enclosed_total(double r) const;

 private:
  double G_, r200_, v200_, m200_, gas_fraction_;
  Spherical halo_, bulge_, hot_;
  Disc disc_;
  std::shared_ptr<DiscPotential> disc_pot_;
};

// A field tabulated on the (R, z >= 0) grid, uniform in u = asinh(R/s),
// v = asinh(z/s) (linear near 0, logarithmic far out; s = 1e-3 R_d),
// interpolated bicubically (GSL spline2d) or bilinearly.
class GridField {
 public:
  GridField(std::vector<double> u, std::vector<double> v, std::vector<double> values, double s, bool bicubic);
  ~GridField();
  GridField(GridField&&) noexcept;
  GridField(const GridField&) = delete;
  double operator()(double R, double z) const;  // z taken as |z|
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The (R, z) grid's nodes and the total potential and gradients on it.
struct PotentialGrid {
  double s = 0;                    // asinh scale
  std::vector<double> R, z;        // node coordinates
  std::vector<double> u, v;        // asinh(R/s), asinh(z/s)
  std::vector<double> phi, dR, dz; // row-major [iz * nR + iR]
  std::size_t nR() const { return R.size(); }
  std::size_t nz() const { return z.size(); }
  std::size_t at(std::size_t iR, std::size_t iz) const { return iz * R.size() + iR; }
  GridField field(const std::vector<double>& values, bool bicubic) const;
};

// Tabulates the model on n x n nodes from 0 to rmax in R and z.
PotentialGrid make_potential_grid(const MassModel& m, std::size_t n, double rmax);

}  // namespace mpsph::ics
