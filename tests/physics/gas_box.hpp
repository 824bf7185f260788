#pragma once
// A static periodic lattice of gas for the module scenes (cooling, star
// formation, enrichment): uniform density and temperature, no pressure
// gradients, h = 0.7 units; reading one dataset of a snapshot, and a
// per-step log (energy.txt, sfr.txt, feedback.txt) as named columns.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "mpsph/core/constants.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::scene {

inline const Units kUnits{3.085678e21, 1.989e43, 1e5, 0.7};

// A static periodic lattice of gas at hydrogen density n_h and temperature T
// (the code's T <-> u convention), side `side` (code length), n_per_side^3
// particles: no pressure gradients, so nothing moves unless a module acts.
struct Box {
  ParticleStore ics;
  io::SnapshotInfo info;
  double rho = 0, u = 0;
};
// Code density (kUnits, h = 0.7) of gas with hydrogen number density n_h (cm^-3).
inline double code_density(double n_h) {
  const double rho_cgs = n_h * constants::proton_mass_g / constants::hydrogen_mass_fraction;
  return rho_cgs / (kUnits.density_cgs() * kUnits.hubble * kUnits.hubble);
}

inline Box make_box(double n_h, double T, double side = 10.0, int n_per_side = 8) {
  Box b;
  ics::LatticeOptions opt;
  opt.n_per_side = n_per_side;
  opt.box = side;
  opt.density = code_density(n_h);
  b.rho = opt.density;
  b.u = kUnits.gas_u(T);
  opt.pressure = constants::gamma_minus_1 * opt.density * b.u;
  ics::to_store(ics::make_lattice(opt), b.ics);
  b.info.units = kUnits;
  b.info.box_size = opt.box;
  return b;
}

// A dataset in internal (h-scaled) units: spec >= 1.1 files store h-free values,
// internal = stored x h^(length_scaling + mass_scaling) (docs/snapshot-format.md
// section 6); "never" times (< 0) stay.
inline std::vector<double> read_column(const std::filesystem::path& snapshot, int type, const std::string& name) {
  h5::Handle f = h5::open_file(snapshot.string());
  h5::Handle g = h5::open_group(f.id(), "PartType" + std::to_string(type));
  std::vector<double> v(h5::dataset_shape(g.id(), name).n);
  h5::read_dataset(g.id(), name, H5T_NATIVE_DOUBLE, v.data());
  h5::Handle hdr = h5::open_group(f.id(), "Header");
  if (!h5::has_attr(hdr.id(), "SnapshotSpecVersion") || h5::attr_string(hdr.id(), "SnapshotSpecVersion") == "1.0")
    return v;
  const double h = h5::attr_double(hdr.id(), "HubbleParam");
  h5::Handle d(H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  const double p = h5::attr_double(d.id(), "length_scaling") + h5::attr_double(d.id(), "mass_scaling");
  const bool time = h5::attr_string(d.id(), "VarDescription").find(" U_T") != std::string::npos;
  if (p == 0) return v;
  const double s = std::pow(h, p);
  for (double& x : v)
    if (!(time && x < 0)) x *= s;
  return v;
}

inline std::vector<double> read_gas_column(const std::filesystem::path& snapshot, const std::string& name) {
  return read_column(snapshot, 0, name);
}

// A log whose first line names the columns ("# time ..."); later comment lines are skipped.
inline std::map<std::string, std::vector<double>> read_log(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::istringstream h(line.substr(1));
  std::vector<std::string> names;
  for (std::string n; h >> n;) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream r(line);
    for (const auto& n : names) {
      double v;
      r >> v;
      cols[n].push_back(v);
    }
  }
  return cols;
}

}  // namespace mpsph::scene
