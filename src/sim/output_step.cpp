// What a Simulation writes: snapshots, energy.txt, timings.txt, the progress
// line, and the diagnostic snapshot on failure.

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cctype>
#include <limits>
#include <optional>

#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/domain/exchange.hpp"
#include "mpsph/io/fields.hpp"
#include "mpsph/io/snapshot.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/time/steps.hpp"

namespace mpsph::sim {

namespace {
std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// The Simulation's own energy.txt columns, in order: the one place their
// names, units and print formats are written. Module columns follow them.
struct EnergyColumn {
  const char* name;
  const char* unit;
  const char* format;
  double (*value)(const Energies&);
};
constexpr EnergyColumn kEnergyColumns[] = {
    {"kinetic", "energy", "%.12e", [](const Energies& e) { return e.kinetic; }},
    {"thermal", "energy", "%.12e", [](const Energies& e) { return e.thermal; }},
    {"potential", "energy", "%.12e", [](const Energies& e) { return e.potential; }},
    {"total", "energy", "%.12e", [](const Energies& e) { return e.total(); }},
    {"px", "momentum", "%.6e", [](const Energies& e) { return e.momentum[0]; }},
    {"py", "momentum", "%.6e", [](const Energies& e) { return e.momentum[1]; }},
    {"pz", "momentum", "%.6e", [](const Energies& e) { return e.momentum[2]; }},
    {"Lx", "angular_momentum", "%.6e", [](const Energies& e) { return e.angular_momentum[0]; }},
    {"Ly", "angular_momentum", "%.6e", [](const Energies& e) { return e.angular_momentum[1]; }},
    {"Lz", "angular_momentum", "%.6e", [](const Energies& e) { return e.angular_momentum[2]; }},
    {"radiated", "energy", "%.12e", [](const Energies& e) { return e.radiated; }},
    {"total+radiated", "energy", "%.12e", [](const Energies& e) { return e.total_with_radiated(); }},
    {"decoupling_unbalanced", "energy", "%.6e", [](const Energies& e) { return e.decoupling_unbalanced; }},
    {"density_renewal", "energy", "%.6e", [](const Energies& e) { return e.density_renewal; }},
    {"injected", "energy", "%.12e", [](const Energies& e) { return e.injected; }},
    {"total+radiated-injected", "energy", "%.12e", [](const Energies& e) { return e.conserved(); }},
    {"mass_exchange", "energy", "%.6e", [](const Energies& e) { return e.mass_exchange; }},
};
// Index (in the store) and value of the first particle whose value in
// column `f` a snapshot cannot hold: not finite, or beyond float32's range
// where the dataset is float32 (it would be written as inf).
std::optional<std::pair<std::size_t, double>> first_unwritable(const ParticleStore& s, const OutputField& f) {
  if (!s.has(f.column_name())) return std::nullopt;
  const double limit = f.disk == DiskType::F32 ? double(std::numeric_limits<float>::max()) : 1e308;
  auto bad = [&](double x) { return !std::isfinite(x) || std::abs(x) > limit; };
  const std::size_t first = f.family == Family::All ? 0 : f.family == Family::Gas ? 0 : s.star_begin();
  if (f.mem == MemType::Vec3) {
    const auto& c = s.get<Vec3>(f.column_name());
    for (std::size_t j = 0; j < c.size(); ++j)
      for (int k = 0; k < 3; ++k)
        if (bad(c[j][k])) return std::make_pair(first + j, c[j][k]);
  } else if (f.mem == MemType::Double) {
    const auto& c = s.get<double>(f.column_name());
    for (std::size_t j = 0; j < c.size(); ++j)
      if (bad(c[j])) return std::make_pair(first + j, c[j]);
  } else if (f.mem == MemType::Float) {
    const auto& c = s.get<float>(f.column_name());
    for (std::size_t j = 0; j < c.size(); ++j)
      if (bad(c[j])) return std::make_pair(first + j, double(c[j]));
  }
  return std::nullopt;
}

}  // namespace

// A snapshot must hold what the run computed: a value that is not finite
// (or overflows float32) stops the run here, naming the particle, instead
// of reaching the file as inf or NaN.
void Simulation::check_snapshot_values(const std::vector<OutputField>& module_fields, const std::string& file) {
  for (const std::vector<OutputField>* table : {&io::output_fields(), &module_fields})
    for (const OutputField& f : *table) {
      const auto bad = first_unwritable(store_, f);
      if (!bad) continue;
      const std::size_t i = bad->first;
      const Vec3& x = store_.pos()[i];
      fail("particle ID " + std::to_string(store_.id()[i]) + " (type " + std::to_string(store_.type()[i]) + ") at (" +
           fmt("%g", x[0]) + ", " + fmt("%g", x[1]) + ", " + fmt("%g", x[2]) + "): " + f.name + " = " +
           fmt("%g", bad->second) + " at t = " + fmt("%g", time()) + " cannot be written to " + file +
           (std::isfinite(bad->second) ? " (beyond float32)" : " (not finite)"));
    }
}

std::string Simulation::energy_header() const {
  std::string names = "# time", units = "# units: time=code_time";
  for (const EnergyColumn& c : kEnergyColumns) {
    names += std::string(" ") + c.name;
    units += std::string(" ") + c.name + "=" + c.unit;
  }
  for (const auto& m : modules_)
    for (const LogColumn& c : m->energy_columns()) {
      names += " " + c.name;
      units += " " + c.name + "=" + c.unit;
    }
  return names + "\n" + units +
         " (code units: energy = UnitMass UnitVelocity^2, momentum = UnitMass UnitVelocity, "
         "angular_momentum = UnitMass UnitLength UnitVelocity)";
}

double Simulation::compute_potentials() {
  const auto timer = timed(Area::gravity);
  std::vector<std::size_t> all(store_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  if (distributed_) assemble_replica();
  build_gravity_tree();
  ParticleStore& s = ws();
  const std::vector<std::size_t> targets = distributed_ ? replica_.to_world(all) : all;
  std::vector<Vec3> scratch(s.size());
  auto& phi = s.get<double>("Potential");
  gravity::GravityOutput out;
  out.acc = scratch;
  out.potential = phi;
  gravity::tree_gravity(tree_, s.pos(), ws_hsoft(), targets, s.get<double>("GravAccelerationOld"), grav_, out);
  double e = 0;
  for (std::size_t i : targets) e += 0.5 * s.mass()[i] * phi[i];
  if (distributed_) replica_.pull(world_, all, store_);
  return e;
}

Energies Simulation::energies() {
  Energies e;
  const auto& v = store_.vel();
  const auto& x = store_.pos();
  const auto& m = store_.mass();
  for (std::size_t i = 0; i < store_.size(); ++i) {
    e.kinetic += 0.5 * m[i] * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    for (int k = 0; k < 3; ++k) e.momentum[k] += m[i] * v[i][k];
    e.angular_momentum[0] += m[i] * (x[i][1] * v[i][2] - x[i][2] * v[i][1]);
    e.angular_momentum[1] += m[i] * (x[i][2] * v[i][0] - x[i][0] * v[i][2]);
    e.angular_momentum[2] += m[i] * (x[i][0] * v[i][1] - x[i][1] * v[i][0]);
  }
  if (hydro_on_) {
    const auto& a = store_.get<double>(sph::field::entropy);
    const auto& rho = store_.get<double>(sph::field::density);
    for (std::size_t i = 0; i < store_.n_gas(); ++i)
      e.thermal += m[i] * sph::u_from_entropy(a[i], rho[i], sph_.gamma);
  }
  if (gravity_on_) e.potential = compute_potentials();
  e.radiated = radiated_;
  e.decoupling_unbalanced = decoupling_unbalanced_;
  e.density_renewal = density_renewal_;
  e.injected = feedback_ ? feedback_->injected() : 0.0;
  e.mass_exchange = mass_exchange_energy_;
  for (double* q : {&e.kinetic, &e.thermal, &e.potential, &e.radiated, &e.decoupling_unbalanced, &e.density_renewal,
                    &e.injected, &e.mass_exchange})
    *q = comm_.sum(*q);
  for (const auto& module : modules_)
    for (const LogColumn& c : module->energy_columns()) e.module_columns.push_back(comm_.sum(c.value()));
  for (int k = 0; k < 3; ++k) {
    e.momentum[k] = comm_.sum(e.momentum[k]);
    e.angular_momentum[k] = comm_.sum(e.angular_momentum[k]);
  }
  return e;
}

void Simulation::write_energy_line() {
  const Energies e = energies();
  std::string line = fmt("%.10g", time());
  for (const EnergyColumn& c : kEnergyColumns) line += " " + fmt(c.format, c.value(e));
  for (double v : e.module_columns) line += " " + fmt("%.12e", v);
  energy_log_.line(line);
}

void Simulation::write_step_logs() {
  for (StepLog& l : step_logs_) {
    std::string line = fmt("%.10g", time());
    for (const LogColumn& c : l.columns) line += " " + fmt("%.15e", comm_.sum(c.value()));
    l.log.line(line);
  }
}

void Simulation::write_snapshot(const std::string& label) {
  const auto timer = timed(Area::io);
  if (hydro_on_) {
    const sph::GasState g = sph::bind_gas(store_);
    for (std::size_t i = 0; i < g.n; ++i) g.u[i] = sph::u_from_entropy(g.entropy[i], g.rho[i], sph_.gamma);
  }
  for (const auto& m : modules_) m->prepare_output(store_);
  const std::string base = params_.get_string("SnapshotFileBase");
  char name[512];
  std::snprintf(name, sizeof name, "%s_%03d.hdf5", base.c_str(), snapshot_number_);
  const bool pieces = files_per_snapshot_ > 1 && label != "crash";
  // A piece holds the particles of whole ranks: rank r writes into file
  // r k / P, and the lowest rank of each file's group writes it.
  const int piece = comm_.rank() * files_per_snapshot_ / comm_.size();
  if (pieces) {
    std::snprintf(name, sizeof name, "snapdir_%03d/%s_%03d.%d.hdf5", snapshot_number_, base.c_str(),
                  snapshot_number_, piece);
  }
  const std::filesystem::path path = label == "crash" ? out_dir_ / crash_name() : out_dir_ / name;
  io::SnapshotInfo info;
  info.time = time();
  info.box_size = box_size_;
  info.units = units_;
  info.params = &params_;
  info.config["GRAVITY"] = gravity_on_ ? (grav_.quadrupole ? "tree-quadrupole" : "tree-monopole") : "off";
  info.config["HYDRO"] = hydro_on_ ? "entropy-sph" : "off";
  info.config["MULTIPHASE"] = decoupling_.on ? "entropy-decoupling" : "off";
  // Every module kind's entry ("off" unless its module is on), and those the
  // format lists whose modules are not written yet.
  for (const char* key : {"STARFORMATION", "FEEDBACK", "CHEMISTRY"}) info.config[key] = "off";
  for (const std::string& kind : module_kinds_) {
    std::string key = kind;
    for (char& ch : key) ch = char(std::toupper(static_cast<unsigned char>(ch)));
    info.config[key] = "off";
  }
  for (const auto& m : modules_) {
    const auto [key, value] = m->config();
    info.config[key] = value;
    for (OutputField& f : m->output_fields()) info.module_fields.push_back(std::move(f));
  }
  info.flag_cooling = cooling_ ? 1 : 0;
  if (label != "crash") {
    check_snapshot_values(info.module_fields, path.string());
    last_snapshot_time_ = time();
  }
  if (pieces) {
    std::vector<std::uint64_t> total(kNumTypes);
    for (int t = 0; t < kNumTypes; ++t) total[std::size_t(t)] = store_.count(t);
    comm_.sum_in_place(total);
    info.num_files = files_per_snapshot_;
    info.total.emplace();
    std::copy(total.begin(), total.end(), info.total->begin());
    MPI_Comm group_raw;
    MPI_Comm_split(comm_.raw(), piece, comm_.rank(), &group_raw);
    const Comm group(group_raw);
    if (group.size() == 1) {
      io::write_snapshot(path, store_, info);
    } else {
      ParticleStore mine;
      domain::collect_particles(store_, mine, group, false);
      if (group.root()) io::write_snapshot(path, mine, info);
    }
    MPI_Comm_free(&group_raw);
    comm_.barrier();  // every piece is in place before anyone reports the snapshot
  } else if (!distributed_) {
    if (comm_.root()) io::write_snapshot(path, store_, info);
  } else if (label == "crash") {
    // Only the failing rank gets here: no collective, its own particles only.
    io::write_snapshot(path, store_, info);
  } else {
    ParticleStore all;
    domain::collect_particles(store_, all, comm_, false);
    if (comm_.root()) io::write_snapshot(path, all, info);
  }
  if (label != "crash") {
    ++snapshot_number_;
    std::string what = path.string();
    if (pieces) {
      std::snprintf(name, sizeof name, "%s_%03d.*.hdf5", base.c_str(), snapshot_number_ - 1);
      what = (path.parent_path() / name).string() + " (" + std::to_string(files_per_snapshot_) + " files)";
    }
    log::info("snapshot " + what + " at t = " + fmt("%.6g", time()));
  }
}

bool Simulation::progress_due() const {
  if (progress_every_ > 0) return steps_ % std::uint64_t(progress_every_) == 0;
  // The progress line holds collectives: rank 0's clock decides for every
  // rank (each rank's own clock let them disagree and deadlock under load).
  return comm_.any(comm_.root() && wall_seconds() - last_progress_wall_ >= progress_interval_);
}

void Simulation::write_progress_line() {
  double dt_min = 1e300;
  for (std::size_t i : active_) dt_min = std::min(dt_min, dt_of(i));
  dt_min = comm_.min(dt_min);
  const double wall = wall_seconds() - wall_start_;  // this process's
  // ETA from the rate since the previous progress line (the rate of a
  // collapse falls by orders of magnitude), or since this process started.
  const double t1 = sync_times_.back(), now = wall_seconds();
  const bool recent = last_progress_wall_ > wall_start_ && time() > last_progress_time_;
  const double dt_code = recent ? time() - last_progress_time_ : time() - progress_time0_;
  const double dt_wall = recent ? now - last_progress_wall_ : wall;
  const double eta = dt_code > 0 ? (t1 - time()) * dt_wall / dt_code : 0;
  last_progress_wall_ = now;
  last_progress_time_ = time();
  char buf[256];
  std::snprintf(buf, sizeof buf, "step %" PRIu64 "  t = %.6g / %.6g  active %" PRIu64 "  dt = %.3g  wall %.1f s  ETA %.0f s  ",
                steps_, time(), t1, comm_.sum(std::uint64_t(active_.size())), dt_min, run_wall(), eta);
  std::string line = buf + global_bin_summary();
  // Where a run crawls, say who holds it back (one rank: the particle is here).
  const SmallestStep& sm = smallest_step_;
  if (!distributed_ && std::isfinite(sm.dt) && sm.dt < 1e-3 * dt_max_) {
    char more[256];
    std::snprintf(more, sizeof more, "  smallest step %.3g: ID %llu (%s", sm.dt, static_cast<unsigned long long>(sm.id),
                  sm.why);
    line += more;
    if (sm.gas) {
      std::snprintf(more, sizeof more, ": h %.3g, c %.3g, v_sig %.3g, rho %.3g", sm.h, sm.c, sm.vsig, sm.rho);
      line += more;
    }
    std::snprintf(more, sizeof more, ", |a| %.3g)", sm.acc);
    line += more;
  }
  log::info(line);
}

void Simulation::write_timings_line() {
  std::string line = std::to_string(steps_) + " " + fmt("%.8g", time());
  for (double s : timers_.step()) line += " " + fmt("%.4e", s);
  timings_log_.line(line);
  timers_.end_step();
}

void Simulation::write_timings_totals() {
  std::string tot = "# cumulative:";
  for (std::size_t k = 0; k < timers_.names().size(); ++k)
    tot += " " + timers_.names()[k] + "=" + fmt("%.3f", timers_.total()[k]);
  // (counted since the start of the run, resumes included: they are checkpointed)
  tot += " steps=" + std::to_string(steps_) + " updates=" + std::to_string(comm_.sum(updates_)) +
         " gas_updates=" + std::to_string(comm_.sum(gas_updates_));
  timings_log_.line(tot);
}

std::string Simulation::crash_name() const {
  return "crash_step" + std::to_string(steps_) + (distributed_ ? "_rank" + std::to_string(comm_.rank()) : "") + ".hdf5";
}

void Simulation::fail(const std::string& message) {
  std::string where;
  try {
    write_snapshot("crash");
    where = "; diagnostic snapshot " + (out_dir_ / crash_name()).string();
  } catch (const Error& e) {
    where = "; the diagnostic snapshot could not be written: " + std::string(e.what());
  }
  throw Error(message + where);
}

}  // namespace mpsph::sim
