#include "milkyway_jeans.hpp"

#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>

namespace mpsph::ics {

namespace {
// int_{x_j}^{x_{j+1}} of the monotone (Steffen) interpolant of y: no overshoot
// where the integrand falls by orders of magnitude between nodes.
std::vector<double> segment_integrals(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> seg(x.size() - 1, 0.0);
  gsl_interp_accel* acc = gsl_interp_accel_alloc();
  gsl_spline* sp = gsl_spline_alloc(gsl_interp_steffen, x.size());
  gsl_spline_init(sp, x.data(), y.data(), x.size());
  for (std::size_t j = 0; j + 1 < x.size(); ++j) seg[j] = gsl_spline_eval_integ(sp, x[j], x[j + 1], acc);
  gsl_spline_free(sp);
  gsl_interp_accel_free(acc);
  return seg;
}
}  // namespace

double omega2(const GridField& dphi_dR, double R) { return R > 0 ? dphi_dR(R, 0.0) / R : 0.0; }

double kappa2(const GridField& dphi_dR, double R) {
  if (!(R > 0)) return 0.0;
  const double d = 1e-2 * R;
  const double g = dphi_dR(R, 0.0);
  const double g2 = (dphi_dR(R + d, 0.0) - dphi_dR(R - d, 0.0)) / (2.0 * d);
  return 3.0 * g / R + g2;
}

double toomre_q(double sigma_R, double k2, double sigma_star, double G) {
  return sigma_R * std::sqrt(std::max(0.0, k2)) / (3.36 * G * sigma_star);
}

ComponentMoments jeans_moments(const PotentialGrid& g, const GridField& dphi_dR,
                               const std::function<double(double, double)>& density, bool epicyclic) {
  const std::size_t nR = g.nR(), nz = g.nz();
  std::vector<double> rho(nR * nz), I(nR * nz, 0.0);
  for (std::size_t iz = 0; iz < nz; ++iz)
    for (std::size_t iR = 0; iR < nR; ++iR) rho[g.at(iR, iz)] = density(g.R[iR], g.z[iz]);
  // rho sigma_z^2 = int_z^inf rho dPhi/dz dz, integrated in v = asinh(z/s).
  std::vector<double> f(nz);
  for (std::size_t iR = 0; iR < nR; ++iR) {
    for (std::size_t iz = 0; iz < nz; ++iz) {
      const std::size_t k = g.at(iR, iz);
      f[iz] = rho[k] * g.dz[k] * g.s * std::cosh(g.v[iz]);
    }
    const std::vector<double> seg = segment_integrals(g.v, f);
    for (std::size_t iz = nz - 1; iz-- > 0;) I[g.at(iR, iz)] = I[g.at(iR, iz + 1)] + seg[iz];
  }
  std::vector<double> s2(nR * nz, 0.0), vphi2(nR * nz, 0.0), mean(nR * nz, 0.0), sphi2(nR * nz, 0.0);
  double mass_all = 0, mass_clipped = 0;
  for (std::size_t iz = 0; iz < nz; ++iz)
    for (std::size_t iR = 0; iR < nR; ++iR) {
      const std::size_t k = g.at(iR, iz);
      if (!(rho[k] > 0) || !(I[k] > 0)) continue;
      s2[k] = I[k] / rho[k];
      // (R/rho) dI/dR = sigma2 dlnI/dlnR, central in u (exact for exponentials in R).
      double dlnI = 0;
      if (iR > 0) {
        const std::size_t a = g.at(iR - 1, iz), b = g.at(std::min(iR + 1, nR - 1), iz);
        const double Ra = g.R[iR - 1], Rb = g.R[std::min(iR + 1, nR - 1)];
        if (I[a] > 0 && I[b] > 0 && Ra > 0) dlnI = std::log(I[b] / I[a]) / std::log(Rb / Ra);
        else if (I[b] > 0 && iR + 1 < nR) dlnI = std::log(I[b] / I[k]) / std::log(Rb / g.R[iR]);
      }
      const double vc2 = g.R[iR] * g.dR[k];
      const double raw = s2[k] * (1.0 + dlnI) + vc2;
      const double w = rho[k] * g.R[iR] * std::cosh(g.u[iR]) * std::cosh(g.v[iz]);  // x 2 pi s^2 du dv
      mass_all += w;
      if (raw < 0) mass_clipped += w;
      vphi2[k] = std::max(0.0, raw);
      if (epicyclic && iR > 0) {
        const double R = g.R[iR];
        const double o2 = omega2(dphi_dR, R);
        const double ratio = o2 > 0 ? std::clamp(kappa2(dphi_dR, R) / (4.0 * o2), 0.0, 1.0) : 1.0;
        sphi2[k] = s2[k] * ratio;
        mean[k] = std::sqrt(std::max(0.0, vphi2[k] - sphi2[k]));
      } else {
        sphi2[k] = vphi2[k];
      }
    }
  return {g.field(s2, false), g.field(mean, false), g.field(sphi2, false),
          mass_all > 0 ? mass_clipped / mass_all : 0.0};
}

SphericalJeans::SphericalJeans(const MassModel& m, const Spherical& component) {
  const std::size_t n = 400;
  const double rmin = 1e-4 * m.r200(), rmax = 100.0 * m.r200();
  std::vector<double> lnr(n), f(n), rho(n);
  for (std::size_t k = 0; k < n; ++k) {
    lnr[k] = std::log(rmin) + std::log(rmax / rmin) * double(k) / double(n - 1);
    const double r = std::exp(lnr[k]);
    rho[k] = component.density_continued(r);
    f[k] = rho[k] * m.G() * m.enclosed_total(r) / r;  // rho G M / r^2 x dr/dlnr
  }
  const std::vector<double> seg = segment_integrals(lnr, f);
  // tail beyond rmax: rho ~ r^-n (n = 4 Hernquist, 3 NFW; exponential: none to speak of), M ~ const
  const double tail_n = component.kind == Spherical::hernquist ? 4.0 : component.kind == Spherical::nfw_truncated ? 3.0 : 1e3;
  double P = f.back() / (tail_n + 1.0);
  lnq_.assign(n, 0.0);
  lnr_ = lnr;
  lnq_[n - 1] = std::log(P / rho[n - 1]);
  for (std::size_t k = n - 1; k-- > 0;) {
    P += seg[k];
    lnq_[k] = std::log(P / rho[k]);
  }
}

double SphericalJeans::p_over_rho(double r) const {
  const double x = std::clamp(std::log(r), lnr_.front(), lnr_.back());
  const std::size_t k = std::min<std::size_t>(
      lnr_.size() - 2, std::size_t(std::upper_bound(lnr_.begin(), lnr_.end(), x) - lnr_.begin()) - 1);
  const double t = (x - lnr_[k]) / (lnr_[k + 1] - lnr_[k]);
  return std::exp(lnq_[k] + t * (lnq_[k + 1] - lnq_[k]));
}

}  // namespace mpsph::ics
