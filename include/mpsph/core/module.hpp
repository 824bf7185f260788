#pragma once
// The contract of a physics module (cooling, star formation, chemistry,
// feedback, ...). A module kind declares its parameters before any run and
// builds a module only when the parameter file switches it on, so a scene
// that does not use it costs nothing: no columns, no loops, no table reads.
//
// Everything a module adds to a run is declared by the module itself, in its
// own files: parameters, particle columns, snapshot fields, energy.txt
// columns, a timestep limit, its info.txt line and snapshot /Config entry.
// What it does at its point of the step is *not* a callback here: the
// Simulation calls each module by name, in the order of physics.md §11
// (src/sim/step.cpp), so one step still reads top to bottom.
//
// Adding a module: docs/architecture.md, "How to add a module".

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mpsph/core/comm.hpp"
#include "mpsph/core/output_field.hpp"
#include "mpsph/core/params.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/core/units.hpp"

namespace mpsph {

class ArchiveWriter;
class ArchiveReader;

// One column of energy.txt: `value` gives this rank's share (the Simulation
// sums it over ranks), usually a cumulative energy the module booked.
struct LogColumn {
  std::string name;
  std::string unit;  // "energy", "mass", "count", ... (written in the header's units line)
  std::function<double()> value;
};

// What the Simulation lets a module do to the run while it works: the one
// way to change a gas particle's thermal energy, the one way to wake a
// particle, and the run's energy ledger.
class RunAccess {
 public:
  virtual double time() const = 0;
  // This rank's gas particles whose step closes now.
  virtual std::span<const std::size_t> active_gas() const = 0;
  // Adds dU (energy, not specific) to gas particle i's thermal energy at its
  // current density, keeping the entropy, the mid-step entropy the kicks
  // advance and the predicted pressure consistent (physics.md §3.3).
  virtual void add_thermal_energy(std::size_t i, double dU) = 0;
  // Shortens particle j's current step to at most max_step (code time), as
  // the limiter does (physics.md §3.5); no-op if it is already that short.
  virtual void wake(std::size_t j, double max_step) = 0;
  // Energy that left the system as radiation (energy.txt `radiated`).
  virtual void book_radiated(double energy) = 0;

 protected:
  ~RunAccess() = default;
};

// What a module may read while it is being built.
struct ModuleSetup {
  const ParameterSet& params;
  ParticleStore& particles;  // the ICs as read, before the first force computation
  const Units& units;
  const Comm& comm;
};

class Module {
 public:
  virtual ~Module() = default;
  // Short lower-case name: its timings.txt area and its log messages.
  virtual std::string name() const = 0;
  // The snapshot /Config attribute this module sets, e.g. {"COOLING", "sutherland-dopita-1993"}.
  virtual std::pair<std::string, std::string> config() const = 0;
  // One line for info.txt and the start-up log.
  virtual std::string summary() const = 0;

  // Snapshot datasets of the columns this module added.
  virtual std::vector<OutputField> output_fields() const { return {}; }
  // Fills output-only columns just before a snapshot is written.
  virtual void prepare_output(ParticleStore&) {}
  // Largest step particle i (any type) may take now; +inf: no limit.
  virtual double timestep_limit(const ParticleStore&, std::size_t) const {
    return std::numeric_limits<double>::infinity();
  }
  // energy.txt columns this module adds after the Simulation's own.
  virtual std::vector<LogColumn> energy_columns() const { return {}; }
  // Columns of a per-step log (one line per step, written when any module
  // has some): this step's rates and events and the run's totals. Modules
  // naming the same file share it, in catalogue order.
  virtual std::vector<LogColumn> step_columns() const { return {}; }
  virtual std::string step_log() const { return "sfr.txt"; }
  // The particle store was resized or re-ordered: re-resolve column handles.
  virtual void on_store_changed(ParticleStore&) {}
  // Once, when the run ends: counters and warnings for the log.
  virtual std::vector<std::string> final_report() const { return {}; }
  // Checkpoints: the module's running totals and clocks under `prefix` (its
  // particle columns travel with the store). A module that keeps state
  // between steps outside its columns must save all of it, so that a
  // resumed run continues bit for bit.
  virtual void save_state(ArchiveWriter&, const std::string& /*prefix*/) const {}
  virtual void load_state(const ArchiveReader&, const std::string& /*prefix*/) {}
};

// A module kind: what exists before any Simulation. `declare` adds the
// kind's keys to the parameter registry; `create` returns null when the
// parameters leave the module off.
struct ModuleKind {
  std::string name;
  void (*declare)(ParameterRegistry&);
  std::unique_ptr<Module> (*create)(const ModuleSetup&);
};

}  // namespace mpsph
