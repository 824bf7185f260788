// Reader of solar_ag89.txt (Anders & Grevesse 1989; data/yields/PROVENANCE.md):
// "Z element log_eps A_weight N/N_H X_i X_i/Z", X_i/Z is '-' for H and He.

#include <cmath>
#include <string>

#include "mpsph/core/error.hpp"
#include "table_text.hpp"
#include "yield_files.hpp"

namespace mpsph::chemistry::detail {

SolarTable read_solar_ag89(const std::filesystem::path& file) {
  std::ifstream in = open_table(file, "AG89 solar abundance");
  SolarTable t;
  std::array<bool, species::Other> found{};
  int last_z = 0;
  double sum = 0.0;
  double tol = 0.0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (is_blank(line) || is_comment(line)) continue;
    const auto f = fields(line);
    if (f.size() != 7) {
      throw Error(where(file, n) + "expected 7 columns (Z element log_eps A_weight N/N_H X_i X_i/Z), found " +
                  std::to_string(f.size()));
    }
    const double zd = number(f[0], file, n, "1 (Z)");
    if (zd != std::floor(zd) || zd <= last_z || zd > 118) {
      throw Error(where(file, n) + "column 1 (Z): '" + f[0] +
                  "' is not an atomic number above the previous row's");
    }
    last_z = static_cast<int>(zd);
    (void)number(f[2], file, n, "3 (log_eps)");
    if (number(f[3], file, n, "4 (A_weight)") <= 0.0) {
      throw Error(where(file, n) + "column 4 (A_weight): " + f[3] + " is not positive");
    }
    (void)non_negative(f[4], file, n, "5 (N/N_H)");
    const double x = non_negative(f[5], file, n, "6 (X_i)");
    if (f[6] != "-") (void)non_negative(f[6], file, n, "7 (X_i/Z)");
    sum += x;
    tol += rounding(f[5]);
    const int s = tracked_element(f[1], last_z, file, n);
    if (s >= 0) {
      found[static_cast<std::size_t>(s)] = true;
      t.mass_fractions[static_cast<std::size_t>(s)] = x;
    } else {
      t.mass_fractions[species::Other] += x;  // every untracked element is a metal (Li and up)
    }
  }
  for (int s = 0; s < species::Other; ++s) {
    if (!found[static_cast<std::size_t>(s)]) {
      throw Error(file.string() + ": no row for element " + std::string(kSymbols[static_cast<std::size_t>(s)]));
    }
  }
  if (std::abs(sum - 1.0) > tol * (1.0 + 1e-9)) {
    throw Error(file.string() + ": mass fractions X_i add up to " + std::to_string(sum) +
                ", not 1 within their printed rounding");
  }
  return t;
}

}  // namespace mpsph::chemistry::detail
