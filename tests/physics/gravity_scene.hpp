#pragma once
// Runs a gravity-only scene through the full Simulation step loop: writes the
// particles as an HDF5 IC file into a fresh folder, parses a parameter text
// (common gravity keys + the caller's), and runs to TimeMax. Results are read
// back from what the run wrote: energy.txt (one line per TimeBetStatistics,
// at synchronised times) and the last snapshot.

#include <filesystem>
#include <memory>
#include <array>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include <mpi.h>
#include <unistd.h>

#include "mpsph/core/comm.hpp"
#include "mpsph/core/params.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/io/snapshot.hpp"
#include "mpsph/sim/modules.hpp"
#include "mpsph/sim/parameter_table.hpp"
#include "mpsph/sim/simulation.hpp"

namespace mpsph::scene {

inline void ensure_mpi() {
  int inited = 0;
  MPI_Initialized(&inited);
  if (!inited) {
    int argc = 0;
    char** argv = nullptr;
    MPI_Init(&argc, &argv);
  }
}

// The folder of this process's scenes in the temporary directory, removed
// when the process ends (set MPSPH_KEEP_TEST_OUTPUT to keep it).
struct ProcessOutputRoot {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("physics_out." + std::to_string(::getpid()));
  ~ProcessOutputRoot() {
    std::error_code ec;
    if (!std::getenv("MPSPH_KEEP_TEST_OUTPUT")) std::filesystem::remove_all(path, ec);
  }
};

inline std::filesystem::path scene_dir(const std::string& name) {
  // With MPSPH_BINARY_DIR set, scenes go below it (kept); otherwise each
  // process (ctest runs every test as its own) gets its own temporary folder.
  static ProcessOutputRoot root;
  const char* bin = std::getenv("MPSPH_BINARY_DIR");
  std::filesystem::path d = bin ? std::filesystem::path(bin) / "physics_out" / name : root.path / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

struct SceneResult {
  std::filesystem::path out;
  std::uint64_t steps = 0;
  double wall_seconds = 0;
  std::uint64_t woken = 0;  // wake-ups by the timestep limiter
};

// The scene's IC file, in the run's HubbleParam (IC files carry the run's h:
// spec 1.1 files are h-free and the reader refuses another h).
inline void write_scene_ics(const std::filesystem::path& file, const ParticleStore& ics, io::SnapshotInfo info,
                            const ParameterSet& params) {
  info.units.hubble = params.get_double("HubbleParam");
  io::write_snapshot(file, ics, info);
}

// A scene whose Simulation stays alive after the run, for tests that inspect
// the particles in double precision or a module's own counters.
struct LiveScene {
  std::filesystem::path out;
  std::unique_ptr<ParameterRegistry> registry;
  std::unique_ptr<ParameterSet> params;
  std::unique_ptr<sim::Simulation> sim;
};
inline LiveScene start_scene(const std::string& name, const ParticleStore& ics, const std::string& keys,
                             const io::SnapshotInfo& ic_info = {},
                             const sim::ModuleCatalog& modules = sim::standard_modules()) {
  ensure_mpi();
  LiveScene s;
  const auto dir = scene_dir(name);
  const std::string text = "InitCondFile " + (dir / "ics.hdf5").string() + "\nOutputDir " + (dir / "out").string() +
                           "\nProgressEvery 1000000000\n" + keys;
  s.out = dir / "out";
  s.registry = std::make_unique<ParameterRegistry>(sim::build_parameter_registry(modules));
  s.params = std::make_unique<ParameterSet>(ParameterSet::parse_text(text, name + ".param", *s.registry));
  write_scene_ics(dir / "ics.hdf5", ics, ic_info, *s.params);
  s.sim = std::make_unique<sim::Simulation>(*s.params, Comm(), modules);
  return s;
}

// Parameter text `base` with each "Key value" line of `overrides` replacing
// the line of the same key (or appended): for runs that vary one setting.
inline std::string override_keys(const std::string& base, const std::string& overrides) {
  auto key_of = [](const std::string& line) { return line.substr(0, line.find_first_of(" \t")); };
  std::vector<std::string> lines;
  std::istringstream b(base);
  for (std::string l; std::getline(b, l);)
    if (!l.empty()) lines.push_back(l);
  std::istringstream o(overrides);
  for (std::string l; std::getline(o, l);) {
    if (l.empty()) continue;
    bool replaced = false;
    for (auto& x : lines)
      if (key_of(x) == key_of(l)) {
        x = l;
        replaced = true;
      }
    if (!replaced) lines.push_back(l);
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Writes `ics` as an HDF5 IC file (units and periodic box from `ic_info`)
// and runs the Simulation with `keys`: every parameter line except the files.
inline SceneResult run_scene(const std::string& name, const ParticleStore& ics, const std::string& keys,
                             const io::SnapshotInfo& ic_info = {},
                             const sim::ModuleCatalog& modules = sim::standard_modules()) {
  ensure_mpi();
  const auto dir = scene_dir(name);
  const std::string text = "InitCondFile " + (dir / "ics.hdf5").string() + "\nOutputDir " + (dir / "out").string() +
                           "\nProgressEvery 1000000000\n" + keys;
  const ParameterRegistry registry = sim::build_parameter_registry(modules);
  const ParameterSet params = ParameterSet::parse_text(text, name + ".param", registry);
  write_scene_ics(dir / "ics.hdf5", ics, ic_info, params);
  Comm comm;
  const double t0 = MPI_Wtime();
  sim::Simulation s(params, comm, modules);
  s.run();
  return {dir / "out", s.steps(), MPI_Wtime() - t0, s.woken()};
}

inline SceneResult run_gravity_scene(const std::string& name, const ParticleStore& ics, const std::string& keys) {
  return run_scene(name, ics, "GravityOn 1\n" + keys);
}

// energy.txt rows: time kinetic thermal potential total px py pz Lx Ly Lz
// radiated total+radiated decoupling_unbalanced density_renewal.
using EnergyRow = std::array<double, 15>;
inline std::vector<EnergyRow> read_energy(const std::filesystem::path& out) {
  std::ifstream f(out / "energy.txt");
  std::vector<EnergyRow> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    EnergyRow r{};
    for (auto& v : r) is >> v;
    rows.push_back(r);
  }
  return rows;
}

// The highest-numbered snapshot_NNN.hdf5 in `out`.
inline void read_last_snapshot(const std::filesystem::path& out, ParticleStore& store) {
  std::filesystem::path last;
  for (const auto& e : std::filesystem::directory_iterator(out))
    if (e.path().extension() == ".hdf5" && e.path().filename().string().rfind("snapshot_", 0) == 0 &&
        (last.empty() || e.path().filename() > last.filename()))
      last = e.path();
  io::read_snapshot(last, store);
}

}  // namespace mpsph::scene
