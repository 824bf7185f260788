#include "milkyway_model.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_interp2d.h>
#include <gsl/gsl_sf_legendre.h>
#include <gsl/gsl_spline2d.h>

#include <algorithm>
#include <cmath>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::ics {

namespace {
constexpr double pi = constants::pi;
constexpr double kH0 = 0.1;  // 100 h km/s/Mpc in km/s per h^-1 kpc

// Bisection for a monotone increasing g on [lo, hi] with g(lo) <= y <= g(hi).
template <class F>
double invert(F g, double y, double lo, double hi) {
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < y ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double nfw_m(double x) { return std::log1p(x) - x / (1.0 + x); }

// ln cosh x without overflow.
double log_cosh(double x) {
  const double a = std::fabs(x);
  return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
}
}  // namespace

// ---------------------------------------------------------------- spherical

double Spherical::total() const {
  switch (kind) {
    case hernquist:
    case exponential:
      return mass;
    case nfw_truncated:
      return mass;
  }
  return mass;
}

// Hernquist truncated at rcut keeps the shape and puts `mass` inside rcut:
// the untruncated profile would have mass / f(rcut) in all.
static double hernquist_norm(const Spherical& s) {
  if (!(s.rcut > 0)) return s.mass;
  const double q = s.rcut / (s.rcut + s.scale);
  return s.mass / (q * q);
}

double Spherical::density(double r) const { return rcut > 0 && r > rcut ? 0.0 : density_continued(r); }

double Spherical::density_continued(double r) const {
  r = std::max(r, 1e-12 * scale);
  switch (kind) {
    case hernquist: {
      const double a = scale;
      return hernquist_norm(*this) * a / (2.0 * pi * r * std::pow(r + a, 3));
    }
    case nfw_truncated: {
      const double x = r / scale;
      const double rho_s = mass / (4.0 * pi * std::pow(scale, 3) * nfw_m(rcut / scale));
      return rho_s / (x * (1 + x) * (1 + x));
    }
    case exponential:
      return mass / (8.0 * pi * std::pow(scale, 3)) * std::exp(-r / scale);
  }
  return 0.0;
}

double Spherical::enclosed(double r) const {
  if (rcut > 0 && r >= rcut) return mass;
  switch (kind) {
    case hernquist: {
      const double q = r / (r + scale);
      return hernquist_norm(*this) * q * q;
    }
    case nfw_truncated:
      return mass * nfw_m(r / scale) / nfw_m(rcut / scale);
    case exponential: {
      const double s = r / scale;
      return mass * (s < 1e-4 ? s * s * s / 6.0 : -std::expm1(-s) - std::exp(-s) * s * (1.0 + 0.5 * s));
    }
  }
  return 0.0;
}

double Spherical::potential(double r, double G) const {
  if (rcut > 0 && r >= rcut) return -G * mass / r;
  const double a = scale;
  switch (kind) {
    case hernquist: {
      const double M = hernquist_norm(*this);
      const double edge = rcut > 0 ? a / ((rcut + a) * (rcut + a)) : 0.0;
      return -G * M * (1.0 / (r + a) - edge);
    }
    case nfw_truncated: {
      // -G M/m(c) [ln(1+x)/r - 1/(r_s + rcut)] inside rcut (continuous with -G M/r).
      const double x = r / a;
      const double l = x < 1e-6 ? (1.0 - 0.5 * x) / a : std::log1p(x) / r;
      return -G * mass / nfw_m(rcut / a) * (l - 1.0 / (a + rcut));
    }
    case exponential: {
      const double s = r / a;
      const double inner = r > 0 ? enclosed(r) / r : 0.0;
      return -G * (inner + mass * (1.0 + s) * std::exp(-s) / (2.0 * a));
    }
  }
  return 0.0;
}

double Spherical::radius_of_fraction(double f) const {
  f = std::clamp(f, 0.0, 1.0 - 1e-15);
  switch (kind) {
    case hernquist: {
      const double fc = rcut > 0 ? mass / hernquist_norm(*this) : 1.0;
      const double q = std::sqrt(f * fc);
      return scale * q / (1.0 - q);
    }
    case nfw_truncated: {
      const double target = f * nfw_m(rcut / scale);
      return scale * invert(nfw_m, target, 0.0, rcut / scale);
    }
    case exponential: {
      const double hi = rcut > 0 ? rcut : 200.0 * scale;
      return invert([this](double r) { return enclosed(r) / mass; }, f, 0.0, hi);
    }
  }
  return 0.0;
}

// --------------------------------------------------------------------- disc

double Disc::surface_density(double R) const { return mass / (2.0 * pi * Rd * Rd) * std::exp(-R / Rd); }

double Disc::vertical(double z) const {
  const double c = std::cosh(std::min(std::fabs(z) / z0, 350.0));
  return 1.0 / (2.0 * z0 * c * c);
}

double Disc::density(double R, double z) const { return surface_density(R) * vertical(z); }

double Disc::spherical_enclosed(double r) const {
  if (!(r > 0) || !(mass > 0)) return 0.0;
  struct P { const Disc* d; double r; } p{this, r};
  gsl_function f;
  f.function = [](double R, void* v) {
    const P& q = *static_cast<P*>(v);
    const double h = std::sqrt(std::max(0.0, q.r * q.r - R * R));
    return 2.0 * pi * R * q.d->surface_density(R) * std::tanh(h / q.d->z0);
  };
  f.params = &p;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(200);
  double res = 0, err = 0;
  gsl_integration_qag(&f, 0.0, r, 0.0, 1e-8, 200, GSL_INTEG_GAUSS31, w, &res, &err);
  gsl_integration_workspace_free(w);
  return res;
}

// ------------------------------------------------------------ disc potential

struct DiscPotential::Impl {
  Disc d;
  double G;
  int lmax;
  std::vector<double> r;                   // log-spaced radii
  std::vector<std::vector<double>> rho, A, B;  // per even l: rho_l, inner and outer integrals

  double sigma(double R) const { return d.surface_density(R); }
  double H(double z) const { return 0.5 * d.z0 * log_cosh(z / d.z0); }
  double dH(double z) const { return 0.5 * std::tanh(z / d.z0); }

  // Density left after subtracting the Laplacian of 4 pi G Sigma(r) H(z) / (4 pi G).
  double residual(double R, double z) const {
    const double rr = std::sqrt(R * R + z * z);
    const double S = sigma(rr), S1 = -S / d.Rd, S2 = S / (d.Rd * d.Rd);
    const double zeta = d.vertical(z);
    return sigma(R) * zeta - (S * zeta + H(z) * (S2 + 2.0 * S1 / rr) + 2.0 * S1 * dH(z) * z / rr);
  }

  // Phi_l and dPhi_l/dr at radius x.
  void multipole(int l, double x, double& phi, double& dphi) const {
    const std::size_t n = r.size();
    const auto& rl = rho[l / 2];
    double a, b;
    if (x >= r.back()) {
      a = A[l / 2].back();
      b = 0.0;
    } else if (x <= r.front()) {
      // rho_l ~ const inside r_min: A = rho r^(l+3)/(l+3)
      a = rl[0] * std::pow(x, l + 3) / (l + 3);
      b = B[l / 2][0] + (l == 2 ? rl[0] * std::log(r[0] / x)
                                : rl[0] * (std::pow(r[0], 2 - l) - std::pow(x, 2 - l)) / (2 - l));
    } else {
      const std::size_t k = std::min<std::size_t>(
          n - 2, std::size_t(std::upper_bound(r.begin(), r.end(), x) - r.begin()) - 1);
      const double t = std::log(x / r[k]) / std::log(r[k + 1] / r[k]);
      const double rm = rl[k] + t * (rl[k + 1] - rl[k]);
      a = A[l / 2][k] + 0.5 * (rl[k] + rm) * (std::pow(x, l + 3) - std::pow(r[k], l + 3)) / (l + 3);
      const double seg = l == 2 ? std::log(x / r[k]) : (std::pow(x, 2 - l) - std::pow(r[k], 2 - l)) / (2 - l);
      b = B[l / 2][k] - 0.5 * (rl[k] + rm) * seg;
    }
    const double c = -4.0 * pi * G / (2 * l + 1);
    phi = c * (std::pow(x, -l - 1) * a + std::pow(x, l) * b);
    dphi = c * (-(l + 1) * std::pow(x, -l - 2) * a + (l > 0 ? l * std::pow(x, l - 1) * b : 0.0));
  }
};

DiscPotential::DiscPotential(const Disc& d, double G, int l_max) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.d = d;
  m.G = G;
  m.lmax = l_max - l_max % 2;
  const std::size_t nr = 2000, nmu = 128;
  const double rmin = 1e-4 * d.Rd, rmax = 80.0 * d.Rd;
  m.r.resize(nr);
  for (std::size_t k = 0; k < nr; ++k) m.r[k] = rmin * std::pow(rmax / rmin, double(k) / (nr - 1));
  const int nl = m.lmax / 2 + 1;
  m.rho.assign(nl, std::vector<double>(nr, 0.0));
  gsl_integration_glfixed_table* gl = gsl_integration_glfixed_table_alloc(nmu);
  std::vector<double> P(m.lmax + 1);
  for (std::size_t j = 0; j < nmu; ++j) {
    double mu, w;
    gsl_integration_glfixed_point(0.0, 1.0, j, &mu, &w, gl);
    gsl_sf_legendre_Pl_array(m.lmax, mu, P.data());
    const double st = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    for (std::size_t k = 0; k < nr; ++k) {
      const double rho = m.residual(m.r[k] * st, m.r[k] * mu);
      // even l, rho even in mu: rho_l = (2l+1) int_0^1 rho P_l dmu
      for (int l = 0; l <= m.lmax; l += 2) m.rho[l / 2][k] += (2 * l + 1) * w * rho * P[l];
    }
  }
  gsl_integration_glfixed_table_free(gl);
  m.A.assign(nl, std::vector<double>(nr, 0.0));
  m.B.assign(nl, std::vector<double>(nr, 0.0));
  for (int l = 0; l <= m.lmax; l += 2) {
    auto& rl = m.rho[l / 2];
    auto& A = m.A[l / 2];
    auto& B = m.B[l / 2];
    // Segment integrals exact for piecewise-constant (mean) rho_l times the power law.
    A[0] = rl[0] * std::pow(m.r[0], l + 3) / (l + 3);
    for (std::size_t k = 0; k + 1 < nr; ++k)
      A[k + 1] = A[k] + 0.5 * (rl[k] + rl[k + 1]) * (std::pow(m.r[k + 1], l + 3) - std::pow(m.r[k], l + 3)) / (l + 3);
    B[nr - 1] = 0.0;
    for (std::size_t k = nr - 1; k > 0; --k) {
      const double seg = l == 2 ? std::log(m.r[k] / m.r[k - 1])
                                : (std::pow(m.r[k], 2 - l) - std::pow(m.r[k - 1], 2 - l)) / (2 - l);
      B[k - 1] = B[k] + 0.5 * (rl[k] + rl[k - 1]) * seg;
    }
  }
}

DiscPotential::~DiscPotential() = default;

void DiscPotential::evaluate(double R, double z, double& phi, double& dR, double& dz) const {
  const Impl& m = *impl_;
  const double az = std::fabs(z);
  const double r = std::max(std::sqrt(R * R + az * az), 1e-9 * m.d.Rd);
  const double mu = az / r;
  const double S = m.sigma(r), S1 = -S / m.d.Rd;
  const double H = m.H(az), H1 = m.dH(az);
  const double c = 4.0 * pi * m.G;
  phi = c * S * H;
  dR = c * S1 * (R / r) * H;
  double dzp = c * (S1 * (az / r) * H + S * H1);
  std::vector<double> P(m.lmax + 1), dP(m.lmax + 1);
  gsl_sf_legendre_Pl_deriv_array(m.lmax, std::min(mu, 1.0), P.data(), dP.data());
  const double dr_dR = R / r, dr_dz = az / r, dmu_dR = -az * R / (r * r * r), dmu_dz = R * R / (r * r * r);
  for (int l = 0; l <= m.lmax; l += 2) {
    double pl, dpl;
    m.multipole(l, r, pl, dpl);
    phi += pl * P[l];
    dR += dpl * P[l] * dr_dR + pl * dP[l] * dmu_dR;
    dzp += dpl * P[l] * dr_dz + pl * dP[l] * dmu_dz;
  }
  dz = z < 0 ? -dzp : dzp;
}

// --------------------------------------------------------------- mass model

MassModel::MassModel(const MilkyWayOptions& o, double G) : G_(G) {
  constexpr double u = 1e10;  // h^-1 Msun per internal mass unit
  if (!(o.halo_mass > 0) || o.disc_mass < 0 || o.bulge_mass < 0 || o.hot_halo_mass < 0 ||
      !(o.gas_fraction >= 0 && o.gas_fraction <= 1) || !(o.concentration > 0) || !(o.disc_scale_length > 0) ||
      !(o.disc_scale_height > 0) || !(o.bulge_scale > 0))
    throw Error("milkyway: need halo mass > 0, other masses >= 0, gas fraction in [0,1], positive scales");
  gas_fraction_ = o.gas_fraction;
  // r200 of the whole galaxy: M200 = sum of the components, rho = 200 rho_crit.
  m200_ = (o.halo_mass + o.disc_mass + o.bulge_mass + o.hot_halo_mass) / u;
  r200_ = std::cbrt(G * m200_ / (100.0 * kH0 * kH0));
  v200_ = std::sqrt(G * m200_ / r200_);
  const double c = o.concentration, rs = r200_ / c;
  if (o.halo == HaloProfile::hernquist) {
    // SDH05: the Hernquist halo with the NFW(c) inner density, a = r_s sqrt(2 [ln(1+c) - c/(1+c)]).
    const double a = rs * std::sqrt(2.0 * nfw_m(c));
    halo_ = {Spherical::hernquist, o.halo_mass / u, a, 0.0};
    hot_ = {Spherical::hernquist, o.hot_halo_mass / u, a, r200_};
  } else {
    halo_ = {Spherical::nfw_truncated, o.halo_mass / u, rs, r200_};
    hot_ = {Spherical::nfw_truncated, o.hot_halo_mass / u, rs, r200_};
  }
  bulge_ = {o.bulge == BulgeProfile::exponential ? Spherical::exponential : Spherical::hernquist, o.bulge_mass / u,
            o.bulge_scale, 0.0};
  disc_ = {o.disc_mass / u, o.disc_scale_length, o.disc_scale_height};
  disc_pot_ = std::make_shared<DiscPotential>(disc_, G);
}

void MassModel::exact(double R, double z, double& phi, double& dR, double& dz) const {
  const double r = std::max(std::sqrt(R * R + z * z), 1e-12);
  phi = 0;
  double g = 0;  // dPhi/dr of the spherical parts
  for (const Spherical* s : {&halo_, &bulge_, &hot_}) {
    if (!(s->mass > 0)) continue;
    phi += s->potential(r, G_);
    g += G_ * s->enclosed(r) / (r * r);
  }
  dR = g * R / r;
  dz = g * z / r;
  if (disc_.mass > 0) {
    double p, a, b;
    disc_pot_->evaluate(R, z, p, a, b);
    phi += p;
    dR += a;
    dz += b;
  }
}

double MassModel::enclosed_total(double r) const {
  return halo_.enclosed(r) + bulge_.enclosed(r) + hot_.enclosed(r) + disc_.spherical_enclosed(r);
}

// ---------------------------------------------------------------------- grid

struct GridField::Impl {
  std::vector<double> u, v, z;
  double s = 1;
  gsl_spline2d* spline = nullptr;
  gsl_interp_accel* xa = nullptr;
  gsl_interp_accel* ya = nullptr;
  ~Impl() {
    if (spline) gsl_spline2d_free(spline);
    if (xa) gsl_interp_accel_free(xa);
    if (ya) gsl_interp_accel_free(ya);
  }
};

GridField::GridField(std::vector<double> u, std::vector<double> v, std::vector<double> values, double s, bool bicubic)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.u = std::move(u);
  m.v = std::move(v);
  m.z = std::move(values);
  m.s = s;
  m.spline = gsl_spline2d_alloc(bicubic ? gsl_interp2d_bicubic : gsl_interp2d_bilinear, m.u.size(), m.v.size());
  gsl_spline2d_init(m.spline, m.u.data(), m.v.data(), m.z.data(), m.u.size(), m.v.size());
  m.xa = gsl_interp_accel_alloc();
  m.ya = gsl_interp_accel_alloc();
}
GridField::~GridField() = default;
GridField::GridField(GridField&&) noexcept = default;

double GridField::operator()(double R, double z) const {
  const Impl& m = *impl_;
  const double u = std::clamp(std::asinh(std::fabs(R) / m.s), m.u.front(), m.u.back());
  const double v = std::clamp(std::asinh(std::fabs(z) / m.s), m.v.front(), m.v.back());
  return gsl_spline2d_eval(m.spline, u, v, m.xa, m.ya);
}

GridField PotentialGrid::field(const std::vector<double>& values, bool bicubic) const {
  return GridField(u, v, values, s, bicubic);
}

PotentialGrid make_potential_grid(const MassModel& m, std::size_t n, double rmax) {
  if (n < 16) throw Error("milkyway: the (R, z) grid needs at least 16 nodes per axis");
  PotentialGrid g;
  g.s = 1e-3 * m.disc().Rd;
  const double umax = std::asinh(rmax / g.s);
  for (std::size_t i = 0; i < n; ++i) {
    g.u.push_back(umax * double(i) / double(n - 1));
    g.R.push_back(g.s * std::sinh(g.u.back()));
  }
  g.v = g.u;
  g.z = g.R;
  g.phi.resize(n * n);
  g.dR.resize(n * n);
  g.dz.resize(n * n);
  for (std::size_t iz = 0; iz < n; ++iz)
    for (std::size_t iR = 0; iR < n; ++iR) {
      const std::size_t k = g.at(iR, iz);
      m.exact(g.R[iR], g.z[iz], g.phi[k], g.dR[k], g.dz[k]);
    }
  return g;
}

}  // namespace mpsph::ics
