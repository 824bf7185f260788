#include <cmath>
#include <cstdio>
#include <new>
#include <cstring>
#include <fstream>
#include <unordered_map>
#include <unistd.h>

#include "mpsph/core/error.hpp"
#include "mpsph/io/fields.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::io {

namespace {

namespace fs = std::filesystem;

// More pieces than any machine's file system wants in one folder.
constexpr std::int64_t kMaxSnapshotPieces = 65536;

// The files of one snapshot: `x.hdf5`, or `x.0.hdf5 … x.(k-1).hdf5`.
std::vector<fs::path> snapshot_pieces(const fs::path& path, std::int64_t num_files) {
  // (checked before the list is built: 2^31 pieces would exhaust memory)
  if (num_files < 1 || num_files > kMaxSnapshotPieces)
    throw Error(path.string() + ": /Header NumFilesPerSnapshot = " + std::to_string(num_files) + " is not in [1, " +
                std::to_string(kMaxSnapshotPieces) + "]");
  if (num_files == 1) return {path};
  const std::string s = path.string();
  const std::string tail = ".0.hdf5";
  if (s.size() < tail.size() || s.compare(s.size() - tail.size(), tail.size(), tail) != 0)
    throw Error(s + ": header says NumFilesPerSnapshot = " + std::to_string(num_files) +
                ", so name the first piece (…" + tail + ")");
  const std::string stem = s.substr(0, s.size() - tail.size());
  std::vector<fs::path> out;
  for (std::int64_t i = 0; i < num_files; ++i) {
    out.emplace_back(stem + "." + std::to_string(i) + ".hdf5");
    if (!fs::exists(out.back()))
      throw Error(s + ": header says NumFilesPerSnapshot = " + std::to_string(num_files) + " but piece " +
                  out.back().string() + " does not exist");
  }
  return out;
}

void check_units(hid_t file, const std::string& name, const Units& want) {
  if (!h5::exists(file, "Units")) return;
  h5::Handle g = h5::open_group(file, "Units");
  const double L = h5::attr_double(g.id(), "UnitLength_in_cm");
  const double M = h5::attr_double(g.id(), "UnitMass_in_g");
  const double V = h5::attr_double(g.id(), "UnitVelocity_in_cm_per_s");
  auto differs = [](double a, double b) { return std::abs(a - b) > 1e-6 * std::abs(b); };
  if (differs(L, want.length_cm) || differs(M, want.mass_g) || differs(V, want.velocity_cm_s)) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s: the file's units (L = %g cm, M = %g g, V = %g cm/s) differ from the run's "
                  "(L = %g cm, M = %g g, V = %g cm/s); convert the ICs or set the Unit* parameters to match",
                  name.c_str(), L, M, V, want.length_cm, want.mass_g, want.velocity_cm_s);
    throw Error(buf);
  }
}

// The rows of one type group a reader takes: `first` and `n` of the
// group's `total` (all of them unless the read is sliced).
struct Rows {
  std::size_t total = 0, first = 0, n = 0;
};

// Reads rows r.first .. + r.n of dataset `name` of one type group (which
// must hold r.total rows) to dest.
template <class T>
void read_rows(hid_t group, const std::string& where, const std::string& name, hid_t mem, const Rows& r,
               std::size_t cols, T* dest) {
  const h5::DatasetShape s = h5::dataset_shape(group, name);
  if (s.n != r.total || s.cols != cols)
    throw Error(where + "/" + name + ": shape (" + std::to_string(s.n) + (s.cols ? "," + std::to_string(s.cols) : "") +
                ") but expected (" + std::to_string(r.total) + (cols ? "," + std::to_string(cols) : "") + ")");
  if (r.n == 0) return;
  if (r.n == r.total) h5::read_dataset(group, name, mem, dest);
  else h5::read_dataset_rows(group, name, mem, r.first, r.n, dest);
}

void ensure_column(ParticleStore& store, const OutputField& f) {
  switch (f.mem) {
    case MemType::Vec3: store.add<Vec3>(f.column_name(), f.family); break;
    case MemType::Double: store.add<double>(f.column_name(), f.family); break;
    case MemType::Float: store.add<float>(f.column_name(), f.family); break;
    case MemType::U64: store.add<std::uint64_t>(f.column_name(), f.family); break;
    case MemType::U32: store.add<std::uint32_t>(f.column_name(), f.family); break;
    case MemType::U8: store.add<std::uint8_t>(f.column_name(), f.family); break;
  }
}

void read_field(hid_t group, const std::string& where, const OutputField& f, ParticleStore& store,
                std::size_t row0, const Rows& rows) {
  const std::string& c = f.column_name();
  switch (f.mem) {
    case MemType::Vec3:
      read_rows(group, where, f.name, H5T_NATIVE_DOUBLE, rows, 3, store.get<Vec3>(c).data() + row0);
      break;
    case MemType::Double:
      read_rows(group, where, f.name, H5T_NATIVE_DOUBLE, rows, 0, store.get<double>(c).data() + row0);
      break;
    case MemType::Float:
      read_rows(group, where, f.name, H5T_NATIVE_FLOAT, rows, 0, store.get<float>(c).data() + row0);
      break;
    case MemType::U64:
      read_rows(group, where, f.name, H5T_NATIVE_UINT64, rows, 0, store.get<std::uint64_t>(c).data() + row0);
      break;
    case MemType::U32:
      read_rows(group, where, f.name, H5T_NATIVE_UINT32, rows, 0, store.get<std::uint32_t>(c).data() + row0);
      break;
    case MemType::U8:
      read_rows(group, where, f.name, H5T_NATIVE_UINT8, rows, 0, store.get<std::uint8_t>(c).data() + row0);
      break;
  }
}

// True for files of spec version >= 1.1, whose values are stored h-free
// (docs/snapshot-format.md section 6); older files and files without a
// version (other codes' ICs) hold internal h-scaled values.
bool stores_h_free(hid_t header) {
  if (!h5::has_attr(header, "SnapshotSpecVersion")) return false;
  const std::string v = h5::attr_string(header, "SnapshotSpecVersion");
  return !v.empty() && v != "1.0";
}

// Multiplies rows [row0, row0+n) of a floating column by s (negative times,
// the "never" markers, stay).
void to_internal(const OutputField& f, ParticleStore& store, std::size_t row0, std::size_t n, double s) {
  const std::string& c = f.column_name();
  const bool keep_negative = f.unit == UnitKind::Time;
  auto scale = [&](auto* x) {
    for (std::size_t i = 0; i < n; ++i)
      if (!(keep_negative && x[i] < 0)) x[i] = decltype(+x[i])(x[i] * s);
  };
  switch (f.mem) {
    case MemType::Vec3:
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) store.get<Vec3>(c)[row0 + i][k] *= s;
      break;
    case MemType::Double: scale(store.get<double>(c).data() + row0); break;
    case MemType::Float: scale(store.get<float>(c).data() + row0); break;
    default: throw Error("internal: integer field " + f.name + " has an h-exponent");
  }
}

std::string str(std::int64_t v) { return std::to_string(v); }

// Rows of PartType<t>/Coordinates (0 if the group or dataset is absent).
std::size_t coordinate_rows(hid_t file, const std::string& gname) {
  if (!h5::exists(file, gname)) return 0;
  h5::Handle g = h5::open_group(file, gname);
  return h5::exists(g.id(), "Coordinates") ? h5::dataset_shape(g.id(), "Coordinates").n : 0;
}

// NumPart_ThisFile of one piece, every count checked against the file before
// anything is allocated (a count of 2^64-1 or 10^11 in a small file must not
// reach the allocator): not negative, equal to the rows of the type's
// Coordinates, which must hold data; and a group holding particles is never
// dropped because its count says 0.
std::array<std::size_t, kNumTypes> piece_counts(hid_t file, hid_t hdr, const std::string& name) {
  const auto n = h5::attr_ints(hdr, "NumPart_ThisFile");
  if (n.size() != kNumTypes)
    throw Error(name + ": /Header NumPart_ThisFile must have 6 entries, has " + std::to_string(n.size()));
  std::array<std::size_t, kNumTypes> c{};
  for (int t = 0; t < kNumTypes; ++t) {
    const std::string key = name + ": /Header NumPart_ThisFile[" + std::to_string(t) + "] = " + str(n[t]);
    const std::string gname = "PartType" + std::to_string(t);
    const std::string where = name + ":/" + gname;
    if (n[t] < 0) throw Error(key + " is negative");
    const std::size_t rows = coordinate_rows(file, gname);
    if (n[t] == 0 && rows > 0)
      throw Error(where + " holds " + std::to_string(rows) + " particles but " + key +
                  " (the group would be dropped): set the count or remove the group");
    if (n[t] == 0) continue;
    if (!h5::exists(file, gname)) throw Error(where + ": group missing although NumPart_ThisFile says " + str(n[t]));
    h5::Handle g = h5::open_group(file, gname);
    if (!h5::exists(g.id(), "Coordinates")) throw Error(where + "/Coordinates: dataset missing");
    if (std::uint64_t(n[t]) != rows)
      throw Error(key + " but " + where + "/Coordinates has " + std::to_string(rows) + " rows");
    if (h5::dataset_storage_bytes(g.id(), "Coordinates") == 0)
      throw Error(where + "/Coordinates: declares " + std::to_string(rows) + " rows but holds no data");
    c[t] = rows;
  }
  return c;
}

// NumPart_Total (+ 2^32 NumPart_Total_HighWord), where given, must be the
// sum over the pieces.
void check_totals(hid_t hdr, const std::string& name, const std::array<std::size_t, kNumTypes>& total) {
  if (!h5::has_attr(hdr, "NumPart_Total")) return;
  const auto lo = h5::attr_ints(hdr, "NumPart_Total");
  std::vector<std::int64_t> hi(kNumTypes, 0);
  if (h5::has_attr(hdr, "NumPart_Total_HighWord")) hi = h5::attr_ints(hdr, "NumPart_Total_HighWord");
  if (lo.size() != kNumTypes || hi.size() != kNumTypes)
    throw Error(name + ": /Header NumPart_Total and NumPart_Total_HighWord must have 6 entries");
  for (int t = 0; t < kNumTypes; ++t) {
    if (lo[t] < 0 || hi[t] < 0 || lo[t] > 0xFFFFFFFFll || hi[t] > 0xFFFFFFFFll)
      throw Error(name + ": /Header NumPart_Total[" + std::to_string(t) + "] = " + str(lo[t]) +
                  " (HighWord " + str(hi[t]) + ") is not a 32-bit unsigned count");
    const std::uint64_t want = std::uint64_t(lo[t]) + (std::uint64_t(hi[t]) << 32);
    if (want != total[t])
      throw Error(name + ": /Header NumPart_Total[" + std::to_string(t) + "] = " + std::to_string(want) +
                  " but the file's PartType" + std::to_string(t) + " groups hold " + std::to_string(total[t]));
  }
}

// A group's element abundances cannot be taken over (the chemistry module
// derives them from Metallicity): rejected rather than silently dropped.
void reject_element_groups(hid_t group, const std::string& where) {
  for (const char* sub : {"ElementAbundance", "ElementAbundanceExtra"})
    if (h5::exists(group, sub))
      throw Error(where + "/" + sub + ": element abundances in initial conditions are not read (the chemistry "
                  "module derives them from Metallicity); remove the group");
}

// An IC's SmoothingLength is not used (the density loop finds h), but a bad
// one means a broken file: finite and > 0, or 0 (not set, as writers that
// leave h to the code write it), or absent.
void check_smoothing_lengths(hid_t group, const std::string& where, const ParticleStore& store,
                             std::size_t row0, const Rows& rows) {
  if (!h5::exists(group, "SmoothingLength")) return;
  std::vector<double> h(rows.n);
  read_rows(group, where, "SmoothingLength", H5T_NATIVE_DOUBLE, rows, 0, h.data());
  for (std::size_t i = 0; i < rows.n; ++i)
    if (!(h[i] >= 0) || !std::isfinite(h[i]))
      throw Error(where + "/SmoothingLength: particle ID " + std::to_string(store.id()[row0 + i]) + " has h = " +
                  std::to_string(h[i]) + " (must be finite and > 0, 0 for not set, or the dataset absent)");
}

}  // namespace

SnapshotInfo read_snapshot(const fs::path& path, ParticleStore& store, const ReadOptions& opt) {
  if (!fs::exists(path)) throw Error(path.string() + ": file does not exist");
  SnapshotInfo info;
  bool h_free = false;
  std::vector<fs::path> pieces;
  {
    h5::Handle file = h5::open_file(path.string());
    if (!h5::exists(file.id(), "Header")) throw Error(path.string() + ": no /Header group (not a GADGET HDF5 file)");
    h5::Handle hdr = h5::open_group(file.id(), "Header");
    const std::int64_t nfiles = h5::has_attr(hdr.id(), "NumFilesPerSnapshot")
                                    ? h5::attr_int(hdr.id(), "NumFilesPerSnapshot") : 1;
    pieces = snapshot_pieces(path, nfiles);
    info.time = h5::has_attr(hdr.id(), "Time") ? h5::attr_double(hdr.id(), "Time") : 0.0;
    info.box_size = h5::has_attr(hdr.id(), "BoxSize") ? h5::attr_double(hdr.id(), "BoxSize") : 0.0;
    if (h5::has_attr(hdr.id(), "HubbleParam")) info.units.hubble = h5::attr_double(hdr.id(), "HubbleParam");
    h_free = stores_h_free(hdr.id());
  }
  // Spec >= 1.1 files hold physical (h-free) values; internal = stored x h^-hexp
  // (docs/snapshot-format.md sections 6 and 9).
  const double h_file = info.units.hubble;
  const double h_run = opt.expect_units ? opt.expect_units->hubble : h_file;
  if (h_free) {
    if (!(h_file > 0) || !std::isfinite(h_file))
      throw Error(path.string() + ": /Header HubbleParam " + std::to_string(h_file) + " must be > 0");
    // The same numbers mean other particles under another h: refuse, as for /Units.
    if (std::abs(h_file - h_run) > 1e-9 * h_run) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "%s: the file's HubbleParam %g differs from the run's %g; it stores h-free values, so its "
                    "particles would change size and mass in the run's h-scaled units (make the ICs with "
                    "mpsph-ic --hubble %g, or set HubbleParam %g)",
                    path.string().c_str(), h_file, h_run, h_run, h_file);
      throw Error(buf);
    }
    info.time *= h_run;
    info.box_size *= h_run;
    info.units.hubble = h_run;
  }
  // Counts per type per piece.
  std::vector<std::array<std::size_t, kNumTypes>> per_file;
  std::array<std::size_t, kNumTypes> total{};
  std::array<double, kNumTypes> mass_table{};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const fs::path& p = pieces[k];
    h5::Handle file = h5::open_file(p.string());
    if (opt.expect_units) check_units(file.id(), p.string(), *opt.expect_units);
    h5::Handle hdr = h5::open_group(file.id(), "Header");
    if (h5::has_attr(hdr.id(), "Flag_Entropy_ICs") && h5::attr_int(hdr.id(), "Flag_Entropy_ICs") != 0)
      throw Error(p.string() + ": /Header Flag_Entropy_ICs = " + str(h5::attr_int(hdr.id(), "Flag_Entropy_ICs")) +
                  ": the InternalEnergy datasets would hold entropies, which mpsph cannot start from; "
                  "write u and set the flag to 0");
    if (h5::has_attr(hdr.id(), "MassTable")) {
      const auto mt = h5::attr_doubles(hdr.id(), "MassTable");
      if (mt.size() != kNumTypes) throw Error(p.string() + ": /Header MassTable must have 6 entries");
      for (int t = 0; t < kNumTypes; ++t) mass_table[t] = mt[t];
    }
    const std::array<std::size_t, kNumTypes> c = piece_counts(file.id(), hdr.id(), p.string());
    for (int t = 0; t < kNumTypes; ++t) total[t] += c[t];
    per_file.push_back(c);
  }
  {
    h5::Handle file = h5::open_file(pieces[0].string());
    h5::Handle hdr = h5::open_group(file.id(), "Header");
    check_totals(hdr.id(), pieces[0].string(), total);
  }
  if (total[5] > 0) throw Error(path.string() + ": PartType5 (black holes) is not supported by mpsph");
  // A sliced read takes rows [lo, lo + mine) of each type, in file order.
  std::array<std::size_t, kNumTypes> lo{}, mine = total;
  if (opt.slice) {
    const auto [r, P] = *opt.slice;
    for (int t = 0; t < kNumTypes; ++t) {
      lo[t] = std::size_t(std::uint64_t(total[t]) * std::uint64_t(r) / std::uint64_t(P));
      mine[t] = std::size_t(std::uint64_t(total[t]) * std::uint64_t(r + 1) / std::uint64_t(P)) - lo[t];
    }
  }
  reserve_particles(store, mine, path.string());
  if (total[0] > 0) store.add<double>("InternalEnergy", Family::Gas);

  std::array<std::size_t, kNumTypes> begin{};
  for (int t = 1; t < kNumTypes; ++t) begin[t] = begin[t - 1] + mine[t - 1];
  const std::size_t star_begin = begin[4];
  std::array<std::size_t, kNumTypes> filled{};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    h5::Handle file = h5::open_file(pieces[k].string());
    for (int t = 0; t < kNumTypes; ++t) {
      const std::size_t n = per_file[k][t];
      if (n == 0) continue;
      const std::string gname = "PartType" + std::to_string(t);
      const std::string where = pieces[k].string() + ":/" + gname;
      if (!h5::exists(file.id(), gname)) throw Error(where + ": group missing although NumPart_ThisFile says " + std::to_string(n));
      h5::Handle g = h5::open_group(file.id(), gname);
      // this piece holds the type's rows [filled, filled + n); the reader takes [lo, lo + mine)
      const std::size_t a = std::max(filled[t], lo[t]), b = std::min(filled[t] + n, lo[t] + mine[t]);
      const Rows rows{n, a < b ? a - filled[t] : 0, a < b ? b - a : 0};
      const std::size_t row = begin[t] + (a < b ? a - lo[t] : 0);
      for (const char* must : {"Coordinates", "Velocities", "ParticleIDs"})
        if (!h5::exists(g.id(), must)) throw Error(where + "/" + must + ": dataset missing");
      for (const auto& f : output_fields()) {
        if (!(f.type_mask & (1u << t))) continue;
        if (!h5::exists(g.id(), f.name)) continue;
        // Metallicity is the initial Z of cooling and chemistry (or carried
        // through unchanged): honoured, never dropped.
        const bool core = f.module == "core" || f.name == "InternalEnergy" || f.name == "Metallicity";
        if (!core && !opt.read_all_fields && !store.has(f.column_name())) continue;
        ensure_column(store, f);
        const std::size_t r = f.family == Family::All ? row : f.family == Family::Gas ? row : row - star_begin;
        read_field(g.id(), where, f, store, r, rows);
        if (h_free && f.h != 0) to_internal(f, store, r, rows.n, std::pow(h_run, -f.h));
      }
      if (!opt.read_all_fields) reject_element_groups(g.id(), where);
      if (t == 0 && !store.has("SmoothingLength")) check_smoothing_lengths(g.id(), where, store, row, rows);
      if (!h5::exists(g.id(), "Masses")) {
        if (mass_table[t] <= 0)
          throw Error(where + "/Masses: dataset missing and /Header MassTable[" + std::to_string(t) + "] is not > 0");
        const double m = h_free ? mass_table[t] * h_run : mass_table[t];
        for (std::size_t i = 0; i < rows.n; ++i) store.mass()[row + i] = m;
      }
      if (t == 0 && !h5::exists(g.id(), "InternalEnergy"))
        throw Error(where + "/InternalEnergy: dataset missing (gas needs a specific internal energy)");
      filled[t] += n;
    }
  }
  validate_particles(store, path.string());
  return info;
}

void reserve_particles(ParticleStore& store, const std::array<std::size_t, kNumTypes>& counts,
                       const std::string& source) {
  std::size_t n = 0;
  for (std::size_t c : counts) n += c;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double need = double(n) * kMinBytesPerParticle, have = double(pages) * double(page);
  if (pages > 0 && page > 0 && need > have) {
    char buf[256];
    std::snprintf(buf, sizeof buf, ": %zu particles need at least %.3g GB of memory; this machine has %.3g GB", n,
                  need / 1e9, have / 1e9);
    throw Error(source + buf);
  }
  try {
    store.reset(counts);
  } catch (const std::bad_alloc&) {
    throw Error(source + ": out of memory reserving " + std::to_string(n) + " particles");
  }
}

namespace {

// A value a float32 snapshot can hold, with room for the products the run
// forms (|v|^2, m u): finite and |x| <= kMaxMagnitude.
bool representable(double x) { return std::isfinite(x) && std::abs(x) <= kMaxMagnitude; }
// A mass or energy: also positive and not so small that float32 makes it 0.
bool positive_representable(double x) { return representable(x) && x >= kMinPositive; }

std::string vec_text(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v[0], v[1], v[2]);
  return buf;
}

}  // namespace

void validate_particles(const ParticleStore& store, const std::string& source) {
  auto type_of = [&](std::size_t i) { return int(store.type()[i]); };
  auto where = [&](std::size_t i, const char* ds) {
    return source + ": PartType" + std::to_string(type_of(i)) + "/" + ds + ": particle ID " +
           std::to_string(store.id()[i]) + " at " + vec_text(store.pos()[i]) + " (index " + std::to_string(i) + ")";
  };
  char range[96];
  std::snprintf(range, sizeof range, "finite, |x| <= %g", kMaxMagnitude);
  char prange[96];
  std::snprintf(prange, sizeof prange, "finite, between %g and %g", kMinPositive, kMaxMagnitude);
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!representable(store.pos()[i][k]))
        throw Error(where(i, "Coordinates") + " has x = " + vec_text(store.pos()[i]) + " (must be " + range + ")");
      if (!representable(store.vel()[i][k]))
        throw Error(where(i, "Velocities") + " has v = " + vec_text(store.vel()[i]) + " (must be " + range + ")");
    }
    if (!positive_representable(store.mass()[i]))
      throw Error(where(i, "Masses") + " has mass " + fmt_value(store.mass()[i]) + " (must be > 0: " + prange + ")");
  }
  if (store.has("InternalEnergy")) {
    const auto& u = store.get<double>("InternalEnergy");
    for (std::size_t i = 0; i < store.n_gas(); ++i)
      if (!positive_representable(u[i]))
        throw Error(where(i, "InternalEnergy") + " has u = " + fmt_value(u[i]) + " (must be > 0: " + prange + ")");
  }
  if (store.has("Metallicity")) {
    const auto& z = store.get<double>("Metallicity");
    for (std::size_t i = 0; i < store.n_gas(); ++i)
      if (!(z[i] >= 0 && z[i] <= 1))
        throw Error(where(i, "Metallicity") + " has Z = " + fmt_value(z[i]) + " (a mass fraction: 0 <= Z <= 1)");
  }
  if (store.has("StarMetallicity")) {
    const auto& z = store.get<double>("StarMetallicity");
    for (std::size_t j = 0; j < store.n_star(); ++j)
      if (!(z[j] >= 0 && z[j] <= 1))
        throw Error(where(store.star_begin() + j, "Metallicity") + " has Z = " + fmt_value(z[j]) +
                    " (a mass fraction: 0 <= Z <= 1)");
  }
  std::unordered_map<std::uint64_t, std::size_t> seen;
  seen.reserve(store.size());
  for (std::size_t i = 0; i < store.size(); ++i) {
    auto [it, fresh] = seen.emplace(store.id()[i], i);
    if (!fresh)
      throw Error(where(i, "ParticleIDs") + " duplicates the ID of particle index " + std::to_string(it->second));
  }
}

std::string fmt_value(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

SnapshotInfo read_initial_conditions(const fs::path& path, ParticleStore& store, const ReadOptions& opt) {
  if (!fs::exists(path)) throw Error(path.string() + ": initial-condition file does not exist");
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  static const char hdf5_sig[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (std::memcmp(sig, hdf5_sig, 8) == 0) return read_snapshot(path, store, opt);
  SnapshotInfo info = read_gadget_binary(path, store);
  if (opt.slice) {
    // (one file, read whole: the share is cut out afterwards)
    const auto [r, P] = *opt.slice;
    std::vector<std::size_t> others;
    std::size_t begin = 0;
    for (int t = 0; t < kNumTypes; ++t) {
      const std::uint64_t n = store.count(t);
      const std::size_t lo = std::size_t(n * std::uint64_t(r) / std::uint64_t(P));
      const std::size_t hi = std::size_t(n * std::uint64_t(r + 1) / std::uint64_t(P));
      for (std::size_t k = 0; k < n; ++k)
        if (k < lo || k >= hi) others.push_back(begin + k);
      begin += n;
    }
    if (!others.empty()) store.remove(others);
  }
  return info;
}

}  // namespace mpsph::io
