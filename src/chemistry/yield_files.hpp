#pragma once
// The three yield tables as read from disk, validated line by line, before
// any IMF integration (internal to src/chemistry; Yields::load uses them).

#include <array>
#include <filesystem>

#include "mpsph/chemistry/species.hpp"
#include "mpsph/chemistry/yields.hpp"

namespace mpsph::chemistry::detail {

// snii_ww95.txt: ejecta per species of every (Z_init, M_nom) model [Msun],
// Other = M_ej - (the 11 tracked elements).
struct SniiTable {
  double solar_z = 0.0;  // "Zsun = ..." in the file header
  std::array<std::array<Composition, Yields::kNumSniiMasses>, Yields::kNumSniiMetallicities> ejecta{};
};
SniiTable read_snii_ww95(const std::filesystem::path& file);

// snia_w7.txt: ejecta of one SNIa per species [Msun]; Other = total - tracked.
struct SniaTable {
  Composition ejecta{};
  double total = 0.0;  // sum of all element rows
};
SniaTable read_snia_w7(const std::filesystem::path& file);

// solar_ag89.txt: mass fractions per species; Other = all untracked metals.
struct SolarTable {
  Composition mass_fractions{};
};
SolarTable read_solar_ag89(const std::filesystem::path& file);

// Index of a tracked element (H ... Fe) from a table row's symbol and atomic
// number, or -1 for an untracked element. A symbol and Z that disagree about
// a tracked element (e.g. "Fe 27") throw mpsph::Error naming file:line.
int tracked_element(std::string_view symbol, int z, const std::filesystem::path& file, int line);

}  // namespace mpsph::chemistry::detail
