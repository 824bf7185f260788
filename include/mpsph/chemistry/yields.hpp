#pragma once
// Supernova ejecta per solar mass of stars formed (physics.md §7), read once
// from a folder holding the three tables of data/yields/ (origin:
// data/yields/PROVENANCE.md; rules and measured numbers:
// docs/chemistry-tables.md). Afterwards immutable; a query is a cheap
// interpolation between results integrated over the IMF at load time.
//
// Rules (choices; the tables do not decide them):
// * SNII are the stars of 8-40 Msun of the Salpeter IMF; instantaneous
//   recycling, so only IMF-integrated ejecta are offered.
// * Mass axis: the nominal WW95 masses M_nom (11, 12, ..., 40 Msun), the
//   masses the IMF counts; ejecta are linear in m between them. The table's
//   M_model labels (11.065, ...) are bookkeeping totals and are not used.
// * 8-11 Msun (below the grid): the 11 Msun model's ejected mass fractions
//   times m, m_X(m) = m_X(11) m / 11. Continuous at 11 Msun.
// * Metallicity axis: the table's Z_init, an absolute metal mass fraction
//   (Zsun = 0.019 in the WW95 file). z_birth is compared with it directly,
//   with no rescaling to the AG89 solar Z (0.01937). Between the non-zero
//   grid values (1.9e-6 ... 1.9e-2) ejecta are linear in log Z; below 1.9e-6
//   linear in Z between the Z = 0 row and the 1.9e-6 row (continuous, and
//   exact at Z = 0); above 0.019 the 0.019 row (clamped).
// * Other = M_ej - (H + He + C + ... + Fe) per table row, so the species
//   always add up to the table's total ejecta. M_ej is printed to 6 digits,
//   so one row's Other can be slightly negative (Z = 0, 18 and 20 Msun:
//   -3.5e-5 Msun); the loader accepts that within the printed rounding and
//   checks that the IMF-integrated Other is >= 0 at every grid metallicity.
// * SNIa: N_Ia = 0.3 N_II per Msun formed (S06), each ejecting the W7 table;
//   Other = total - tracked. H and He ejecta are zero.

#include <array>
#include <filesystem>
#include <string_view>

#include "mpsph/chemistry/imf.hpp"
#include "mpsph/chemistry/species.hpp"

namespace mpsph::chemistry {

class Yields {
 public:
  static constexpr std::string_view kSniiFile = "snii_ww95.txt";
  static constexpr std::string_view kSniaFile = "snia_w7.txt";
  static constexpr std::string_view kSolarFile = "solar_ag89.txt";

  // The WW95 grid the SNII file must hold exactly: every (Z_init, M_nom) once.
  static constexpr int kNumSniiMetallicities = 5;
  static constexpr int kNumSniiMasses = 12;
  static constexpr std::array<double, kNumSniiMetallicities> kSniiMetallicities = {
      0.0, 1.9e-6, 1.9e-4, 1.9e-3, 1.9e-2};
  static constexpr std::array<double, kNumSniiMasses> kSniiMasses = {
      11.0, 12.0, 13.0, 15.0, 18.0, 19.0, 20.0, 22.0, 25.0, 30.0, 35.0, 40.0};

  static constexpr double kSniiMassMin = 8.0;   // Msun, lightest SNII progenitor
  static constexpr double kSniiMassMax = 40.0;  // Msun, = the IMF's upper limit
  static constexpr double kSniaPerSnii = 0.3;   // S06 §2.2.1

  // Reads dir/snii_ww95.txt, dir/snia_w7.txt and dir/solar_ag89.txt and
  // integrates the SNII ejecta over the IMF. Throws mpsph::Error naming the
  // file for a missing file or table, and file:line plus the problem for a
  // malformed row (column count, a non-number, a negative mass, element
  // columns that do not add up to M_ej within the printed rounding, a
  // metallicity or mass that is not on the grid, a duplicate row).
  static Yields load(const std::filesystem::path& dir);

  const SalpeterImf& imf() const { return imf_; }

  // Events per Msun of stars formed: IMF number in 8-40 Msun (7.063e-3) and
  // 0.3 times that (2.119e-3).
  double snii_per_msun() const { return snii_per_msun_; }
  double snia_per_msun() const { return kSniaPerSnii * snii_per_msun_; }

  // Mass per species ejected by all SNII of 1 Msun of stars formed with
  // metal mass fraction z_birth: ∫_8^40 φ(m) m_X(m, Z) dm [Msun per Msun].
  // z_birth < 0 or NaN throws mpsph::Error.
  Composition snii_ejecta_per_msun(double z_birth) const;

  // W7 ejecta of one SNIa [Msun], and per Msun of stars formed.
  const Composition& snia_ejecta_per_event() const { return snia_event_; }
  Composition snia_ejecta_per_msun() const;

  // AG89 photospheric mass fractions per species (Other = all remaining
  // metals; they add up to 1) and their metal mass fraction Z = 0.01937.
  const Composition& solar_mass_fractions() const { return solar_; }
  double solar_metallicity() const { return solar_z_; }

  // Zsun stated in the WW95 file (0.019): the Z_init of its solar row. Only
  // labels the metallicity axis; the axis itself is absolute Z_init.
  double snii_table_solar_metallicity() const { return snii_table_solar_z_; }

 private:
  Yields() = default;

  SalpeterImf imf_;
  double snii_per_msun_ = 0.0;
  std::array<Composition, kNumSniiMetallicities> snii_nodes_{};  // IMF-integrated, per grid Z
  Composition snia_event_{};
  Composition solar_{};
  double solar_z_ = 0.0;
  double snii_table_solar_z_ = 0.0;
};

}  // namespace mpsph::chemistry
