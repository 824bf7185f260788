#pragma once
// The output-field table: every snapshot dataset is declared once here, with
// its particle types, types in memory and on disk, unit exponents and
// description. The snapshot writer and reader, restart I/O and the format
// tests all work from this table; a field is written iff its column exists
// in the particle store (i.e. the owning module is enabled).

#include <cstdint>
#include <string>
#include <vector>

#include "mpsph/core/output_field.hpp"

namespace mpsph::io {

using mpsph::DiskType;
using mpsph::MemType;
using mpsph::OutputField;
using mpsph::UnitKind;

// The full table (entropy exponents use gamma = 5/3).
const std::vector<OutputField>& output_fields();
const OutputField* find_output_field(const std::string& column);

}  // namespace mpsph::io
