// Reader of snia_w7.txt (W7, Iwamoto et al. 1999; data/yields/PROVENANCE.md):
// one row per element, "symbol Z M_ej", elements in increasing Z.

#include <cctype>
#include <cmath>
#include <string>

#include "mpsph/core/error.hpp"
#include "table_text.hpp"
#include "yield_files.hpp"

namespace mpsph::chemistry::detail {

namespace {

bool element_symbol(const std::string& s) {
  if (s.empty() || s.size() > 2 || !std::isupper(static_cast<unsigned char>(s[0]))) return false;
  return s.size() == 1 || std::islower(static_cast<unsigned char>(s[1]));
}

// Atomic number field: an integer 1 ... 118.
int atomic_number(const std::string& field, const std::filesystem::path& file, int line) {
  const double z = number(field, file, line, "2 (Z)");
  if (z != std::floor(z) || z < 1 || z > 118) {
    throw Error(where(file, line) + "column 2 (Z): '" + field + "' is not an atomic number");
  }
  return static_cast<int>(z);
}

}  // namespace

SniaTable read_snia_w7(const std::filesystem::path& file) {
  std::ifstream in = open_table(file, "W7 SNIa yield");
  SniaTable t;
  std::array<bool, species::Other> found{};
  int last_z = 0;
  double stated_total = -1.0;
  int stated_line = 0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (is_blank(line)) continue;
    if (is_comment(line)) {
      const std::string key = "Total ejected mass = ";
      const auto p = line.find(key);
      if (p != std::string::npos) {
        auto f = fields(line.substr(p + key.size()));
        stated_total = f.empty() ? -1.0 : non_negative(f[0], file, n, "'Total ejected mass'");
        stated_line = n;
      }
      continue;
    }
    const auto f = fields(line);
    if (f.size() != 3) {
      throw Error(where(file, n) + "expected 3 columns (element Z M_ej), found " + std::to_string(f.size()));
    }
    if (!element_symbol(f[0])) {
      throw Error(where(file, n) + "column 1 (element): '" + f[0] + "' is not an element symbol");
    }
    const int z = atomic_number(f[1], file, n);
    if (z <= last_z) {
      throw Error(where(file, n) + "Z = " + f[1] + " is not above the previous row's Z = " +
                  std::to_string(last_z) + " (rows must be in increasing Z, each element once)");
    }
    last_z = z;
    const double m = non_negative(f[2], file, n, "3 (M_ej)");
    t.total += m;
    const int s = tracked_element(f[0], z, file, n);
    if (s >= 0) {
      found[static_cast<std::size_t>(s)] = true;
      t.ejecta[static_cast<std::size_t>(s)] = m;
    }
  }
  for (int s = 0; s < species::Other; ++s) {
    if (!found[static_cast<std::size_t>(s)]) {
      throw Error(file.string() + ": no row for element " + std::string(kSymbols[static_cast<std::size_t>(s)]));
    }
  }
  // The header's total is the exact decimal sum of the rows: a check that no
  // row was lost or altered.
  if (stated_total >= 0.0 && std::abs(t.total - stated_total) > 1e-9 * stated_total) {
    throw Error(where(file, stated_line) + "the rows add up to " + std::to_string(t.total) +
                " Msun, not the stated total " + std::to_string(stated_total));
  }
  double tracked = 0.0;
  for (int s = 0; s < species::Other; ++s) tracked += t.ejecta[static_cast<std::size_t>(s)];
  t.ejecta[species::Other] = t.total - tracked;
  return t;
}

}  // namespace mpsph::chemistry::detail
