#pragma once
// Spline-softened gravity of a point mass (physics.md §3.1, GADGET-2 eq. 4
// text): the kernel has support h_g = 2.8 eps so that Phi(0) = -G m / eps,
// as for a Plummer sphere of scale eps. For a pair, h_g = max(h_g,i, h_g,j).
//
// Written branch-free (all pieces evaluated, then selected) so that loops
// over interaction lists vectorise.

#include <cmath>

namespace mpsph::gravity {

// Spline support radius of a Plummer-equivalent softening.
inline constexpr double kSplinePerPlummer = 2.8;
inline double spline_support(double eps_plummer) { return kSplinePerPlummer * eps_plummer; }

// g(r; h) with a = G m g d for source offset d = x_source - x_target, |d| = r.
// Beyond h it is 1/r^3 (Newtonian). Takes 1/h, which the interaction lists
// keep per source, so that a pair costs one square root and one division.
inline double spline_force_factor_hinv(double r2, double hinv) {
  const double r = std::sqrt(r2);
  const double rinv = 1.0 / r;
  const double h3inv = hinv * hinv * hinv;
  const double u = r * hinv;
  const double u2 = u * u;
  const double far = rinv * rinv * rinv;
  const double inner = h3inv * (32.0 / 3.0 + u2 * (32.0 * u - 38.4));
  // (the last term is h^-3 / (15 u^3) = 1 / (15 r^3))
  const double outer = h3inv * (64.0 / 3.0 - 48.0 * u + 38.4 * u2 - (32.0 / 3.0) * u2 * u) - (1.0 / 15.0) * far;
  return u >= 1.0 ? far : (u < 0.5 ? inner : outer);
}
inline double spline_force_factor(double r2, double h) { return spline_force_factor_hinv(r2, 1.0 / h); }

// phi(r; h) = Phi / (G m): -1/r beyond h, -2.8/h at r = 0.
inline double spline_potential_hinv(double r2, double hinv) {
  const double r = std::sqrt(r2);
  const double rinv = 1.0 / r;
  const double u = r * hinv;
  const double u2 = u * u;
  const double far = -rinv;
  const double inner = hinv * (-2.8 + u2 * (16.0 / 3.0 + u2 * (6.4 * u - 9.6)));
  // (h^-1 / (15 u) = 1 / (15 r))
  const double outer =
      hinv * (-3.2 + u2 * (32.0 / 3.0 + u * (-16.0 + u * (9.6 - (32.0 / 15.0) * u)))) + (1.0 / 15.0) * rinv;
  return u >= 1.0 ? far : (u < 0.5 ? inner : outer);
}
inline double spline_potential(double r2, double h) { return spline_potential_hinv(r2, 1.0 / h); }

}  // namespace mpsph::gravity
