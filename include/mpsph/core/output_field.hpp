#pragma once
// The declaration of one snapshot dataset: name, particle types, types in
// memory and on disk, unit exponents, description and owning module. The io
// area's table holds the core fields; each physics module declares its own
// (core/module.hpp), so a module adding a field edits only its own file.

#include <string>

#include "mpsph/core/particles.hpp"

namespace mpsph {

enum class MemType { Double, Vec3, Float, U64, U32, U8 };
enum class DiskType { F32, F64, U64, U32, U8 };
// How the unit text of VarDescription is formed.
enum class UnitKind {
  Code,          // U_L^L U_M^M U_V^V
  Time,          // U_T (stellar formation times in non-comoving runs)
  Temperature,   // [K]
  SolarMassYr,   // SOLAR_MASS SEC_PER_YEAR^-1
  None           // dimensionless
};

struct OutputField {
  std::string name;          // dataset name = particle-store column name
  Family family;             // which particles carry the column
  unsigned type_mask;        // bit t set: written for particle type t
  MemType mem;
  DiskType disk;
  double L, M, V;            // unit exponents (code units)
  double a, h;               // exponents of a and h of the internal (h-scaled) value: physical = value
                             // x factor x h^h (times: -1, t_phys = t U_t / h). Non-comoving snapshots
                             // store value x h^h and write both exponents as 0 (snapshot-format.md 6).
  UnitKind unit;
  std::string cgs_text;      // bracketed cgs unit text, e.g. "g cm^-3"
  std::string description;
  std::string module;
  std::string column = "";   // particle-store column, if it differs from the dataset name

  const std::string& column_name() const { return column.empty() ? name : column; }
};

}  // namespace mpsph
