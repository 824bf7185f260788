// The Milky-Way IC (ics/milkyway*): particle numbers and masses per
// component, the sampled disc structure, the potential grid and the disc
// potential against independent closed forms and integrals, the Jeans
// dispersion and hot-halo temperature of a Hernquist sphere against
// Hernquist (1990), Toomre Q, and --scale-particles.

#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include <cmath>
#include <random>

#include "milkyway.hpp"
#include "milkyway_jeans.hpp"
#include "milkyway_model.hpp"
#include "mpsph/core/units.hpp"

using namespace mpsph::ics;

namespace {

const double G = mpsph::Units{}.G();

const MilkyWayResult& defaults() {
  static const MilkyWayResult r = make_milkyway(MilkyWayOptions{});
  return r;
}

// Only a Hernquist halo (and, if asked, a test-particle hot halo of the same shape).
MilkyWayOptions halo_only(double hot_fraction = 0) {
  MilkyWayOptions o;
  o.disc_mass = 0;
  o.bulge_mass = 0;
  o.hot_halo_mass = hot_fraction * o.halo_mass;
  return o;
}

// Hernquist (1990) eq. 10: isotropic sigma_r^2, in units of G M / a, at x = r/a.
double hernquist_sigma2(double x) {
  return (12.0 * x * std::pow(1 + x, 3) * std::log((1 + x) / x) -
          x / (1 + x) * (25 + 52 * x + 42 * x * x + 12 * x * x * x)) / 12.0;
}

}  // namespace

TEST(MilkyWayIC, DefaultsHaveThePapersCountsMassesAndTypes) {
  const auto& r = defaults();
  const auto& p = r.particles;
  const auto& d = r.diagnostics;
  EXPECT_EQ(d.n_halo, 30000u);
  EXPECT_EQ(d.n_disc, 23400u);
  EXPECT_EQ(d.n_gas, 19500u);
  EXPECT_EQ(d.n_bulge, 8667u);
  EXPECT_EQ(d.n_hot, 29500u);
  EXPECT_EQ(p.types[0].size(), 19500u + 29500u);
  EXPECT_EQ(p.types[1].size(), 30000u);
  EXPECT_EQ(p.types[2].size(), 23400u);
  EXPECT_EQ(p.types[3].size(), 8667u);
  EXPECT_EQ(p.types[4].size(), 0u);  // no star of the run's kind: old stars make no SNe/metals
  auto sum = [](const TypeParticles& t, std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t k = b; k < e; ++k) s += t.mass[k];
    return s;
  };
  // S06 §4 masses (1e10 h^-1 Msun): disc 3.51, gas disc 0.39, bulge 1.3, hot halo 0.59.
  EXPECT_NEAR(sum(p.types[2], 0, 23400), 3.51, 1e-9);
  EXPECT_NEAR(sum(p.types[0], 0, 19500), 0.39, 1e-9);
  EXPECT_NEAR(sum(p.types[0], 19500, 49000), 0.59, 1e-9);
  EXPECT_NEAR(sum(p.types[3], 0, 8667), 1.3, 1e-6);
  // Particle masses of the paper: disc/bulge 1.5e6, gas 2e5 h^-1 Msun.
  EXPECT_NEAR(p.types[2].mass[0], 1.5e-4, 1e-9);
  EXPECT_NEAR(p.types[0].mass[0], 2.0e-5, 1e-9);
  // Halo: the Hernquist mass inside 10 r200 (9e11 x (r/(r+a))^2).
  const double rmax = 10 * d.r200, a = d.halo_scale;
  EXPECT_NEAR(sum(p.types[1], 0, 30000), 90.0 * std::pow(rmax / (rmax + a), 2), 1e-9);
  EXPECT_NEAR(d.r200, 160.3, 0.5);  // physics.md §10.2: r200 ~ 160 h^-1 kpc
  EXPECT_NEAR(a, 29.78, 0.1);       // a = 29.78 h^-1 kpc for c = 9 (r200 = 160.3 here)
  // Centre of mass at rest at the origin.
  double m = 0, x = 0, v = 0;
  for (int t = 0; t < 6; ++t)
    for (std::size_t k = 0; k < p.types[t].size(); ++k) {
      m += p.types[t].mass[k];
      x += p.types[t].mass[k] * p.types[t].pos[k][0];
      v += p.types[t].mass[k] * p.types[t].vel[k][1];
    }
  EXPECT_NEAR(x / m, 0.0, 1e-9);
  EXPECT_NEAR(v / m, 0.0, 1e-9);
}

TEST(MilkyWayIC, DiscScaleLengthAndHeightAreRecoveredFromTheParticles) {
  const auto& t = defaults().particles.types[2];
  const double n = double(t.size());
  double sR = 0, sz = 0, inside = 0;
  for (const auto& x : t.pos) {
    sR += std::hypot(x[0], x[1]);
    sz += std::fabs(x[2]);
    inside += std::fabs(x[2]) < 0.5 ? 1 : 0;
  }
  // R of an exponential disc is Gamma(2, R_d): R_d = <R>/2, relative error 1/sqrt(2N).
  const double Rd = sR / n / 2.0;
  EXPECT_NEAR(Rd / 2.5, 1.0, 5.0 / std::sqrt(2 * n));
  // |z| of sech^2(z/z0): <|z|> = z0 ln 2, relative error sqrt(pi^2/12 - ln^2 2)/ln 2/sqrt(N) = 0.844/sqrt(N).
  const double z0 = sz / n / std::log(2.0);
  EXPECT_NEAR(z0 / 0.5, 1.0, 5.0 * 0.844 / std::sqrt(n));
  // and its shape: P(|z| < z0) = tanh(1), binomial error.
  const double p = std::tanh(1.0);
  EXPECT_NEAR(inside / n, p, 5.0 * std::sqrt(p * (1 - p) / n));
}

TEST(MilkyWayIC, GridPotentialAndForcesOfAHernquistSphereMatchTheClosedForm) {
  const MilkyWayOptions o = halo_only();
  const MassModel m(o, G);
  const PotentialGrid g = make_potential_grid(m, 256, 10 * m.r200());
  const GridField phi = g.field(g.phi, true), dR = g.field(g.dR, true), dz = g.field(g.dz, true);
  const double M = 90.0, a = m.halo().scale;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> lr(std::log(0.05), std::log(1000.0)), ct(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double r = std::exp(lr(rng)), c = ct(rng), R = r * std::sqrt(1 - c * c), z = r * c;
    const double g_r = G * M / ((r + a) * (r + a));
    EXPECT_NEAR(phi(R, z) / (-G * M / (r + a)), 1.0, 1e-4) << "r = " << r;
    EXPECT_NEAR(dR(R, z), g_r * R / r, 1e-3 * g_r) << "r = " << r;
    EXPECT_NEAR(dz(R, z), g_r * z / r, 1e-3 * g_r) << "r = " << r;
  }
}

// A razor-thin exponential disc: V_c^2 = 4 pi G Sigma0 R_d y^2 [I0 K0 - I1 K1], y = R/(2 R_d)
// (Freeman 1970). The sech^2 disc's midplane V_c falls below it by about
// 0.5 (z0/R_d) at R = R_d (less outward): measured 0.46 % for z0 = 0.01 R_d,
// 0.046 % for z0 = 0.001 R_d (the case tested, bound 0.1 %).
TEST(MilkyWayIC, ThinDiscMidplaneRotationMatchesFreeman) {
  const Disc d{3.9, 2.5, 0.0025};
  const DiscPotential pot(d, G);
  const double sigma0 = d.mass / (2 * M_PI * d.Rd * d.Rd);
  for (double R : {2.5, 5.0, 7.5, 10.0, 15.0}) {
    const double y = R / (2 * d.Rd);
    const double v2 = 4 * M_PI * G * sigma0 * d.Rd * y * y *
                      (gsl_sf_bessel_I0(y) * gsl_sf_bessel_K0(y) - gsl_sf_bessel_I1(y) * gsl_sf_bessel_K1(y));
    double p, gR, gz;
    pot.evaluate(R, 0.0, p, gR, gz);
    EXPECT_NEAR(std::sqrt(R * gR / v2), 1.0, 1e-3) << "R = " << R;
  }
}

// The default sech^2 disc against the Bessel-integral form (Binney & Tremaine
// 2.6): dPhi/dR(R, 0) = 2 pi G int k J1(kR) Sigma~(k) Z(k) dk, with
// Sigma~(k) = Sigma0 R_d^2 (1 + k^2 R_d^2)^-3/2 and Z(k) = int zeta(z) e^-k|z| dz
// = int_0^1 exp(-k z0 atanh t) dt, integrated independently with GSL.
TEST(MilkyWayIC, ThickDiscMidplaneForceMatchesTheBesselIntegral) {
  const Disc d{3.9, 2.5, 0.5};
  const DiscPotential pot(d, G);
  struct P { double R, Rd, z0; } par{0, d.Rd, d.z0};
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(20000);
  gsl_integration_workspace* w2 = gsl_integration_workspace_alloc(1000);
  struct Q { P* p; gsl_integration_workspace* w2; } q{&par, w2};
  gsl_function f;
  f.params = &q;
  f.function = [](double k, void* v) {
    const Q& in = *static_cast<Q*>(v);
    struct K { double k, z0; } kk{k, in.p->z0};
    gsl_function zf;
    zf.params = &kk;
    zf.function = [](double t, void* vv) {
      const K& c = *static_cast<K*>(vv);
      return t >= 1 ? 0.0 : std::exp(-c.k * c.z0 * std::atanh(t));
    };
    double Z, err;
    gsl_integration_qag(&zf, 0, 1, 0, 1e-10, 1000, GSL_INTEG_GAUSS31, in.w2, &Z, &err);
    return k * gsl_sf_bessel_J1(k * in.p->R) * std::pow(1 + k * k * in.p->Rd * in.p->Rd, -1.5) * Z;
  };
  const double sigma0 = d.mass / (2 * M_PI * d.Rd * d.Rd);
  for (double R : {1.0, 2.5, 5.0, 10.0, 20.0}) {
    par.R = R;
    double I, err;
    gsl_integration_qag(&f, 0, 200.0, 0, 1e-8, 20000, GSL_INTEG_GAUSS61, w, &I, &err);
    const double expect = 2 * M_PI * G * sigma0 * d.Rd * d.Rd * I;
    double p, gR, gz;
    pot.evaluate(R, 0.0, p, gR, gz);
    EXPECT_NEAR(gR / expect, 1.0, 1e-3) << "R = " << R;  // measured <= 8e-5
  }
  gsl_integration_workspace_free(w);
  gsl_integration_workspace_free(w2);
}

TEST(MilkyWayIC, JeansDispersionOfAHernquistSphereMatchesHernquist1990) {
  const MassModel m(halo_only(), G);
  const PotentialGrid g = make_potential_grid(m, 256, 10 * m.r200());
  const GridField dR = g.field(g.dR, true);
  const Spherical& h = m.halo();
  const ComponentMoments mom = jeans_moments(g, dR, [&](double R, double z) { return h.density(std::hypot(R, z)); }, false);
  const double a = h.scale, unit = G * h.mass / a;
  for (double r : {0.1, 1.0, 5.0, 20.0, 60.0, 150.0})
    for (double c : {0.0, 0.5, 0.9}) {
      const double R = r * std::sqrt(1 - c * c), z = r * c;
      const double s2 = hernquist_sigma2(r / a) * unit;
      EXPECT_NEAR(mom.sigma2(R, z) / s2, 1.0, 2e-3) << "r = " << r << " cos = " << c;  // measured <= 3e-4
      // isotropic: <v_phi^2> = sigma^2 (no streaming for the halo)
      EXPECT_NEAR(mom.sigma_phi2(R, z) / s2, 1.0, 5e-3) << "r = " << r << " cos = " << c;  // measured <= 1e-3
    }
}

// The realised particles, not only the model, must carry the Jeans moments:
// Gaussians redrawn above 0.95 v_esc lost 3-7 % of <v^2> at r > a/3 (and the
// halo contracted in the equilibrium runs) until the widening of milkyway.cpp.
TEST(MilkyWayIC, SampledHaloParticlesCarryTheJeansSecondMoment) {
  MilkyWayOptions o = halo_only();
  o.n_halo = 200000;
  const MilkyWayResult r = make_milkyway(o);
  const TypeParticles& h = r.particles.types[1];
  const MassModel m(o, G);
  const double a = m.halo().scale, unit = G * m.halo().mass / a;
  for (auto [lo, hi] : {std::pair{0.15, 0.5}, {0.5, 1.5}, {1.5, 4.0}}) {
    double v2 = 0, s2 = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const auto& x = h.pos[i];
      const double rr = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / a;
      if (rr < lo || rr >= hi) continue;
      const auto& v = h.vel[i];
      v2 += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      s2 += 3.0 * hernquist_sigma2(rr) * unit;
      ++n;
    }
    ASSERT_GT(n, 10000u);
    // Poisson noise of <v^2> over n: sqrt(2/3n) < 0.5 %
    EXPECT_NEAR(v2 / s2, 1.0, 0.015) << "r/a in [" << lo << ", " << hi << "), n = " << n;
  }
}

// Halo and bulge: no net momentum inside any sphere about the centre (a net
// drift of the inner halo against the disc made the components slosh by
// ~1 h^-1 kpc) and no net angular momentum (the far particles' random L).
TEST(MilkyWayIC, SpheroidsHaveNoNetMomentumInsideAnyRadiusAndNoNetSpin) {
  const ICParticles& ic = defaults().particles;
  for (int type : {1, 3}) {
    const TypeParticles& t = ic.types[type];
    for (double rmax : {2.0, 10.0, 50.0, 1e9}) {
      double p[3] = {0, 0, 0}, L[3] = {0, 0, 0}, scale = 0, lscale = 0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const auto &x = t.pos[i], &v = t.vel[i];
        if (std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) >= rmax) continue;
        const double m = t.mass[i];
        for (int k = 0; k < 3; ++k) p[k] += m * v[k];
        L[0] += m * (x[1] * v[2] - x[2] * v[1]);
        L[1] += m * (x[2] * v[0] - x[0] * v[2]);
        L[2] += m * (x[0] * v[1] - x[1] * v[0]);
        scale += m * std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        lscale += m * std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) *
                  std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      }
      ASSERT_GT(scale, 0) << "type " << type << " r < " << rmax;
      // 1e-3, not rounding: an odd count leaves one particle unpaired, and putting
      // the component at rest at the origin shifts the pairs by its x / N (the
      // (-x, v) pairs of the first version gave ~5e-2 inside 10 h^-1 kpc)
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(p[k]) / scale, 1e-3) << "type " << type << " r < " << rmax;
      if (rmax > 1e8) {
        for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(L[k]) / lscale, 1e-8) << "type " << type;
      }
    }
  }
}

// The bulge's moments in the spherical part of the model (halo + exponential
// bulge, no disc) against the isotropic spherical Jeans integral
// sigma_r^2 = (1/rho) int_r^inf rho G M(<r')/r'^2 dr' (GSL, independent of the grid).
TEST(MilkyWayIC, JeansDispersionOfTheBulgeInHaloAndBulgeMatchesTheSphericalIntegral) {
  MilkyWayOptions o = halo_only();
  o.bulge_mass = 1.3e10;
  const MassModel m(o, G);
  const PotentialGrid g = make_potential_grid(m, 256, 10 * m.r200());
  const GridField dR = g.field(g.dR, true);
  const Spherical &b = m.bulge(), &h = m.halo();
  const ComponentMoments mom = jeans_moments(g, dR, [&](double R, double z) { return b.density(std::hypot(R, z)); }, false);
  struct P { const Spherical *b, *h; double G; } par{&b, &h, G};
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(1000);
  gsl_function F;
  F.function = [](double r, void* v) {
    const P& q = *static_cast<P*>(v);
    return q.b->density(r) * q.G * (q.b->enclosed(r) + q.h->enclosed(r)) / (r * r);
  };
  F.params = &par;
  for (double r : {0.05, 0.2, 0.5, 1.0, 2.0, 4.0}) {
    double I = 0, err = 0;
    gsl_integration_qagiu(&F, r, 0, 1e-10, 1000, ws, &I, &err);
    const double s2 = I / b.density(r);
    for (double c : {0.0, 0.5, 0.9}) {
      const double R = r * std::sqrt(1 - c * c), z = r * c;
      EXPECT_NEAR(mom.sigma2(R, z) / s2, 1.0, 3e-3) << "r = " << r << " cos = " << c;
      EXPECT_NEAR(mom.sigma_phi2(R, z) / s2, 1.0, 1e-2) << "r = " << r << " cos = " << c;
    }
  }
  gsl_integration_workspace_free(ws);
}

// Where the Jeans solution exists everywhere (a light disc: nothing clipped),
// the sampled halo and bulge are virial in the model potential. With the
// paper's 3.9e10 disc, 19 % of the bulge's mass has <v_phi^2> < 0 and its
// 2K/|W| is 1.02-1.04 (docs/validation.md, Milky-Way equilibrium).
TEST(MilkyWayIC, SpheroidsAreVirialWhereTheJeansSolutionExists) {
  MilkyWayOptions o;
  o.disc_mass = 1e9;
  o.hot_halo_mass = 0;
  o.n_bulge = 200000;
  const MilkyWayDiagnostics d = make_milkyway(o).diagnostics;
  EXPECT_LT(d.clipped_bulge, 1e-3);
  EXPECT_EQ(d.clipped_halo, 0.0);
  // seeds 1-3 gave bulge 0.9933 / 1.0011 / 0.9993, disc 0.9995 / 1.0008 / 1.0019,
  // halo 0.9941 / 1.0134 / 1.0039 (30 000 particles, its far ones dominate K and W)
  EXPECT_NEAR(d.virial_bulge, 1.0, 0.01);
  EXPECT_NEAR(d.virial_disc, 1.0, 0.01);
  EXPECT_NEAR(d.virial_halo, 1.0, 0.02);
  const MilkyWayDiagnostics paper = defaults().diagnostics;
  EXPECT_GT(paper.clipped_bulge, 0.0);  // reported, not hidden
}

TEST(MilkyWayIC, HotHaloTemperatureInAHernquistHaloMatchesTheClosedForm) {
  // A hot halo of 1e-6 of the halo mass: its self-gravity changes T by ~1e-6.
  const MassModel m(halo_only(1e-6), G);
  const SphericalJeans t(m, m.hot());
  const double a = m.halo().scale, unit = G * m.halo().mass / a;
  for (double r : {0.05, 0.5, 3.0, 10.0, 30.0, 80.0, 160.0}) {
    EXPECT_NEAR(t.p_over_rho(r) / (hernquist_sigma2(r / a) * unit), 1.0, 1e-3) << "r = " << r;  // measured <= 6e-5
  }
}

TEST(MilkyWayIC, ToomreQOfTheDefaultDiscIsFiniteAndAboveOne) {
  const auto& d = defaults().diagnostics;
  EXPECT_TRUE(std::isfinite(d.q_25));
  EXPECT_GT(d.q_25, 1.0);
  EXPECT_GT(d.q_min, 1.0);
  // the particles' Q at 2.5 R_d (sigma_R from their v_R) agrees with the model's within sampling noise
  EXPECT_NEAR(d.q_25_particles / d.q_25, 1.0, 0.1);
  // the rotation curve is ~flat, 200-230 km/s, between 5 and 20 h^-1 kpc
  for (std::size_t k = 0; k < d.rc_radii.size(); ++k)
    if (d.rc_radii[k] >= 5 && d.rc_radii[k] <= 20) {
      EXPECT_GT(d.rc_total[k], 200.0);
      EXPECT_LT(d.rc_total[k], 235.0);
    }
}

TEST(MilkyWayIC, DiscStarsRotateWithTheJeansStreamingVelocity) {
  const auto& r = defaults();
  const auto& t = r.particles.types[2];
  // Mean v_phi in 2-3 R_d below V_c (asymmetric drift) but within 25 %.
  double s = 0, n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto& x = t.pos[k];
    const auto& v = t.vel[k];
    const double R = std::hypot(x[0], x[1]);
    if (R < 5 || R > 7.5) continue;
    s += (x[0] * v[1] - x[1] * v[0]) / R;
    n += 1;
  }
  const double vc = r.diagnostics.rc_total[2] /* R = 5 */;
  EXPECT_LT(s / n, vc);
  EXPECT_GT(s / n, 0.75 * vc);
}

TEST(MilkyWayIC, ScaleParticlesQuartersEveryCountAndKeepsTheMasses) {
  MilkyWayOptions o;
  o.scale_particles = 0.25;
  const auto r = make_milkyway(o);
  const auto& d = r.diagnostics;
  EXPECT_EQ(d.n_halo, 7500u);
  EXPECT_EQ(d.n_disc, 5850u);
  EXPECT_EQ(d.n_gas, 4875u);
  EXPECT_EQ(d.n_bulge, 2167u);
  EXPECT_EQ(d.n_hot, 7375u);
  std::size_t n = 0;
  for (const auto& t : r.particles.types) n += t.size();
  EXPECT_EQ(n, 27767u);
  const auto& f = defaults().diagnostics;
  EXPECT_NEAR(d.mass_disc, f.mass_disc, 1e-9);
  EXPECT_NEAR(d.mass_gas, f.mass_gas, 1e-9);
  EXPECT_NEAR(d.mass_hot, f.mass_hot, 1e-9);
  EXPECT_NEAR(d.mass_halo, f.mass_halo, 1e-9);
  EXPECT_NEAR(d.mass_bulge, f.mass_bulge, 1e-6);
}

TEST(MilkyWayIC, SameSeedSameParticles) {
  MilkyWayOptions o;
  o.scale_particles = 0.02;
  const auto a = make_milkyway(o), b = make_milkyway(o);
  ASSERT_EQ(a.particles.types[2].size(), b.particles.types[2].size());
  for (std::size_t k = 0; k < a.particles.types[2].size(); ++k)
    EXPECT_EQ(a.particles.types[2].pos[k], b.particles.types[2].pos[k]);
}
