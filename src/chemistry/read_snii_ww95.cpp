// Reader of snii_ww95.txt (WW95 as compiled by Timmes; data/yields/PROVENANCE.md):
// one row per (Z_init, M_nom), 21 whitespace-separated columns.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "mpsph/core/error.hpp"
#include "table_text.hpp"
#include "yield_files.hpp"

namespace mpsph::chemistry::detail {

namespace {

constexpr std::array<std::string_view, 21> kColumns = {
    "Z_init", "Z/Zsun", "M_nom", "M_model", "M_rem", "M_ej", "H",      "He", "C", "N",     "O",
    "Ne",     "Mg",     "Si",    "S",       "Ca",    "Fe",   "Ni",     "Zn", "Metals", "origin"};
// Column positions (M_rem, Ni and Zn are only checked, not used).
constexpr std::size_t kZInit = 0, kZRel = 1, kMNom = 2, kMModel = 3, kMEj = 5;
constexpr std::size_t kFirstElement = 6, kZn = 18, kMetals = 19, kOrigin = 20;
static_assert(kColumns[kFirstElement + species::Fe] == "Fe", "element columns follow the species order");

std::string column_name(std::size_t c) {
  return std::to_string(c + 1) + " (" + std::string(kColumns[c]) + ")";
}

template <std::size_t N>
int grid_index(const std::array<double, N>& grid, double v) {
  for (std::size_t i = 0; i < N; ++i) {
    if (std::abs(v - grid[i]) <= 1e-9 * grid[i] || v == grid[i]) return static_cast<int>(i);
  }
  return -1;
}

template <std::size_t N>
std::string list(const std::array<double, N>& grid) {
  std::string s;
  for (double g : grid) {
    std::ostringstream o;
    o << g;
    s += (s.empty() ? "" : ", ") + o.str();
  }
  return s;
}

// "Zsun = 1.9E-02" anywhere in a comment line; 0 if absent.
double stated_solar_z(const std::string& line) {
  const std::string key = "Zsun = ";
  const auto p = line.find(key);
  if (p == std::string::npos) return 0.0;
  std::size_t used = 0;
  try {
    const double z = std::stod(line.substr(p + key.size()), &used);
    return used > 0 && z > 0.0 ? z : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

}  // namespace

SniiTable read_snii_ww95(const std::filesystem::path& file) {
  std::ifstream in = open_table(file, "WW95 SNII yield");
  SniiTable t;
  std::array<std::array<int, Yields::kNumSniiMasses>, Yields::kNumSniiMetallicities> seen{};
  bool header = false;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (is_blank(line)) continue;
    if (is_comment(line)) {
      if (t.solar_z == 0.0) t.solar_z = stated_solar_z(line);
      auto f = fields(line.substr(line.find('#') + 1));
      if (!f.empty() && f[0] == kColumns[0]) {
        if (f.size() != kColumns.size() || !std::equal(f.begin(), f.end(), kColumns.begin())) {
          std::string expected;
          for (auto c : kColumns) expected += " " + std::string(c);
          throw Error(where(file, n) + "column header differs from the expected '#" + expected + "'");
        }
        header = true;
      }
      continue;
    }
    if (!header) throw Error(where(file, n) + "data row before the column header line '# Z_init Z/Zsun ...'");
    if (t.solar_z == 0.0) throw Error(where(file, n) + "the header does not state 'Zsun = ...'");
    const auto f = fields(line);
    if (f.size() != kColumns.size()) {
      throw Error(where(file, n) + "expected " + std::to_string(kColumns.size()) + " columns, found " +
                  std::to_string(f.size()));
    }
    std::array<double, kOrigin> v{};
    for (std::size_t c = 0; c < kOrigin; ++c) {
      v[c] = c == kZRel ? number(f[c], file, n, column_name(c)) : non_negative(f[c], file, n, column_name(c));
    }
    if (f[kOrigin] != "WW95" && f[kOrigin] != "fill") {
      throw Error(where(file, n) + "column " + column_name(kOrigin) + ": '" + f[kOrigin] +
                  "' is neither 'WW95' nor 'fill'");
    }

    const int j = grid_index(Yields::kSniiMetallicities, v[kZInit]);
    if (j < 0) {
      throw Error(where(file, n) + "Z_init = " + f[kZInit] + " is not on the WW95 metallicity grid (" +
                  list(Yields::kSniiMetallicities) + ")");
    }
    if (std::abs(v[kZRel] * t.solar_z - v[kZInit]) > 1e-6 * v[kZInit]) {
      throw Error(where(file, n) + "Z/Zsun = " + f[kZRel] + " does not match Z_init = " + f[kZInit] +
                  " with the header's Zsun");
    }
    const int k = grid_index(Yields::kSniiMasses, v[kMNom]);
    if (k < 0) {
      throw Error(where(file, n) + "M_nom = " + f[kMNom] + " is not on the WW95 mass grid (" +
                  list(Yields::kSniiMasses) + ")");
    }
    int& first = seen[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
    if (first != 0) {
      throw Error(where(file, n) + "second row for Z_init = " + f[kZInit] + ", M_nom = " + f[kMNom] +
                  " (first on line " + std::to_string(first) + ")");
    }
    first = n;

    // Every field is rounded to its printed digits: identities between them
    // hold only to the sum of those roundings.
    const double m_ej = v[kMEj];
    const double h_he = v[kFirstElement + species::H] + v[kFirstElement + species::He];
    const double tol_identity = rounding(f[kMEj]) + rounding(f[kFirstElement + species::H]) +
                                rounding(f[kFirstElement + species::He]) + rounding(f[kMetals]);
    if (std::abs(h_he + v[kMetals] - m_ej) > tol_identity * (1.0 + 1e-9)) {
      throw Error(where(file, n) + "H + He + Metals = " + std::to_string(h_he + v[kMetals]) +
                  " differs from M_ej = " + f[kMEj] + " by more than the printed rounding");
    }
    double elements = 0.0;
    double tol_elements = rounding(f[kMEj]);
    for (std::size_t c = kFirstElement; c <= kZn; ++c) {
      elements += v[c];
      tol_elements += rounding(f[c]);
    }
    if (elements > m_ej + tol_elements * (1.0 + 1e-9)) {
      throw Error(where(file, n) + "element columns H ... Zn add up to " + std::to_string(elements) +
                  ", more than M_ej = " + f[kMEj] + " beyond the printed rounding");
    }
    if (m_ej > v[kMModel] + rounding(f[kMModel])) {
      throw Error(where(file, n) + "M_ej = " + f[kMEj] + " exceeds the model mass M_model = " + f[kMModel]);
    }

    Composition& c = t.ejecta[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
    double tracked = 0.0;
    for (int s = 0; s < species::Other; ++s) {
      c[static_cast<std::size_t>(s)] = v[kFirstElement + static_cast<std::size_t>(s)];
      tracked += c[static_cast<std::size_t>(s)];
    }
    c[species::Other] = m_ej - tracked;  // may be a rounding below 0 (see yields.hpp)
  }
  if (!header) throw Error(file.string() + ": no column header line '# Z_init Z/Zsun ...'");
  for (std::size_t j = 0; j < seen.size(); ++j) {
    for (std::size_t k = 0; k < seen[j].size(); ++k) {
      if (seen[j][k] == 0) {
        std::ostringstream o;
        o << file.string() << ": no row for Z_init = " << Yields::kSniiMetallicities[j]
          << ", M_nom = " << Yields::kSniiMasses[k] << " (the WW95 grid must be complete)";
        throw Error(o.str());
      }
    }
  }
  return t;
}

}  // namespace mpsph::chemistry::detail
