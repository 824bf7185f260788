#pragma once
// HDF5 snapshots and ICs in the GADGET-compatible layout of
// docs/snapshot-format.md, and GADGET-2 binary (format 1) ICs.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mpsph/core/output_field.hpp"
#include "mpsph/core/params.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/core/units.hpp"

namespace mpsph::io {

struct SnapshotInfo {
  double time = 0.0;      // code time (non-comoving runs)
  double box_size = 0.0;  // 0 = not periodic
  // A piece of a multi-file snapshot: NumFilesPerSnapshot and the counts of
  // all pieces together (NumPart_Total); empty `total`: this file's counts.
  int num_files = 1;
  std::optional<std::array<std::uint64_t, kNumTypes>> total;
  Units units;
  int flag_sfr = 0, flag_cooling = 0, flag_feedback = 0, flag_stellar_age = 0, flag_metals = 0;
  const ParameterSet* params = nullptr;     // written to /Parameters if given
  std::map<std::string, std::string> config;  // /Config string attributes (module choices)
  // The enabled physics modules' fields (core/module.hpp), written after the
  // io table's like any other field: iff their column exists.
  std::vector<OutputField> module_fields;
  // IC generators' diagnostics, written as attributes of /ICModel if any
  // (one value: a scalar attribute). Not read back.
  std::map<std::string, std::vector<double>> model_attributes;
};

// Writes every output field whose column exists in `store`, atomically: to a
// temporary name, then renamed (an existing file is first renamed to .bak).
void write_snapshot(const std::filesystem::path& path, const ParticleStore& store, const SnapshotInfo& info);

struct ReadOptions {
  const Units* expect_units = nullptr;  // abort if the file's /Units differ
  bool read_all_fields = true;          // also read every table field present (restart/round trip)
  // {rank, ranks}: read only this rank's share of each type (rows
  // [N r / P, N (r + 1) / P) in file order) for a parallel start; every
  // piece's header and datasets are still checked. The duplicate-ID check
  // then sees this share only (the caller checks across ranks).
  std::optional<std::pair<int, int>> slice;
};

// Reads an HDF5 snapshot or IC into `store` (reset to the file's counts),
// validating the content: missing datasets, wrong shapes, NaN/Inf, duplicate
// IDs, non-positive masses, negative internal energies stop with a message
// naming the file, the dataset and the first bad particle. Returns Time and
// BoxSize from the header.
SnapshotInfo read_snapshot(const std::filesystem::path& path, ParticleStore& store, const ReadOptions& opt = {});

// GADGET-2 binary format 1 (SnapFormat 1): header, POS, VEL, ID, MASS, U.
// Either byte order, float or double, 32- or 64-bit IDs are detected.
SnapshotInfo read_gadget_binary(const std::filesystem::path& path, ParticleStore& store);

// Dispatches on the file's signature (HDF5 or GADGET binary).
SnapshotInfo read_initial_conditions(const std::filesystem::path& path, ParticleStore& store,
                                     const ReadOptions& opt = {});

// Value ranges of particle data read or written (docs/ics.md): every
// coordinate, velocity, mass and energy finite with |x| <= kMaxMagnitude,
// masses and energies >= kMinPositive, so that float32 snapshots hold them
// and the products a step forms stay finite.
inline constexpr double kMaxMagnitude = 1e37;
inline constexpr double kMinPositive = 1e-37;

// The least memory one particle takes in a run (position, velocity, mass,
// ID, type, time bin, acceleration and the tree): counts whose minimum does
// not fit in the machine's memory are refused before anything is reserved.
inline constexpr double kMinBytesPerParticle = 128;

// store.reset(counts), refused with a message naming `source` when the
// machine cannot hold that many particles.
void reserve_particles(ParticleStore& store, const std::array<std::size_t, kNumTypes>& counts,
                       const std::string& source);

// "%g" of a value, for messages.
std::string fmt_value(double x);

// Checks that `store` holds a valid particle set (the same checks as reading);
// `source` names it in messages.
void validate_particles(const ParticleStore& store, const std::string& source);

}  // namespace mpsph::io
