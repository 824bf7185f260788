#pragma once
// The chemical species every gas and star particle carries, as masses.
// Eleven elements plus "Other", all the remaining metals (Na, Al, Ar, Ni, Zn,
// ...). Other is what makes the species masses of a particle add up to its
// mass exactly: ejecta of elements we do not follow are booked there rather
// than dropped, so mass return conserves mass to rounding. "Metals" are
// everything but H and He (S06 §2.2.2), Other included.

#include <array>
#include <string_view>

#include "mpsph/core/constants.hpp"

namespace mpsph::chemistry {

inline constexpr int kNumSpecies = 12;

// Indices into a Composition. Unscoped so that c[species::Fe] reads plainly;
// inside a namespace so that one-letter names such as N and S stay local.
namespace species {
enum Index : int { H, He, C, N, O, Ne, Mg, Si, S, Ca, Fe, Other };
}  // namespace species
static_assert(species::Other == kNumSpecies - 1, "Other must be the last species");

// Element symbols, spelled as in the yield tables' column headers.
inline constexpr std::array<std::string_view, kNumSpecies> kSymbols = {
    "H", "He", "C", "N", "O", "Ne", "Mg", "Si", "S", "Ca", "Fe", "Other"};

// Names for snapshot datasets: EAGLE/OWLS spelling (docs/snapshot-format.md §8.5).
inline constexpr std::array<std::string_view, kNumSpecies> kNames = {
    "Hydrogen", "Helium",  "Carbon",  "Nitrogen", "Oxygen", "Neon",
    "Magnesium", "Silicon", "Sulphur", "Calcium",  "Iron",   "Other"};

// Atomic number of each element (0 for Other): lets the table readers check
// that a row's symbol and Z agree.
inline constexpr std::array<int, kNumSpecies> kAtomicNumbers = {1, 2, 6, 7, 8, 10, 12, 14, 16, 20, 26, 0};

// Mass per species, in whatever mass unit the caller uses throughout.
using Composition = std::array<double, kNumSpecies>;

constexpr double total_mass(const Composition& c) {
  double m = 0.0;
  for (double x : c) m += x;
  return m;
}

// Everything but H and He, Other included.
constexpr double metal_mass(const Composition& c) {
  double m = 0.0;
  for (int i = species::C; i < kNumSpecies; ++i) m += c[static_cast<std::size_t>(i)];
  return m;
}

// Primordial gas of the given mass: X_H = 0.76, Y = 0.24, Z = 0 (physics.md §7).
constexpr Composition primordial_composition(double mass = 1.0) {
  Composition c{};
  c[species::H] = constants::hydrogen_mass_fraction * mass;
  c[species::He] = constants::helium_mass_fraction * mass;
  return c;
}

}  // namespace mpsph::chemistry
