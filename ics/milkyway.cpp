#include "milkyway.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include <gsl/gsl_sf_gamma.h>

#include "ic_tools.hpp"
#include "milkyway_jeans.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::ics {

namespace {
constexpr double pi = constants::pi;

struct Draw {
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> uni{0.0, 1.0};
  std::normal_distribution<double> gauss{0.0, 1.0};
  double u() { return uni(rng); }
  double open_u() {  // (0, 1)
    double x;
    do x = uni(rng);
    while (!(x > 0));
    return x;
  }
  double n() { return gauss(rng); }
};

// Cylindrical (R, phi, z) velocity components -> Cartesian.
Vec3 cartesian_velocity(double phi, double vR, double vphi, double vz) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {vR * c - vphi * s, vR * s + vphi * c, vz};
}

// Exponential disc radius: inverse of 1 - (1 + x) e^-x.
double disc_radius(double f, double Rd) {
  double lo = 0, hi = 60;
  for (int it = 0; it < 100; ++it) {
    const double x = 0.5 * (lo + hi);
    (1.0 - (1.0 + x) * std::exp(-x) < f ? lo : hi) = x;
  }
  return 0.5 * (lo + hi) * Rd;
}

void add(TypeParticles& t, const Vec3& x, const Vec3& v, double m) {
  t.pos.push_back(x);
  t.vel.push_back(v);
  t.mass.push_back(m);
}

// A point at spherical radius r in a random direction; returns (R, z) too.
Vec3 random_point(double r, Draw& d, double& R, double& z, double& phi) {
  const double ct = 2.0 * d.u() - 1.0;
  phi = 2.0 * pi * d.u();
  R = r * std::sqrt(std::max(0.0, 1.0 - ct * ct));
  z = r * ct;
  return {R * std::cos(phi), R * std::sin(phi), z};
}

// Puts particles [b, e) of t at rest at the origin (mass-weighted). Done per
// component: the halo's few far particles (to 10 r200) move its centre of
// mass by ~1 h^-1 kpc, and a shift of all particles by that would put the
// disc off the potential's centre (and mix v_phi into v_R).
void centre(TypeParticles& t, std::size_t b, std::size_t e) {
  double m = 0;
  Vec3 x{0, 0, 0}, v{0, 0, 0};
  for (std::size_t k = b; k < e; ++k) {
    m += t.mass[k];
    for (int j = 0; j < 3; ++j) {
      x[j] += t.mass[k] * t.pos[k][j];
      v[j] += t.mass[k] * t.vel[k][j];
    }
  }
  if (!(m > 0)) return;
  for (std::size_t k = b; k < e; ++k)
    for (int j = 0; j < 3; ++j) {
      t.pos[k][j] -= x[j] / m;
      t.vel[k][j] -= v[j] / m;
    }
}

// Non-rotating spheres are drawn in antithetic pairs (x, v), (-x, -v): a
// valid sample of a non-rotating model (its DF is even in x and in v), with
// zero centre of mass and zero momentum inside every sphere about the centre.
// The first version kept v, (-x, v), which zeroes the net angular momentum
// instead but doubles the net momentum: the inner 10 h^-1 kpc of the halo
// moved at ~15 km/s against the disc, and halo, bulge and disc sloshed by
// 0.5-1.5 h^-1 kpc in the first 0.1 Gyr (docs/validation.md). The pairs' net
// L (from the far particles) is removed by remove_spin(). Odd i: the mirror of i - 1.
bool mirror(TypeParticles& t, std::size_t i) {
  if (i % 2 == 0) return false;
  const Vec3 x = t.pos.back(), v = t.vel.back();
  add(t, {-x[0], -x[1], -x[2]}, {-v[0], -v[1], -v[2]}, t.mass.back());
  return true;
}

// Subtracts the solid-body rotation Omega x x with I Omega = L, so that the
// particles [b, e) have no net angular momentum. Odd in x: the pairs of
// mirror() keep their zero momentum. (Omega is set by the far particles,
// which dominate both L and I: 0.04 km/s at 10 h^-1 kpc for the quarter-resolution halo.)
void remove_spin(TypeParticles& t, std::size_t b, std::size_t e) {
  double L[3] = {0, 0, 0}, I[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (std::size_t k = b; k < e; ++k) {
    const Vec3 &x = t.pos[k], &v = t.vel[k];
    const double m = t.mass[k], r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    L[0] += m * (x[1] * v[2] - x[2] * v[1]);
    L[1] += m * (x[2] * v[0] - x[0] * v[2]);
    L[2] += m * (x[0] * v[1] - x[1] * v[0]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I[i][j] += m * ((i == j ? r2 : 0.0) - x[i] * x[j]);
  }
  // Omega = I^-1 L by Cramer's rule (I is symmetric positive definite for >= 3 non-collinear particles)
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double D = det3(I);
  if (!(std::abs(D) > 0)) return;
  double w[3];
  for (int c = 0; c < 3; ++c) {
    double A[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A[i][j] = j == c ? L[i] : I[i][j];
    w[c] = det3(A) / D;
  }
  for (std::size_t k = b; k < e; ++k) {
    const Vec3& x = t.pos[k];
    t.vel[k][0] -= w[1] * x[2] - w[2] * x[1];
    t.vel[k][1] -= w[2] * x[0] - w[0] * x[2];
    t.vel[k][2] -= w[0] * x[1] - w[1] * x[0];
  }
}

// Factor w such that an isotropic Gaussian of dispersion w sigma per axis,
// truncated at |v| < v_max, has <v^2> = 3 sigma^2:
//   <v^2 | v < V> = 3 s^2 P(5/2, x) / P(3/2, x),  x = V^2 / (2 s^2), s = w sigma
// (P: regularised lower incomplete gamma). It rises with w towards 3 V^2 / 5
// (uniform in the ball), so beyond sigma^2 = V^2 / 5 no w exists: capped at
// kMaxWidening (counted and printed).
constexpr double kMaxWidening = 30.0;
double spheroid_widening(double sigma2, double vmax2) {
  if (!(sigma2 > 0) || !(vmax2 > 0)) return 1.0;
  auto moment = [&](double w) {
    const double x = vmax2 / (2.0 * w * w * sigma2);
    return w * w * gsl_sf_gamma_inc_P(2.5, x) / gsl_sf_gamma_inc_P(1.5, x);  // in units of sigma^2
  };
  if (5.0 * sigma2 >= vmax2 || moment(kMaxWidening) < 1.0) return kMaxWidening;
  double lo = 1.0, hi = kMaxWidening;
  if (moment(lo) >= 1.0) return 1.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (moment(mid) < 1.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::size_t scaled_count(std::size_t n, double factor) {
  if (n == 0) return 0;
  return std::max<std::size_t>(1, std::size_t(std::llround(double(n) * factor)));
}

MilkyWayResult make_milkyway(const MilkyWayOptions& o, const Units& units) {
  if (!(o.scale_particles > 0)) throw Error("milkyway: --scale-particles must be > 0");
  if (!(o.velocity_scale >= 0)) throw Error("milkyway: --velocity-scale must be >= 0");
  if (!(o.halo_rmax >= 1)) throw Error("milkyway: --halo-rmax (in r200) must be >= 1");
  const double G = o.G > 0 ? o.G : units.G();
  const MassModel model(o, G);
  const double r200 = model.r200();
  const double rmax = o.halo_rmax * r200;
  const PotentialGrid grid = make_potential_grid(model, o.grid_cells, rmax);
  const GridField dR = grid.field(grid.dR, true);
  const GridField phi = grid.field(grid.phi, true);
  const GridField dz = grid.field(grid.dz, true);
  const Disc& disc = model.disc();
  const Spherical &halo = model.halo(), &bulge = model.bulge(), &hot = model.hot();

  MilkyWayResult res;
  MilkyWayDiagnostics& d = res.diagnostics;
  ICParticles& ic = res.particles;
  Draw draw{std::mt19937_64(o.seed)};

  d.n_halo = scaled_count(o.n_halo, o.scale_particles);
  d.n_disc = model.disc().mass * (1 - model.gas_fraction()) > 0 ? scaled_count(o.n_disc, o.scale_particles) : 0;
  d.n_gas = model.disc().mass * model.gas_fraction() > 0 ? scaled_count(o.n_gas, o.scale_particles) : 0;
  d.n_bulge = bulge.mass > 0 ? scaled_count(o.n_bulge, o.scale_particles) : 0;
  d.n_hot = hot.mass > 0 ? scaled_count(o.n_hot, o.scale_particles) : 0;
  // Halo and bulge are drawn inside rmax (the grid's edge); their particle
  // masses are the mass inside rmax over N, so the particles' density is the model's.
  const double f_halo = halo.enclosed(rmax) / halo.total();
  const double f_bulge = bulge.mass > 0 ? bulge.enclosed(rmax) / bulge.total() : 0.0;
  d.m_halo = halo.enclosed(rmax) / double(d.n_halo);
  d.m_disc = d.n_disc ? disc.mass * (1 - model.gas_fraction()) / double(d.n_disc) : 0;
  d.m_gas = d.n_gas ? disc.mass * model.gas_fraction() / double(d.n_gas) : 0;
  d.m_bulge = d.n_bulge ? bulge.enclosed(rmax) / double(d.n_bulge) : 0;
  d.m_hot = d.n_hot ? hot.mass / double(d.n_hot) : 0;

  const double eps_v = 0.95;  // speeds capped at 0.95 v_esc (redrawn), as SDH05/MakeNewDisk do
  // Velocities are Gaussian with the Jeans moments, redrawn above eps_v v_esc.
  // For the non-rotating spheroids the redraw would remove the fast tail and
  // with it 3-7 % of <v^2> beyond a/3 (a lone Hernquist halo's 2K/|W| came out
  // 0.946: docs/ics.md §6), so their Gaussian is
  // widened until the truncated one has the Jeans second moment
  // (spheroid_widening). The disc's streaming motion keeps it far from v_esc.
  std::size_t n_capped = 0;
  auto bounded = [&](double R, double z, double s_R, double s_phi, double mean_phi, bool widen, double& vR,
                     double& vp, double& vz) {
    const double vmax2 = -2.0 * eps_v * eps_v * phi(R, z);
    if (widen) {
      const double w = spheroid_widening((2.0 * s_R * s_R + s_phi * s_phi) / 3.0, vmax2);
      if (w >= kMaxWidening) ++n_capped;
      s_R *= w;
      s_phi *= w;
    }
    for (int tries = 0; tries < 1000; ++tries) {
      vR = s_R * draw.n();
      vz = s_R * draw.n();
      vp = mean_phi + s_phi * draw.n();
      if (vR * vR + vz * vz + vp * vp < vmax2) return;
    }
  };

  // ---- gas: disc, then hot halo (type 0)
  TypeParticles& gas = ic.types[0];
  const double u_disc = units.gas_u(o.gas_temperature);
  const double ciso2 = constants::gamma_minus_1 * u_disc;  // P / rho
  d.gas_disc_u = u_disc;
  for (std::size_t i = 0; i < d.n_gas; ++i) {
    const double R = disc_radius(draw.u(), disc.Rd), z = disc.z0 * std::atanh(2.0 * draw.open_u() - 1.0);
    const double p = 2.0 * pi * draw.u();
    // v_phi^2 = V_c^2 + (R/rho) dP/dR, isothermal exponential: (R/rho) dP/dR = -c^2 R/R_d.
    const double v2 = R * dR(R, z) - ciso2 * R / disc.Rd;
    add(gas, {R * std::cos(p), R * std::sin(p), z}, cartesian_velocity(p, 0, std::sqrt(std::max(0.0, v2)), 0), d.m_gas);
    gas.u.push_back(u_disc);
  }
  const SphericalJeans hot_t(model, model.hot());
  for (std::size_t i = 0; i < d.n_hot; ++i) {
    const double r = hot.radius_of_fraction(draw.u());
    double R, z, p;
    add(gas, random_point(r, draw, R, z, p), {0, 0, 0}, d.m_hot);
    gas.u.push_back(hot_t.p_over_rho(r) / constants::gamma_minus_1);
  }
  d.hot_u_centre = hot_t.p_over_rho(1e-2 * disc.Rd) / constants::gamma_minus_1;
  d.hot_T_r200 = units.gas_temperature(hot_t.p_over_rho(r200) / constants::gamma_minus_1);

  // ---- dark halo (type 1) and bulge (type 3): spherical, non-rotating,
  // drawn in mirrored pairs (mirror()) so that their net motion vanishes
  auto sample_spheroid = [&](const Spherical& profile, std::size_t n, int type, double fraction, double mass,
                             bool spherical_jeans) {
    if (n == 0) return 0.0;
    // only the moments asked for are computed (the axisymmetric ones are a 2-D integral over the grid)
    std::optional<ComponentMoments> mom;
    std::optional<SphericalJeans> sph;
    if (spherical_jeans) sph.emplace(model, profile);
    else mom.emplace(jeans_moments(grid, dR, [&](double R, double z) { return profile.density(std::hypot(R, z)); }, false));
    for (std::size_t i = 0; i < n; ++i) {
      if (mirror(ic.types[type], i)) continue;
      const double r = profile.radius_of_fraction(draw.u() * fraction);
      double R, z, p, vR, vp, vz;
      const Vec3 x = random_point(r, draw, R, z, p);
      const double s_R = std::sqrt(std::max(0.0, sph ? sph->p_over_rho(r) : mom->sigma2(R, z)));
      const double s_phi = sph ? s_R : std::sqrt(std::max(0.0, mom->sigma_phi2(R, z)));
      bounded(R, z, s_R, s_phi, 0.0, true, vR, vp, vz);
      add(ic.types[type], x, cartesian_velocity(p, vR, vp, vz), mass);
    }
    return mom ? mom->clipped_mass_fraction : 0.0;
  };
  d.clipped_halo = sample_spheroid(halo, d.n_halo, 1, f_halo, d.m_halo, false);
  remove_spin(ic.types[1], 0, ic.types[1].size());
  // ---- old stellar disc (type 2)
  const ComponentMoments dmom = jeans_moments(grid, dR, [&](double R, double z) { return disc.density(R, z); }, true);
  d.clipped_disc = dmom.clipped_mass_fraction;
  for (std::size_t i = 0; i < d.n_disc; ++i) {
    const double R = disc_radius(draw.u(), disc.Rd), z = disc.z0 * std::atanh(2.0 * draw.open_u() - 1.0);
    const double p = 2.0 * pi * draw.u();
    double vR, vp, vz;
    bounded(R, z, std::sqrt(std::max(0.0, dmom.sigma2(R, z))), std::sqrt(std::max(0.0, dmom.sigma_phi2(R, z))),
            std::max(0.0, dmom.mean_vphi(R, z)), false, vR, vp, vz);
    add(ic.types[2], {R * std::cos(p), R * std::sin(p), z}, cartesian_velocity(p, vR, vp, vz), d.m_disc);
  }
  // ---- bulge (type 3)
  d.clipped_bulge =
      sample_spheroid(bulge, d.n_bulge, 3, f_bulge, d.m_bulge, o.bulge_jeans == BulgeJeans::spherical);
  remove_spin(ic.types[3], 0, ic.types[3].size());
  centre(gas, 0, d.n_gas);
  centre(gas, d.n_gas, gas.size());
  for (int t = 1; t <= 3; ++t) centre(ic.types[t], 0, ic.types[t].size());
  remove_centre_of_mass_motion(ic);  // (already at rest at the origin; kept for rounding)
  if (o.velocity_scale != 1.0)
    for (TypeParticles& t : ic.types)
      for (auto& v : t.vel)
        for (double& c : v) c *= o.velocity_scale;
  assign_sequential_ids(ic);

  // ---- diagnostics
  auto sum = [](const TypeParticles& t, std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t k = b; k < e; ++k) s += t.mass[k];
    return s;
  };
  d.mass_gas = sum(gas, 0, d.n_gas);
  d.mass_hot = sum(gas, d.n_gas, gas.size());
  d.mass_halo = sum(ic.types[1], 0, d.n_halo);
  d.mass_disc = sum(ic.types[2], 0, d.n_disc);
  d.mass_bulge = sum(ic.types[3], 0, d.n_bulge);
  d.r200 = r200;
  d.n_widening_capped = n_capped;
  // 2K / |W| with W = -sum m x . grad Phi: 1 for a component in equilibrium in
  // the model potential (untruncated; the halo's edge at rmax lowers |W| a little).
  auto virial = [&](const TypeParticles& t) {
    double k2 = 0, w = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Vec3& x = t.pos[i];
      const Vec3& v = t.vel[i];
      const double R = std::hypot(x[0], x[1]), z = x[2];
      k2 += t.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      w += t.mass[i] * (R * dR(R, std::abs(z)) + std::abs(z) * dz(R, std::abs(z)));
    }
    return w > 0 ? k2 / w : 0.0;
  };
  d.virial_halo = virial(ic.types[1]);
  d.virial_disc = virial(ic.types[2]);
  d.virial_bulge = virial(ic.types[3]);
  d.v200 = model.v200();
  d.m200 = model.m200();
  d.halo_scale = halo.scale;
  d.halo_rmax = rmax;

  const double fstar = 1.0 - model.gas_fraction();
  auto q_at = [&](double R) {
    return toomre_q(std::sqrt(std::max(0.0, dmom.sigma2(R, 0.0))), kappa2(dR, R), fstar * disc.surface_density(R), G);
  };
  d.q_min = 1e300;
  for (int k = 0; k <= 400; ++k) {
    const double R = disc.Rd * (0.2 + (10.0 - 0.2) * k / 400.0);
    const double q = q_at(R);
    if (q < d.q_min) {
      d.q_min = q;
      d.r_q_min = R;
    }
  }
  d.q_25 = q_at(2.5 * disc.Rd);
  {
    const double R0 = 2.5 * disc.Rd, w = 0.25 * disc.Rd;
    double n = 0, s2 = 0;
    for (std::size_t k = 0; k < d.n_disc; ++k) {
      const Vec3& x = ic.types[2].pos[k];
      const Vec3& v = ic.types[2].vel[k];
      const double R = std::hypot(x[0], x[1]);
      if (std::fabs(R - R0) > w) continue;
      const double vR = (x[0] * v[0] + x[1] * v[1]) / R;
      n += 1;
      s2 += vR * vR;
    }
    const double area = pi * ((R0 + w) * (R0 + w) - (R0 - w) * (R0 - w));
    if (n > 1) d.q_25_particles = toomre_q(std::sqrt(s2 / n), kappa2(dR, R0), n * d.m_disc / area, G);
  }
  // Rotation curve per component at z = 0.
  for (double R : {1.0, 2.5, 5.0, 8.5, 10.0, 15.0, 20.0, 30.0, 50.0, 100.0}) {
    d.rc_radii.push_back(R);
    auto vs = [&](const Spherical& s) { return s.mass > 0 ? std::sqrt(G * s.enclosed(R) / R) : 0.0; };
    double pd = 0, gd = 0, zd = 0;
    if (disc.mass > 0) model.disc_potential().evaluate(R, 0.0, pd, gd, zd);
    d.rc_halo.push_back(vs(halo));
    d.rc_bulge.push_back(vs(bulge));
    d.rc_hot.push_back(vs(hot));
    d.rc_disc.push_back(std::sqrt(std::max(0.0, fstar * R * gd)));
    d.rc_gas.push_back(std::sqrt(std::max(0.0, model.gas_fraction() * R * gd)));
    d.rc_total.push_back(std::sqrt(std::max(0.0, R * dR(R, 0.0))));
  }

  // Report and file attributes.
  char buf[4096];
  std::string& rep = d.report;
  std::snprintf(buf, sizeof buf,
                "milkyway: halo %s (scale %.4g h^-1 kpc, drawn to %.4g), bulge %s (scale %.4g), R_d = %.4g, z0 = %.4g\n"
                "  M200 = %.5g x 1e10 h^-1 Msun, r200 = %.5g h^-1 kpc, V200 = %.5g km/s\n",
                o.halo == HaloProfile::hernquist ? "hernquist" : "nfw", halo.scale, halo.rcut > 0 ? std::min(rmax, halo.rcut) : rmax,
                o.bulge == BulgeProfile::exponential ? "exponential" : "hernquist", bulge.scale, disc.Rd, disc.z0,
                d.m200, r200, d.v200);
  rep += buf;
  auto comp = [&](const char* name, int type, std::size_t n, double m, double M, double model_M) {
    std::snprintf(buf, sizeof buf, "  %-11s type %d  N = %6zu  m = %.4g  M = %.5g (model %.5g) x 1e10 h^-1 Msun\n", name,
                  type, n, m, M, model_M);
    rep += buf;
  };
  comp("halo", 1, d.n_halo, d.m_halo, d.mass_halo, halo.total());
  comp("disc stars", 2, d.n_disc, d.m_disc, d.mass_disc, fstar * disc.mass);
  comp("gas disc", 0, d.n_gas, d.m_gas, d.mass_gas, model.gas_fraction() * disc.mass);
  comp("bulge", 3, d.n_bulge, d.m_bulge, d.mass_bulge, bulge.total());
  comp("hot halo", 0, d.n_hot, d.m_hot, d.mass_hot, hot.total());
  std::snprintf(buf, sizeof buf,
                "  (halo and bulge drawn inside %.4g h^-1 kpc hold %.4f and %.4f of their model masses)\n"
                "  gas disc T = %.4g K (u = %.4g); hot halo T = %.4g K at 0.01 R_d, %.4g K at r200\n"
                "  Toomre Q of the stellar disc: min %.3f at R = %.3g h^-1 kpc; Q(2.5 R_d) = %.3f (model), %.3f (particles)\n"
                "  2K/|W| in the model potential: halo %.4f, disc %.4f, bulge %.4f (%zu spheroid particles at the v_esc cap)\n"
                "  mass where the Jeans <v_phi^2> < 0 was clipped to 0: halo %.4f, disc %.4f, bulge %.4f\n"
                "  rotation curve V_c(R, z=0) [km/s]:\n     R   total   halo   disc    gas  bulge    hot\n",
                rmax, f_halo, f_bulge, o.gas_temperature, u_disc, units.gas_temperature(d.hot_u_centre), d.hot_T_r200,
                d.q_min, d.r_q_min, d.q_25, d.q_25_particles, d.virial_halo, d.virial_disc, d.virial_bulge,
                d.n_widening_capped, d.clipped_halo, d.clipped_disc, d.clipped_bulge);
  rep += buf;
  for (std::size_t k = 0; k < d.rc_radii.size(); ++k) {
    std::snprintf(buf, sizeof buf, "  %5.4g %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f\n", d.rc_radii[k], d.rc_total[k],
                  d.rc_halo[k], d.rc_disc[k], d.rc_gas[k], d.rc_bulge[k], d.rc_hot[k]);
    rep += buf;
  }
  if (!rep.empty() && rep.back() == '\n') rep.pop_back();

  auto& a = ic.attributes;
  a["M200"] = {d.m200};
  a["R200"] = {r200};
  a["V200"] = {d.v200};
  a["HaloScale"] = {halo.scale};
  a["HaloProfileHernquist"] = {o.halo == HaloProfile::hernquist ? 1.0 : 0.0};
  a["BulgeProfileExponential"] = {o.bulge == BulgeProfile::exponential ? 1.0 : 0.0};
  a["BulgeScale"] = {bulge.scale};
  a["DiscScaleLength"] = {disc.Rd};
  a["DiscScaleHeight"] = {disc.z0};
  a["Concentration"] = {o.concentration};
  a["ComponentMasses_Halo_Disc_GasDisc_Bulge_HotHalo"] = {d.mass_halo, d.mass_disc, d.mass_gas, d.mass_bulge, d.mass_hot};
  a["ComponentCounts_Halo_Disc_GasDisc_Bulge_HotHalo"] = {double(d.n_halo), double(d.n_disc), double(d.n_gas),
                                                        double(d.n_bulge), double(d.n_hot)};
  a["ToomreQMin"] = {d.q_min};
  a["VirialRatioHalo"] = {d.virial_halo};
  a["VirialRatioDisc"] = {d.virial_disc};
  a["VirialRatioBulge"] = {d.virial_bulge};
  a["VelocityScale"] = {o.velocity_scale};
  a["JeansClippedMassHalo"] = {d.clipped_halo};
  a["JeansClippedMassDisc"] = {d.clipped_disc};
  a["JeansClippedMassBulge"] = {d.clipped_bulge};
  a["ToomreQMinRadius"] = {d.r_q_min};
  a["ToomreQ_2p5Rd"] = {d.q_25};
  a["ToomreQ_2p5Rd_Particles"] = {d.q_25_particles};
  a["GasDiscTemperature"] = {o.gas_temperature};
  a["RotationCurveRadii"] = d.rc_radii;
  a["RotationCurveTotal"] = d.rc_total;
  a["RotationCurveHalo"] = d.rc_halo;
  a["RotationCurveDisc"] = d.rc_disc;
  a["RotationCurveGasDisc"] = d.rc_gas;
  a["RotationCurveBulge"] = d.rc_bulge;
  a["RotationCurveHotHalo"] = d.rc_hot;
  a["Seed"] = {double(o.seed)};
  ic.description = "S06 Milky-Way equilibrium galaxy (SDH05 method): gas 0 (disc, hot halo), halo 1, disc 2, bulge 3";
  return res;
}

}  // namespace mpsph::ics
