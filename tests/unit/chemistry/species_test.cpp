// The species set: twelve entries whose masses add up to the particle mass,
// metals = everything but H and He, primordial gas has no metals.

#include <gtest/gtest.h>

#include <set>
#include <string_view>

#include "mpsph/chemistry/species.hpp"

namespace mpsph::chemistry {
namespace {

TEST(Species, TwelveNamedSpeciesEndingWithOther) {
  EXPECT_EQ(kNumSpecies, 12);
  EXPECT_EQ(kSymbols[species::H], "H");
  EXPECT_EQ(kSymbols[species::Fe], "Fe");
  EXPECT_EQ(kNames[species::S], "Sulphur");
  EXPECT_EQ(kNames[species::Other], "Other");
  EXPECT_EQ(kAtomicNumbers[species::Ca], 20);
  const std::set<std::string_view> symbols(kSymbols.begin(), kSymbols.end());
  const std::set<std::string_view> names(kNames.begin(), kNames.end());
  EXPECT_EQ(symbols.size(), 12u);
  EXPECT_EQ(names.size(), 12u);
}

TEST(Species, MetalMassIsEverythingButHydrogenAndHelium) {
  Composition c{};
  for (int i = 0; i < kNumSpecies; ++i) c[static_cast<std::size_t>(i)] = 1.0 + i;  // 1 ... 12
  EXPECT_DOUBLE_EQ(total_mass(c), 78.0);
  EXPECT_DOUBLE_EQ(metal_mass(c), 78.0 - 1.0 - 2.0);
}

TEST(Species, PrimordialGasIsHydrogenAndHeliumOnly) {
  constexpr Composition c = primordial_composition(2.5);
  static_assert(metal_mass(c) == 0.0);
  EXPECT_DOUBLE_EQ(c[species::H], 0.76 * 2.5);
  EXPECT_DOUBLE_EQ(c[species::He], 0.24 * 2.5);
  EXPECT_DOUBLE_EQ(total_mass(c), 2.5);
}

}  // namespace
}  // namespace mpsph::chemistry
