#include "mpsph/chemistry/yields.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "mpsph/core/error.hpp"
#include "yield_files.hpp"

namespace mpsph::chemistry {

namespace {

static_assert(Yields::kSniiMasses.back() == Yields::kSniiMassMax &&
                  Yields::kSniiMassMax == SalpeterImf::kMassMax,
              "the WW95 grid must reach the IMF's upper mass: nothing is extrapolated above it");
static_assert(Yields::kSniiMasses.front() > Yields::kSniiMassMin, "8 Msun lies below the grid");

using MassWeights = std::array<double, Yields::kNumSniiMasses>;

// ∫_8^40 φ(m) y(m) dm = Σ_k W_k y(m_k) for y linear in m between the grid
// masses and y(m) = y(11) m / 11 below them: W_k integrates φ times the
// piecewise-linear "hat" of node k, in closed form from the IMF's number and
// mass integrals, so the result is exact for the interpolation rule.
MassWeights snii_mass_weights(const SalpeterImf& imf) {
  const auto& m = Yields::kSniiMasses;
  MassWeights w{};
  w[0] = imf.mass(Yields::kSniiMassMin, m[0]) / m[0];
  for (std::size_t k = 0; k + 1 < m.size(); ++k) {
    const double number = imf.number(m[k], m[k + 1]);
    const double mass = imf.mass(m[k], m[k + 1]);
    const double dm = m[k + 1] - m[k];
    w[k] += (m[k + 1] * number - mass) / dm;
    w[k + 1] += (mass - m[k] * number) / dm;
  }
  return w;
}

}  // namespace

Yields Yields::load(const std::filesystem::path& dir) {
  const auto snii_file = dir / kSniiFile;
  const detail::SniiTable snii = detail::read_snii_ww95(snii_file);
  const detail::SniaTable snia = detail::read_snia_w7(dir / kSniaFile);
  const detail::SolarTable solar = detail::read_solar_ag89(dir / kSolarFile);

  Yields y;
  y.snii_per_msun_ = y.imf_.number(kSniiMassMin, kSniiMassMax);
  const MassWeights w = snii_mass_weights(y.imf_);
  for (std::size_t j = 0; j < snii.ejecta.size(); ++j) {
    Composition& node = y.snii_nodes_[j];
    for (std::size_t k = 0; k < w.size(); ++k) {
      for (std::size_t s = 0; s < node.size(); ++s) node[s] += w[k] * snii.ejecta[j][k][s];
    }
    if (node[species::Other] < 0.0) {
      std::ostringstream o;
      o << snii_file.string() << ": IMF-integrated Other ejecta (M_ej minus the tracked elements) is "
        << node[species::Other] << " Msun per Msun at Z_init = " << kSniiMetallicities[j];
      throw Error(o.str());
    }
  }
  y.snii_table_solar_z_ = snii.solar_z;
  y.snia_event_ = snia.ejecta;
  y.solar_ = solar.mass_fractions;
  y.solar_z_ = metal_mass(solar.mass_fractions);
  return y;
}

Composition Yields::snii_ejecta_per_msun(double z_birth) const {
  if (!(z_birth >= 0.0)) {
    throw Error("Yields::snii_ejecta_per_msun: birth metallicity " + std::to_string(z_birth) +
                " is not a metal mass fraction >= 0");
  }
  const auto& z = kSniiMetallicities;
  std::size_t j = 0;  // interpolate nodes j and j + 1 with weights 1 - f and f
  double f = 0.0;
  if (z_birth >= z.back()) {
    j = z.size() - 2;
    f = 1.0;  // clamped to the solar row
  } else if (z_birth < z[1]) {
    f = z_birth / z[1];  // linear in Z towards the Z = 0 row
  } else {
    j = 1;
    while (z_birth >= z[j + 1]) ++j;
    f = std::log(z_birth / z[j]) / std::log(z[j + 1] / z[j]);
  }
  Composition c{};
  for (std::size_t s = 0; s < c.size(); ++s) {
    c[s] = (1.0 - f) * snii_nodes_[j][s] + f * snii_nodes_[j + 1][s];
  }
  return c;
}

Composition Yields::snia_ejecta_per_msun() const {
  Composition c = snia_event_;
  for (double& x : c) x *= snia_per_msun();
  return c;
}

}  // namespace mpsph::chemistry
