// W7 SNIa ejecta and the AG89 solar mass fractions: values equal the file
// rows (read here with a plain parser), species add up to the totals.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "chemistry_test_support.hpp"

namespace mpsph::chemistry {
namespace {

// symbol -> value of column `col` (0-based) for every data row.
std::map<std::string, double> read_column(const std::string& file, int symbol_col, int col) {
  std::ifstream in(testing::yields_dir() / file);
  std::map<std::string, double> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string f[7];
    for (auto& x : f) s >> x;
    out[f[symbol_col]] = std::stod(f[col]);
  }
  return out;
}

TEST(SniaYields, W7EventMatchesTheFile) {
  const auto rows = read_column("snia_w7.txt", 0, 2);
  ASSERT_EQ(rows.size(), 27u);
  double total = 0;
  for (const auto& [sym, m] : rows) total += m;
  EXPECT_NEAR(total, 1.370830711672, 1e-12);

  const Composition& c = testing::yields().snia_ejecta_per_event();
  EXPECT_NEAR(c[species::Fe], 0.749, 0.5e-3);
  EXPECT_DOUBLE_EQ(c[species::Fe], 0.74903);
  EXPECT_NEAR(total_mass(c), 1.3708, 0.5e-4);
  EXPECT_NEAR(total_mass(c), total, 1e-13);
  double tracked = 0;
  for (int s = 0; s < species::Other; ++s) {
    const auto sym = std::string(kSymbols[static_cast<std::size_t>(s)]);
    EXPECT_DOUBLE_EQ(c[static_cast<std::size_t>(s)], rows.at(sym)) << sym;
    tracked += rows.at(sym);
  }
  EXPECT_NEAR(c[species::Other], total - tracked, 1e-15);
  EXPECT_GT(c[species::Other], 0.1);  // Ni alone is 0.126 Msun
  EXPECT_EQ(c[species::H], 0.0);
  EXPECT_EQ(c[species::He], 0.0);
  EXPECT_NEAR(metal_mass(c), total_mass(c), 1e-15);
}

TEST(SniaYields, PerSolarMassIsTheEventTimesTheRate) {
  const Yields& y = testing::yields();
  const Composition per_msun = y.snia_ejecta_per_msun();
  for (std::size_t s = 0; s < per_msun.size(); ++s) {
    EXPECT_DOUBLE_EQ(per_msun[s], y.snia_ejecta_per_event()[s] * y.snia_per_msun());
  }
  EXPECT_NEAR(total_mass(per_msun), 1.370830711672 * 2.1188e-3, 1e-7);
}

TEST(SolarAbundances, Ag89MassFractionsMatchTheFileAndAddUpToOne) {
  const auto x = read_column("solar_ag89.txt", 1, 5);
  const Yields& y = testing::yields();
  const Composition& c = y.solar_mass_fractions();
  for (int s = 0; s < species::Other; ++s) {
    const auto sym = std::string(kSymbols[static_cast<std::size_t>(s)]);
    EXPECT_DOUBLE_EQ(c[static_cast<std::size_t>(s)], x.at(sym)) << sym;
  }
  EXPECT_DOUBLE_EQ(c[species::H], 0.7064642);
  EXPECT_DOUBLE_EQ(c[species::Fe], 1.830868e-3);
  EXPECT_NEAR(total_mass(c), 1.0, 1e-6);
  EXPECT_NEAR(y.solar_metallicity(), 0.01937, 0.5e-5);
  EXPECT_NEAR(y.solar_metallicity(), 1.0 - c[species::H] - c[species::He], 1e-6);
  // Other: the metals AG89 lists beyond the tracked ones (Na, Al, Ar, Ni, ...).
  EXPECT_GT(c[species::Other], 0.0);
  EXPECT_LT(c[species::Other], 0.05 * y.solar_metallicity());
}

}  // namespace
}  // namespace mpsph::chemistry
