#pragma once
// The stellar initial mass function of S06 §2.2.2: Salpeter,
// dN/dm = φ(m) = A m^-2.35 on [0.1, 40] Msun, normalised so that
// ∫ m φ dm = 1 Msun. Every number it returns is therefore per solar mass of
// stars formed: A = 0.35 / (0.1^-0.35 - 40^-0.35) = 0.17823 Msun^-1.
// Masses are in Msun.

#include <functional>

namespace mpsph::chemistry {

class SalpeterImf {
 public:
  static constexpr double kSlope = 2.35;    // φ ∝ m^-kSlope
  static constexpr double kMassMin = 0.1;   // Msun
  static constexpr double kMassMax = 40.0;  // Msun

  SalpeterImf();

  // A in φ(m) = A m^-2.35 (stars per Msun per Msun formed).
  double normalisation() const { return a_; }

  // φ(m); zero outside [kMassMin, kMassMax].
  double dn_dm(double m) const;

  // Closed forms over [m_lo, m_hi], clipped to the IMF's mass range (no stars
  // exist outside it). m_lo > m_hi or a NaN throws mpsph::Error.
  double number(double m_lo, double m_hi) const;  // ∫ φ dm: stars per Msun formed
  double mass(double m_lo, double m_hi) const;    // ∫ m φ dm: Msun per Msun formed

  // ∫_{m_lo}^{m_hi} f(m) φ(m) dm by GSL adaptive quadrature (QAGS) to the
  // relative tolerance rel_tol, same clipping. For smooth f; for a piecewise
  // f, integrate piece by piece. GSL failure (tolerance not reached, a
  // non-finite f) throws mpsph::Error; an exception thrown by f propagates.
  double integrate(const std::function<double(double)>& f, double m_lo, double m_hi,
                   double rel_tol = 1e-10) const;

 private:
  double a_;
};

}  // namespace mpsph::chemistry
