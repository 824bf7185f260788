#include <cmath>
#include <cstring>
#include <fstream>
#include <unordered_map>

#include "mpsph/core/error.hpp"
#include "mpsph/io/fields.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::io {

namespace {

namespace fs = std::filesystem;

// The files of one snapshot: `x.hdf5`, or `x.0.hdf5 … x.(k-1).hdf5`.
std::vector<fs::path> snapshot_pieces(const fs::path& path, int num_files) {
  if (num_files <= 1) return {path};
  const std::string s = path.string();
  const std::string tail = ".0.hdf5";
  if (s.size() < tail.size() || s.compare(s.size() - tail.size(), tail.size(), tail) != 0)
    throw Error(s + ": header says NumFilesPerSnapshot = " + std::to_string(num_files) +
                ", so name the first piece (…" + tail + ")");
  const std::string stem = s.substr(0, s.size() - tail.size());
  std::vector<fs::path> out;
  for (int i = 0; i < num_files; ++i) out.emplace_back(stem + "." + std::to_string(i) + ".hdf5");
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

// Reads dataset `name` of one type group into rows [row0, row0+n) of a column.
template <class T>
void read_rows(hid_t group, const std::string& where, const std::string& name, hid_t mem, std::size_t n,
               std::size_t cols, T* dest) {
  const h5::DatasetShape s = h5::dataset_shape(group, name);
  if (s.n != n || s.cols != cols)
    throw Error(where + "/" + name + ": shape (" + std::to_string(s.n) + (s.cols ? "," + std::to_string(s.cols) : "") +
                ") but expected (" + std::to_string(n) + (cols ? "," + std::to_string(cols) : "") + ")");
  if (n > 0) h5::read_dataset(group, name, mem, dest);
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
                std::size_t row0, std::size_t n) {
  const std::string& c = f.column_name();
  switch (f.mem) {
    case MemType::Vec3:
      read_rows(group, where, f.name, H5T_NATIVE_DOUBLE, n, 3, store.get<Vec3>(c).data() + row0);
      break;
    case MemType::Double:
      read_rows(group, where, f.name, H5T_NATIVE_DOUBLE, n, 0, store.get<double>(c).data() + row0);
      break;
    case MemType::Float:
      read_rows(group, where, f.name, H5T_NATIVE_FLOAT, n, 0, store.get<float>(c).data() + row0);
      break;
    case MemType::U64:
      read_rows(group, where, f.name, H5T_NATIVE_UINT64, n, 0, store.get<std::uint64_t>(c).data() + row0);
      break;
    case MemType::U32:
      read_rows(group, where, f.name, H5T_NATIVE_UINT32, n, 0, store.get<std::uint32_t>(c).data() + row0);
      break;
    case MemType::U8:
      read_rows(group, where, f.name, H5T_NATIVE_UINT8, n, 0, store.get<std::uint8_t>(c).data() + row0);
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
    const int nfiles = h5::has_attr(hdr.id(), "NumFilesPerSnapshot")
                           ? int(h5::attr_int(hdr.id(), "NumFilesPerSnapshot")) : 1;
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
  for (const auto& p : pieces) {
    h5::Handle file = h5::open_file(p.string());
    if (opt.expect_units) check_units(file.id(), p.string(), *opt.expect_units);
    h5::Handle hdr = h5::open_group(file.id(), "Header");
    const auto n = h5::attr_uints(hdr.id(), "NumPart_ThisFile");
    if (n.size() != kNumTypes)
      throw Error(p.string() + ": /Header NumPart_ThisFile must have 6 entries, has " + std::to_string(n.size()));
    if (h5::has_attr(hdr.id(), "MassTable")) {
      const auto mt = h5::attr_doubles(hdr.id(), "MassTable");
      if (mt.size() != kNumTypes) throw Error(p.string() + ": /Header MassTable must have 6 entries");
      for (int t = 0; t < kNumTypes; ++t) mass_table[t] = mt[t];
    }
    std::array<std::size_t, kNumTypes> c{};
    for (int t = 0; t < kNumTypes; ++t) {
      c[t] = n[t];
      total[t] += n[t];
    }
    per_file.push_back(c);
  }
  if (total[5] > 0) throw Error(path.string() + ": PartType5 (black holes) is not supported by mpsph");
  store.reset(total);
  if (total[0] > 0) store.add<double>("InternalEnergy", Family::Gas);

  std::array<std::size_t, kNumTypes> begin{};
  for (int t = 1; t < kNumTypes; ++t) begin[t] = begin[t - 1] + total[t - 1];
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
      const std::size_t row = begin[t] + filled[t];
      for (const char* must : {"Coordinates", "Velocities", "ParticleIDs"})
        if (!h5::exists(g.id(), must)) throw Error(where + "/" + must + ": dataset missing");
      for (const auto& f : output_fields()) {
        if (!(f.type_mask & (1u << t))) continue;
        if (!h5::exists(g.id(), f.name)) continue;
        const bool core = f.module == "core" || f.name == "InternalEnergy";
        if (!core && !opt.read_all_fields && !store.has(f.column_name())) continue;
        ensure_column(store, f);
        const std::size_t r = f.family == Family::All ? row : f.family == Family::Gas ? row : row - star_begin;
        read_field(g.id(), where, f, store, r, n);
        if (h_free && f.h != 0) to_internal(f, store, r, n, std::pow(h_run, -f.h));
      }
      if (!h5::exists(g.id(), "Masses")) {
        if (mass_table[t] <= 0)
          throw Error(where + "/Masses: dataset missing and /Header MassTable[" + std::to_string(t) + "] is not > 0");
        const double m = h_free ? mass_table[t] * h_run : mass_table[t];
        for (std::size_t i = 0; i < n; ++i) store.mass()[row + i] = m;
      }
      if (t == 0 && !h5::exists(g.id(), "InternalEnergy"))
        throw Error(where + "/InternalEnergy: dataset missing (gas needs a specific internal energy)");
      filled[t] += n;
    }
  }
  validate_particles(store, path.string());
  return info;
}

void validate_particles(const ParticleStore& store, const std::string& source) {
  auto type_of = [&](std::size_t i) { return int(store.type()[i]); };
  auto where = [&](std::size_t i, const char* ds) {
    return source + ": PartType" + std::to_string(type_of(i)) + "/" + ds + ": particle ID " +
           std::to_string(store.id()[i]) + " (index " + std::to_string(i) + ")";
  };
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(store.pos()[i][k])) throw Error(where(i, "Coordinates") + " is not finite");
      if (!std::isfinite(store.vel()[i][k])) throw Error(where(i, "Velocities") + " is not finite");
    }
    if (!(store.mass()[i] > 0) || !std::isfinite(store.mass()[i]))
      throw Error(where(i, "Masses") + " has mass " + std::to_string(store.mass()[i]) + " (must be > 0)");
  }
  if (store.has("InternalEnergy")) {
    const auto& u = store.get<double>("InternalEnergy");
    for (std::size_t i = 0; i < store.n_gas(); ++i)
      if (!(u[i] > 0) || !std::isfinite(u[i]))
        throw Error(where(i, "InternalEnergy") + " has u = " + std::to_string(u[i]) + " (must be > 0 and finite)");
  }
  std::unordered_map<std::uint64_t, std::size_t> seen;
  seen.reserve(store.size());
  for (std::size_t i = 0; i < store.size(); ++i) {
    auto [it, fresh] = seen.emplace(store.id()[i], i);
    if (!fresh)
      throw Error(where(i, "ParticleIDs") + " duplicates the ID of particle index " + std::to_string(it->second));
  }
}

SnapshotInfo read_initial_conditions(const fs::path& path, ParticleStore& store, const ReadOptions& opt) {
  if (!fs::exists(path)) throw Error(path.string() + ": initial-condition file does not exist");
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  static const char hdf5_sig[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (std::memcmp(sig, hdf5_sig, 8) == 0) return read_snapshot(path, store, opt);
  return read_gadget_binary(path, store);
}

}  // namespace mpsph::io
