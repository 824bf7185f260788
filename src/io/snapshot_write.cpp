#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/version.hpp"
#include "mpsph/io/fields.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::io {

namespace {

constexpr const char* kSpecVersion = "1.1";

std::string full(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string token(const char* name, double p) {
  if (p == 0) return "";
  return std::string(" ") + name + (p == 1 ? std::string() : "^" + full(p));
}

// Multiplies a stored value into cgs, excluding a and h factors.
double cgs_factor(const OutputField& f, const Units& u) {
  switch (f.unit) {
    case UnitKind::Code:
      return std::pow(u.length_cm, f.L) * std::pow(u.mass_g, f.M) * std::pow(u.velocity_cm_s, f.V);
    case UnitKind::Time: return u.time_s();
    case UnitKind::SolarMassYr: return constants::solar_mass_g / constants::seconds_per_year;
    case UnitKind::Temperature:
    case UnitKind::None: return 1.0;
  }
  return 1.0;
}

std::string var_description(const OutputField& f) {
  std::string tokens;
  switch (f.unit) {
    case UnitKind::Code: tokens = token("U_L", f.L) + token("U_M", f.M) + token("U_V", f.V); break;
    case UnitKind::Time: tokens = " U_T"; break;
    case UnitKind::SolarMassYr: tokens = " SOLAR_MASS SEC_PER_YEAR^-1"; break;
    case UnitKind::Temperature: return f.name + " [K]";
    case UnitKind::None: break;
  }
  return f.name + tokens + " [" + f.cgs_text + "]";
}

hid_t file_type(DiskType t) {
  switch (t) {
    case DiskType::F32: return H5T_IEEE_F32LE;
    case DiskType::F64: return H5T_IEEE_F64LE;
    case DiskType::U64: return H5T_STD_U64LE;
    case DiskType::U32: return H5T_STD_U32LE;
    case DiskType::U8: return H5T_STD_U8LE;
  }
  return H5T_IEEE_F64LE;
}

// The stored value of a field is the internal (h-scaled) value times h^f.h,
// i.e. physical in units of U_L, U_M, U_V (spec 1.1, section 6), computed as
// internal / c with c = h^-f.h, the factor the reader multiplies by: then
// write(read(stored)) gives the stored bits back, so restarting from a
// snapshot and writing it again is bit-identical. Negative times are "never"
// markers (-1) and stay as they are.
double stored_divisor(const OutputField& f, const Units& u) { return f.h == 0 ? 1.0 : std::pow(u.hubble, -f.h); }

template <class T>
std::vector<T> divided(const T* x, std::size_t n, double c, bool keep_negative) {
  std::vector<T> out(x, x + n);
  for (T& v : out)
    if (!(keep_negative && v < 0)) v = T(v / c);
  return out;
}

void write_attrs(hid_t ds, const OutputField& f, const Units& units);

void write_field(hid_t group, const OutputField& f, const ColumnBase& col, std::size_t first, std::size_t n,
                 const Units& units) {
  h5::Handle ds;
  const double s = stored_divisor(f, units);
  const bool keep_negative = f.unit == UnitKind::Time;
  switch (f.mem) {
    case MemType::Vec3: {
      const auto& v = static_cast<const Column<Vec3>&>(col).data;
      if (s == 1.0) {
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_DOUBLE, file_type(f.disk), n, 3, v.data() + first);
      } else {
        std::vector<Vec3> w(v.begin() + std::ptrdiff_t(first), v.begin() + std::ptrdiff_t(first + n));
        for (Vec3& x : w)
          for (int k = 0; k < 3; ++k) x[k] /= s;
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_DOUBLE, file_type(f.disk), n, 3, w.data());
      }
      break;
    }
    case MemType::Double: {
      const auto& v = static_cast<const Column<double>&>(col).data;
      if (s == 1.0) {
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_DOUBLE, file_type(f.disk), n, 0, v.data() + first);
      } else {
        const auto w = divided(v.data() + first, n, s, keep_negative);
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_DOUBLE, file_type(f.disk), n, 0, w.data());
      }
      break;
    }
    case MemType::Float: {
      const auto& v = static_cast<const Column<float>&>(col).data;
      if (s == 1.0) {
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_FLOAT, file_type(f.disk), n, 0, v.data() + first);
      } else {
        const auto w = divided(v.data() + first, n, s, keep_negative);
        ds = h5::write_dataset(group, f.name, H5T_NATIVE_FLOAT, file_type(f.disk), n, 0, w.data());
      }
      break;
    }
    case MemType::U64: {
      const auto& v = static_cast<const Column<std::uint64_t>&>(col).data;
      ds = h5::write_dataset(group, f.name, H5T_NATIVE_UINT64, file_type(f.disk), n, 0, v.data() + first);
      break;
    }
    case MemType::U32: {
      const auto& v = static_cast<const Column<std::uint32_t>&>(col).data;
      ds = h5::write_dataset(group, f.name, H5T_NATIVE_UINT32, file_type(f.disk), n, 0, v.data() + first);
      break;
    }
    case MemType::U8: {
      const auto& v = static_cast<const Column<std::uint8_t>&>(col).data;
      ds = h5::write_dataset(group, f.name, H5T_NATIVE_UINT8, file_type(f.disk), n, 0, v.data() + first);
      break;
    }
  }
  write_attrs(ds.id(), f, units);
}

void write_attrs(hid_t ds, const OutputField& f, const Units& units) {
  const double factor = cgs_factor(f, units);
  // Non-comoving runs store h-free values (h folded in above), so every a- and
  // h-exponent is 0: value x CGSConversionFactor is the physical cgs value.
  const double aexp = 0.0, hexp = 0.0;
  h5::attr(ds, "VarDescription", var_description(f));
  h5::attr(ds, "CGSConversionFactor", factor);
  h5::attr(ds, "aexp-scale-exponent", aexp);
  h5::attr(ds, "h-scale-exponent", hexp);
  h5::attr(ds, "a_scaling", aexp);
  h5::attr(ds, "h_scaling", hexp);
  // Exponents of the code units the stored value scales with; Msun/yr is a
  // mass per time, U_M U_L^-1 U_V.
  const bool solar = f.unit == UnitKind::SolarMassYr;
  h5::attr(ds, "length_scaling", solar ? -1.0 : f.unit == UnitKind::Code || f.unit == UnitKind::Time ? f.L : 0.0);
  h5::attr(ds, "mass_scaling", solar ? 1.0 : f.unit == UnitKind::Code ? f.M : 0.0);
  h5::attr(ds, "velocity_scaling", solar ? 1.0 : f.unit == UnitKind::Code || f.unit == UnitKind::Time ? f.V : 0.0);
  h5::attr(ds, "to_cgs", factor);
  h5::attr(ds, "Description", f.description);
}

bool mem_type_matches(const OutputField& f, const ColumnBase& c) {
  switch (f.mem) {
    case MemType::Vec3: return c.type() == typeid(Vec3);
    case MemType::Double: return c.type() == typeid(double);
    case MemType::Float: return c.type() == typeid(float);
    case MemType::U64: return c.type() == typeid(std::uint64_t);
    case MemType::U32: return c.type() == typeid(std::uint32_t);
    case MemType::U8: return c.type() == typeid(std::uint8_t);
  }
  return false;
}

std::string mpi_version() {
  char buf[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(buf, &len);
  std::string s(buf, len);
  if (auto nl = s.find_first_of(",\n"); nl != std::string::npos) s.resize(nl);
  return s;
}

// Physical time in Julian Gyr (pynbody's Gyr), the OWLS/EAGLE Time_GYR.
double time_gyr(const SnapshotInfo& info) { return info.units.time_to_s(info.time) / 3.15576e16; }

void write_header(hid_t file, const ParticleStore& store, const SnapshotInfo& info) {
  h5::Handle hdr = h5::create_group(file, "Header");
  std::vector<std::uint64_t> n(6);
  std::vector<std::uint32_t> lo(6), hi(6);
  for (int t = 0; t < kNumTypes; ++t) {
    n[t] = store.count(t);
    const std::uint64_t all = info.total ? (*info.total)[std::size_t(t)] : n[t];
    lo[t] = std::uint32_t(all & 0xffffffffu);
    hi[t] = std::uint32_t(all >> 32);
  }
  h5::attr(hdr.id(), "NumPart_ThisFile", n);
  h5::attr(hdr.id(), "NumPart_Total", lo);
  h5::attr(hdr.id(), "NumPart_Total_HighWord", hi);
  h5::attr(hdr.id(), "MassTable", std::vector<double>(6, 0.0));
  // Stored h-free like the particle data (section 6): yt takes Time in units of
  // U_L/U_V and BoxSize in U_L; pynbody takes its time from Time_GYR.
  const double h = info.units.hubble;
  h5::attr(hdr.id(), "Time", info.time / h);
  h5::attr(hdr.id(), "Time_GYR", time_gyr(info));
  h5::attr(hdr.id(), "Redshift", 0.0);
  h5::attr(hdr.id(), "BoxSize", info.box_size / h);
  h5::attr(hdr.id(), "NumFilesPerSnapshot", std::int32_t(info.num_files));
  h5::attr(hdr.id(), "Omega0", 0.0);
  h5::attr(hdr.id(), "OmegaLambda", 0.0);
  h5::attr(hdr.id(), "OmegaBaryon", 0.0);
  h5::attr(hdr.id(), "HubbleParam", info.units.hubble);
  h5::attr(hdr.id(), "Flag_Sfr", std::int32_t(info.flag_sfr));
  h5::attr(hdr.id(), "Flag_Cooling", std::int32_t(info.flag_cooling));
  h5::attr(hdr.id(), "Flag_Feedback", std::int32_t(info.flag_feedback));
  h5::attr(hdr.id(), "Flag_StellarAge", std::int32_t(info.flag_stellar_age));
  h5::attr(hdr.id(), "Flag_Metals", std::int32_t(info.flag_metals));
  h5::attr(hdr.id(), "Flag_Entropy_ICs", std::int32_t{0});
  h5::attr(hdr.id(), "Flag_DoublePrecision", std::int32_t{1});
  h5::attr(hdr.id(), "Git_commit", git_commit());
  h5::attr(hdr.id(), "Git_date", git_date());
  h5::attr(hdr.id(), "SnapshotSpecVersion", std::string(kSpecVersion));
}

// Parameters the readers interpret as lengths of the stored data (yt merges
// BoxSize over the header, pynbody builds eps from the softenings): written
// h-free like the data. Every other parameter is written as the run read it.
bool reader_length(const std::string& key) {
  return key == "BoxSize" || key.rfind("SofteningComovingClass", 0) == 0 || key.rfind("SofteningMaxPhysClass", 0) == 0;
}

void write_parameters(hid_t file, const SnapshotInfo& info) {
  h5::Handle g = h5::create_group(file, "Parameters");
  if (!info.params) return;
  const double h = info.units.hubble;
  for (const auto& spec : info.params->registry().specs()) {
    const std::string& v = info.params->values().at(spec.name);
    switch (spec.type) {
      case ParamType::Double: {
        double x = std::strtod(v.c_str(), nullptr);
        // Non-comoving runs: the physical softening is the comoving one
        // (setup.cpp accepts 0 for it); pynbody takes min(comoving, max-phys).
        if (x == 0 && spec.name.rfind("SofteningMaxPhysClass", 0) == 0)
          x = info.params->get_double("SofteningComovingClass" + spec.name.substr(21));
        h5::attr(g.id(), spec.name, reader_length(spec.name) ? x / h : x);
        break;
      }
      case ParamType::Int:
      case ParamType::Bool: h5::attr(g.id(), spec.name, std::int32_t(std::strtol(v.c_str(), nullptr, 10))); break;
      default: h5::attr(g.id(), spec.name, v); break;
    }
  }
  h5::attr(g.id(), "Time_GYR", time_gyr(info));
}

void write_config(hid_t file, const SnapshotInfo& info) {
  h5::Handle g = h5::create_group(file, "Config");
  h5::attr(g.id(), "SPH_KERNEL", std::string("cubic"));
  h5::attr(g.id(), "GAMMA", constants::gamma);
  h5::attr(g.id(), "NTYPES", 6.0);
  h5::attr(g.id(), "DOUBLEPRECISION", std::int32_t{1});
  if (info.box_size > 0) h5::attr(g.id(), "PERIODIC", std::int32_t{1});
  for (const auto& [k, v] : info.config) h5::attr(g.id(), k, v);
  h5::attr(g.id(), "COMPILER", std::string("GCC " __VERSION__));
  h5::attr(g.id(), "HDF5_VERSION", h5::library_version());
  h5::attr(g.id(), "MPI_VERSION", mpi_version());
}

void write_units(hid_t file, const Units& u) {
  h5::Handle g = h5::create_group(file, "Units");
  h5::attr(g.id(), "UnitLength_in_cm", u.length_cm);
  h5::attr(g.id(), "UnitMass_in_g", u.mass_g);
  h5::attr(g.id(), "UnitVelocity_in_cm_per_s", u.velocity_cm_s);
  h5::attr(g.id(), "UnitTime_in_s", u.time_s());
  h5::attr(g.id(), "UnitDensity_in_cgs", u.density_cgs());
  h5::attr(g.id(), "UnitEnergy_in_cgs", u.energy_cgs());
  h5::attr(g.id(), "UnitPressure_in_cgs", u.pressure_cgs());
}

// Gas Temperature in K from u by the code's one T <-> u convention
// (Units::gas_temperature), in every snapshot and IC, so that yt and pynbody
// need no ElectronAbundance or mean molecular weight of their own.
void write_temperature(hid_t group, const ParticleStore& store, const Units& units) {
  if (!store.has("InternalEnergy") || store.has("Temperature")) return;
  const auto& u = store.get<double>("InternalEnergy");
  std::vector<double> temp(store.n_gas());
  for (std::size_t i = 0; i < temp.size(); ++i) temp[i] = units.gas_temperature(u[i]);
  h5::Handle ds = h5::write_dataset(group, "Temperature", H5T_NATIVE_DOUBLE, H5T_IEEE_F32LE, temp.size(), 0, temp.data());
  const OutputField f{"Temperature", Family::Gas, 1u, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0,
                      UnitKind::Temperature, "K", "gas temperature from u by the code's T <-> u convention "
                      "(mu_ionised at T >= 1e4 K, mu_neutral below; core/units.hpp gas_temperature)", "sph"};
  write_attrs(ds.id(), f, units);
}

}  // namespace

void write_snapshot(const std::filesystem::path& path, const ParticleStore& store, const SnapshotInfo& info) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  try {
    h5::Handle file = h5::create_file(tmp.string());
    write_header(file.id(), store, info);
    write_parameters(file.id(), info);
    write_config(file.id(), info);
    write_units(file.id(), info.units);
    if (!info.model_attributes.empty()) {
      h5::Handle g = h5::create_group(file.id(), "ICModel");
      for (const auto& [k, v] : info.model_attributes) {
        if (v.size() == 1) h5::attr(g.id(), k, v[0]);
        else h5::attr(g.id(), k, v);
      }
    }
    std::size_t first = 0;
    for (int t = 0; t < kNumTypes; ++t) {
      const std::size_t n = store.count(t);
      if (n == 0) continue;
      h5::Handle g = h5::create_group(file.id(), "PartType" + std::to_string(t));
      for (const std::vector<OutputField>* table : {&output_fields(), &info.module_fields}) {
        for (const auto& f : *table) {
          if (!(f.type_mask & (1u << t))) continue;
          const ColumnBase* col = nullptr;
          for (const ColumnBase* c : store.columns())
            if (c->name() == f.column_name()) col = c;
          if (!col) continue;
          if (!mem_type_matches(f, *col) || col->family() != f.family)
            throw Error("internal: particle field " + f.column_name() + " does not match the output-field table");
          const std::size_t off = f.family == Family::All ? first : 0;
          // "Group/Name" datasets (ElementAbundance/Iron, ...) live in a subgroup.
          if (const auto slash = f.name.find('/'); slash != std::string::npos) {
            const std::string sub = f.name.substr(0, slash);
            h5::Handle sg = h5::exists(g.id(), sub) ? h5::open_group(g.id(), sub) : h5::create_group(g.id(), sub);
            OutputField leaf = f;
            leaf.name = f.name.substr(slash + 1);
            write_field(sg.id(), leaf, *col, off, n, info.units);
          } else {
            write_field(g.id(), f, *col, off, n, info.units);
          }
        }
      }
      if (t == 0) write_temperature(g.id(), store, info.units);
      first += n;
    }
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  if (fs::exists(path)) fs::rename(path, path.string() + ".bak", ec);
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot rename the finished snapshot into place: " + ec.message());
}

}  // namespace mpsph::io
