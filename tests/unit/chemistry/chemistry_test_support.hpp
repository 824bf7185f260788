#pragma once
// Shared fixtures for the chemistry unit tests: where the yield tables are,
// one loaded copy of them, and a deliberately plain reader of the raw WW95
// rows (independent of the library's parser) for the reference quadrature.

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpsph/chemistry/yields.hpp"

namespace mpsph::chemistry::testing {

// ctest sets MPSPH_DATA_DIR (or at least MPSPH_SOURCE_DIR); running the
// binary by hand falls back to the source tree this file sits in.
inline std::filesystem::path yields_dir() {
  if (const char* d = std::getenv("MPSPH_DATA_DIR")) return std::filesystem::path(d) / "yields";
  if (const char* d = std::getenv("MPSPH_SOURCE_DIR")) return std::filesystem::path(d) / "data" / "yields";
  return std::filesystem::path(__FILE__).parent_path() / ".." / ".." / ".." / "data" / "yields";
}

inline const Yields& yields() {
  static const Yields y = Yields::load(yields_dir());
  return y;
}

// One WW95 row: columns 1..20 as numbers (0-based: 0 Z_init, 2 M_nom,
// 5 M_ej, 6..18 H..Zn, 19 Metals).
struct RawRow {
  std::array<double, 20> v{};
  double z() const { return v[0]; }
  double m_nom() const { return v[2]; }
  double m_ej() const { return v[5]; }
  double element(int i) const { return v[static_cast<std::size_t>(6 + i)]; }  // 0 = H ... 10 = Fe
};

// Rows keyed by (Z_init, M_nom).
inline std::map<std::pair<double, double>, RawRow> read_raw_ww95() {
  std::ifstream in(yields_dir() / "snii_ww95.txt");
  std::map<std::pair<double, double>, RawRow> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[line.find_first_not_of(' ')] == '#') continue;
    std::istringstream s(line);
    RawRow r;
    for (double& x : r.v) s >> x;
    rows[{r.z(), r.m_nom()}] = r;
  }
  return rows;
}

}  // namespace mpsph::chemistry::testing
