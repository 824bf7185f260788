#pragma once
// A simulation owns the particles, the tree, the communicator's view and the
// enabled modules; step() is the whole algorithm, top to bottom
// (src/sim/step.cpp).

#include <cstdint>
#include <memory>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/comm.hpp"
#include "mpsph/core/module.hpp"
#include "mpsph/core/params.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/core/timers.hpp"
#include "mpsph/core/units.hpp"
#include "mpsph/domain/decomposition.hpp"
#include "mpsph/domain/replica.hpp"
#include "mpsph/chemistry/module.hpp"
#include "mpsph/cooling/module.hpp"
#include "mpsph/feedback/module.hpp"
#include "mpsph/starform/module.hpp"
#include "mpsph/gravity/gravity.hpp"
#include "mpsph/sim/modules.hpp"
#include "mpsph/sph/density.hpp"
#include "mpsph/sim/output_dir.hpp"
#include "mpsph/sim/outputs.hpp"
#include "mpsph/sph/decoupling.hpp"
#include "mpsph/sph/params.hpp"
#include "mpsph/sph/thermo.hpp"
#include "mpsph/sph/timestep.hpp"
#include "mpsph/time/timeline.hpp"
#include "mpsph/tree/tree.hpp"

namespace mpsph::sim {

struct Energies {
  double kinetic = 0, thermal = 0, potential = 0;
  double radiated = 0;  // cumulative energy lost to radiative cooling
  // Cumulative thermal energy that one-sided decoupling put into densities
  // without matching work (sph::ForceReport::unbalanced_energy); 0 without
  // decoupling. total() - decoupling_unbalanced + radiated is what a
  // decoupled run conserves up to integration errors.
  double decoupling_unbalanced = 0;
  // Cumulative change of the active gas's thermal energy when its densities
  // are recomputed, against the values the drift predicted: the integration
  // error of standard SPH, plus, with decoupling, the jumps when a neighbour
  // leaves or joins a density sum.
  double density_renewal = 0;

  // Cumulative thermal energy put into the gas by supernova feedback (hot
  // deposits, promotions, noise resets); 0 without feedback.
  double injected = 0;
  // Cumulative change of kinetic + thermal energy by the mass that moves
  // between gas and stars: gas turned into stars takes its thermal energy
  // along (stars have none); the ejecta join their receivers at the
  // receiver's specific energy (physics.md §7) and the merged momenta lose
  // kinetic energy. The potential energy of mass moved from a star to its
  // neighbours is not counted.
  double mass_exchange = 0;

  Vec3 momentum{};
  Vec3 angular_momentum{};
  std::vector<double> module_columns;  // the modules' energy.txt columns, in their order
  double total() const { return kinetic + thermal + potential; }
  // What an isolated run conserves: total plus what was radiated away.
  double total_with_radiated() const { return total() + radiated; }
  // ... and with feedback, minus what the supernovae put in.
  double conserved() const { return total() + radiated - injected; }
};

// Gas neighbours of a point with kernel weights (supernovae.cpp; indices of
// the store the force loops see).
struct KernelSet {
  std::vector<std::pair<std::size_t, double>> members;  // (gas index, weight); the weights sum to 1
  double h = 0.0;
};
struct PhaseSets {
  KernelSet cold, hot;
};

// Areas of timings.txt, in column order: the one place their names are
// written. Modules add one area each, named after the module.
enum class Area { tree, gravity, sph_density, sph_force, kick, drift, timesteps, io, domain, communication, imbalance };
inline constexpr const char* kAreaNames[] = {"tree", "gravity", "sph_density", "sph_force", "kick", "drift",
                                             "timesteps", "io", "domain", "communication", "imbalance"};

// How a run may treat what it finds (the command line's switches).
struct RunOptions {
  // Replace the outputs of an earlier run in OutputDir (mpsph run --overwrite).
  bool overwrite = false;
  // Continue from the newest checkpoint in OutputDir/restart/ instead of
  // starting at TimeBegin (mpsph run --restart): the folder holds this run's
  // outputs, which it goes on writing.
  bool resume = false;
};

class Simulation final : private RunAccess {
 public:
  // Reads the ICs and sets up every module the parameters enable; throws
  // mpsph::Error for inconsistent input before any work is done, including
  // everything the start would find wrong (OutputDir, geometry), so that a
  // Simulation that was constructed starts. `modules` must be the catalogue
  // the parameters were parsed with.
  Simulation(const ParameterSet& params, const Comm& comm, const ModuleCatalog& modules = standard_modules(),
             const RunOptions& options = {});

  // Runs to TimeMax (or MaxSteps), writing snapshots and logs.
  void run();
  // Advances to the next time at which some particle is active; false once
  // TimeMax has been reached. The first call also does the start-up forces.
  bool step();

  double time() const override;
  std::uint64_t steps() const { return steps_; }
  std::uint64_t woken() const { return n_woken_; }  // wake-ups so far (this rank)
  bool finished() const { return finished_; }
  std::string summary() const;  // collective on several ranks
  // What the set-up found legal but probably not meant (mpsph check prints them, a run logs them).
  const std::vector<std::string>& warnings() const { return warnings_; }
  ParticleStore& particles() { return store_; }
  const ParticleStore& particles() const { return store_; }
  const Units& units() const { return units_; }
  const std::filesystem::path& output_dir() const { return out_dir_; }
  // Global energies at the current time; only meaningful when all particles
  // are synchronised (at segment ends: after each snapshot/statistics time).
  Energies energies();
  // Every particle's Potential at the current positions (for snapshots and
  // energy.txt); returns this rank's share of the potential energy.
  double compute_potentials();
  bool synchronised() const { return ti_now_ == 0 || ti_now_ == time::kSpan; }
  // Writes a checkpoint of the state between two steps (docs/restarts.md).
  void write_checkpoint(const std::string& why);
  static const std::vector<std::string>& resumable_parameters();
  // The enabled modules, in catalogue order.
  const std::vector<std::unique_ptr<Module>>& modules() const { return modules_; }

 private:
  // RunAccess: what modules may do to the run (core/module.hpp; wake_and_heat.cpp).
  std::span<const std::size_t> active_gas() const override { return active_gas_; }
  void add_thermal_energy(std::size_t i, double dU) override;
  void wake(std::size_t j, double max_step) override;
  void book_radiated(double energy) override { radiated_ += energy; }
  // Wakes particle j into bin new_bin (physics.md §3.5); true when its
  // shortened step ends now, so that it needs forces at this time.
  bool wake_into_bin(std::size_t j, int new_bin);
  // Forces, closing kick, cooling and new steps for particles woken into a
  // step that ends now (wake_into_bin returned true), then they join the
  // active set for the opening kick.
  void close_woken_steps();
  void set_active(std::vector<std::size_t> active);
  // Softenings, index lists and column handles after particles were added,
  // removed or re-ordered: the one place that follows the store.
  void on_store_changed();
  // set-up (setup.cpp)
  void read_parameters();
  void read_initial_conditions();
  void add_fields();
  void create_modules(const ModuleCatalog& catalog);
  void check_geometry() const;
  // Particles of each type on all ranks together (collective on several ranks).
  std::array<std::uint64_t, kNumTypes> global_counts() const;
  void check_unique_ids() const;  // collective
  RunFiles run_files() const;  // what the run writes into OutputDir
  // the step's pieces (step.cpp)
  void start_up();
  void collect_step_logs();
  void close_active_steps();
  void drift_to(time::Tick ti);
  void decompose_if_needed();
  // may_exchange: on several ranks a full build may first move particles between ranks.
  void build_tree(bool store_permuted = false, bool may_exchange = true);
  void build_gravity_tree(bool refit = false);
  void reorder_along_curve();
  void find_active();
  void compute_density();
  sph::DensityReport density_loop(std::span<const std::size_t> w);
  void compute_gravity(gravity::Opening opening);
  void compute_hydro_forces();
  double active_gas_thermal_energy();  // this rank's active gas, from A and rho as they stand
  void collect_forces();
  void kick_half(bool opening);
  void new_timesteps();
  // The active particle with the smallest new step (before the limiter), for the progress line.
  struct SmallestStep {
    double dt = std::numeric_limits<double>::infinity();
    std::uint64_t id = 0;
    const char* why = "";
    double acc = 0;
    bool gas = false;
    double h = 0, c = 0, vsig = 0, rho = 0;
  };
  SmallestStep smallest_step_;
  static constexpr const char* kDensityFallback = "DensityFallback";
  void cool_gas();  // the cooling module, if on, over every closed step
  // stars_and_metals.cpp: the star-formation module's spawns applied to the
  // store; the chemistry module's events scattered onto gas neighbours.
  void form_stars();
  // supernovae.cpp: the chemistry module's events (and, with feedback, the
  // energy split, reservoirs, promotions) scattered onto gas neighbours.
  void supernovae();
  KernelSet nearest_gas(const Vec3& pos, std::size_t want) const;
  PhaseSets phase_neighbours(const Vec3& pos, std::uint64_t exclude_id, double r_cap, bool want_hot) const;
  // (local receivers appended to `receivers` if given)
  void deposit_metals(const KernelSet& k, const chemistry::Event& e, double fraction,
                      std::vector<std::size_t>* receivers = nullptr);
  void promote_and_reset(std::span<const std::size_t> candidates);
  void renew_density(std::span<const std::size_t> local);
  // target: specific energies to hold (default: each particle's current u)
  void renew_density_keeping_energy(std::span<const std::size_t> local, std::vector<double> target = {});
  // After a density computation of `w` (ws() indices): particles whose
  // density switched between the decoupled sum and the count-everyone
  // fallback, or jumped by more than kDensityJump from rho_before, get the
  // entropy that holds u_before (when given).
  void hold_density_jumps(const sph::DensityReport& rep, std::span<const std::size_t> w,
                          std::span<const double> u_before, std::span<const double> rho_before);
  static constexpr double kDensityJump = 10.0;
  void hold_thermal_energy(ParticleStore& s, std::size_t i, double a_new);
  void wake_heated(std::size_t i);
  // Local index of world (replica) index w if this rank owns it; w itself on one rank.
  std::optional<std::size_t> owned(std::size_t w) const;
  void apply_timestep_limiter();
  sph::StepLengths gas_steps(const ParticleStore& s, bool started);
  void end_segment();
  // checkpoint.cpp: checkpoint and stop after a step when due
  void run_control(double step_wall);
  // (constructor, RunOptions::resume) Replaces the state by the newest
  // complete checkpoint's. Throws mpsph::Error naming the file and what
  // disagrees: no checkpoint, another rank count, another build, changed
  // parameters other than resumable_parameters(), a truncated or corrupted file.
  void resume();
  void check_resumed_parameters(const ArchiveReader& a) const;
  std::filesystem::path checkpoint_dir() const;
  std::filesystem::path checkpoint_file(std::uint64_t generation, int rank) const;
  std::string latest_name() const;
  std::vector<std::pair<std::string, LogFile*>> logs();  // every log of the run, by file name
  // The state between steps outside the store, trees and modules, listed
  // once for saving and loading.
  template <class Self, class F>
  static void each_state(Self& s, F&& f) {
    f("active_since_build", s.active_since_build_);
    f("trees_built", s.trees_built_);
    f("radiated", s.radiated_);
    f("decoupling_unbalanced", s.decoupling_unbalanced_);
    f("density_renewal", s.density_renewal_);
    f("mass_exchange", s.mass_exchange_energy_);
    f("held_density_jumps", s.held_density_jumps_);
    f("held_density_jump_energy", s.held_density_jump_energy_);
    f("moved", s.moved_);
    f("imbalance", s.imbalance_);
    f("redecomposed", s.redecomposed_);
    f("segment", s.segment_);
    f("ti_now", s.ti_now_);
    f("steps", s.steps_);
    f("woken", s.n_woken_);
    f("updates", s.updates_);
    f("gas_updates", s.gas_updates_);
    f("snapshot_number", s.snapshot_number_);
    f("thermo_epoch", s.thermo_epoch_);
  }
  void write_stop_snapshot();  // MaxSteps: a snapshot of the time reached
  void check_finite();
  // Every value a snapshot would write is finite and fits its disk type;
  // otherwise the run fails naming the particle, before writing.
  void check_snapshot_values(const std::vector<OutputField>& module_fields, const std::string& file);
  // outputs (output_step.cpp)
  void write_snapshot(const std::string& name);
  void write_energy_line();
  void write_progress_line();
  void write_timings_line();
  void write_timings_totals();  // the last line of timings.txt
  void write_domain_line();
  void write_step_logs();  // sfr.txt, feedback.txt, ...
  std::string energy_header() const;
  std::string global_bin_summary() const;
  // Wall time of one area of the step for the scope of the returned object.
  ScopedTimer timed(Area a) { return ScopedTimer(timers_, int(a)); }
  int area_of(const Module* m) const {
    for (std::size_t k = 0; k < modules_.size(); ++k)
      if (modules_[k].get() == m) return module_area_[k];
    return -1;
  }
  [[noreturn]] void fail(const std::string& message);
  std::string crash_name() const;

  // (multi-rank, domain.cpp)
  void distribute_initial_particles();
  void share_active_gas();
  void assemble_replica();
  void share_new_steps();
  void merge_wake_lists(sph::LimiterResult& lim);
  void reorder_local_along_curve();
  time::Tick next_sync_tick() const;
  // The store and index lists the force loops work on: the local store on
  // one rank, the replica of all ranks' particles on several (docs/mpi.md).
  ParticleStore& ws() { return distributed_ ? world_ : store_; }
  const std::vector<std::size_t>& ws_active() const { return distributed_ ? w_active_ : active_; }
  const std::vector<std::size_t>& ws_active_gas() const { return distributed_ ? w_active_gas_ : active_gas_; }
  const std::vector<double>& ws_hsoft() const { return distributed_ ? w_hsoft_ : hsoft_; }
  // The gas's pressure, sound speed, u and Balsara factor, computed when the
  // loops first read them after a drift (sph::ThermoOnRead), on one rank; on
  // several (null) the drift computes every local particle's, which the
  // replica gathers. Kept between calls (binding the columns costs more than
  // a cooled particle's update).
  const sph::ThermoOnRead* thermo_on_read();
  void new_thermo_epoch();
  void choose_thermo_mode();
  static constexpr std::size_t kThermoOnReadShare = 8;

  double dt_of(std::size_t i) const { return seg_.interval(0, time::bin_ticks((*bin_)[i])); }
  double step_begin_time(std::size_t i) const { return seg_.time((*ti_begin_)[i]); }
  double step_mid_time(std::size_t i) const { return step_begin_time(i) + 0.5 * dt_of(i); }

  const ParameterSet& params_;
  Comm comm_;
  Units units_;
  ParticleStore store_;
  tree::Tree tree_;      // all particles, for gravity
  tree::Tree gas_tree_;  // gas only, for the SPH neighbour searches
  double tree_update_frequency_ = 0.1;   // TreeDomainUpdateFrequency
  std::uint64_t active_since_build_ = 0; // active particles summed over the steps since the last build
  bool trees_built_ = false;
  Timers timers_;
  std::filesystem::path out_dir_;
  RunOptions options_;

  // enabled modules: the Simulation's own parts, and the contract's modules
  // (in catalogue order; typed pointers to those the step calls by name)
  bool gravity_on_ = true;
  bool hydro_on_ = false;
  double box_size_ = 0.0;
  gravity::GravityParams grav_;
  sph::Params sph_;
  sph::DecouplingParams decoupling_;  // multiphase decoupling (off: standard SPH)
  std::vector<std::string> module_kinds_;     // every kind of the catalogue, on or off
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<int> module_area_;              // timings.txt area of each module
  cooling::CoolingModule* cooling_ = nullptr;  // null: cooling off
  starform::StarFormationModule* starform_ = nullptr;
  chemistry::ChemistryModule* chemistry_ = nullptr;
  feedback::FeedbackModule* feedback_ = nullptr;
  std::vector<feedback::Handover> handovers_;  // reservoirs passed on by this step's star formation
  std::size_t born_first_ = 0;  // stars from here to the end of the store were born this step
  double radiated_ = 0.0;  // cumulative, this rank
  double decoupling_unbalanced_ = 0.0;  // cumulative, this rank (Energies::decoupling_unbalanced)
  double density_renewal_ = 0.0;        // cumulative, this rank (Energies::density_renewal)
  double mass_exchange_energy_ = 0.0;   // cumulative, this rank (Energies::mass_exchange)
  std::uint64_t held_density_jumps_ = 0;  // hold_density_jumps, this rank
  double held_density_jump_energy_ = 0.0;  // ... the thermal energy they would have changed
  std::array<double, kNumTypes> eps_type_{};  // Plummer-equivalent softening per type
  std::vector<double> eps_;    // ... per particle (on_store_changed)
  std::vector<double> hsoft_;  // spline support per particle (gravity::spline_support)

  // multi-rank state (unused on one rank)
  bool distributed_ = false;
  ParticleStore world_;                 // replica of every rank's particles for the force loops
  domain::Replica replica_;
  domain::Decomposition decomp_;
  double imbalance_tolerance_ = 0.1;
  std::vector<std::size_t> w_active_, w_active_gas_;
  std::vector<double> w_hsoft_;
  std::vector<std::uint32_t>* cost_ = nullptr;  // gravity walk interactions, last force computation
  std::uint64_t moved_ = 0;
  double imbalance_ = 1.0;
  bool redecomposed_ = false;
  LogFile domain_log_;

  // time integration
  std::vector<double> sync_times_;  // segment boundaries: snapshots and statistics times
  std::vector<char> is_snapshot_time_;
  std::size_t segment_ = 0;         // index of the segment's end in sync_times_
  time::Segment seg_;
  time::Tick ti_now_ = 0;
  std::vector<std::uint8_t>* bin_ = nullptr;     // columns owned by the store
  std::vector<std::int64_t>* ti_begin_ = nullptr;
  // Handles of the store's columns the step's loops use, resolved once
  // (columns never move in memory; on_store_changed re-resolves anyway).
  struct Columns {
    std::vector<Vec3>* acc = nullptr;           // total acceleration
    std::vector<double>* entropy = nullptr;     // A at the current time
    std::vector<double>* entropy_mid = nullptr; // A at the midpoint of the step (what the kicks advance)
    std::vector<double>* entropy_rate = nullptr;
    std::vector<double>* density = nullptr;
    std::vector<double>* hsml = nullptr;
    std::vector<Vec3>* vpred = nullptr;         // predicted velocity of gas
  } col_;
  std::vector<std::size_t> active_, active_gas_;
  std::vector<std::size_t> woken_now_;  // woken this step into a step that ends now (close_woken_steps)
  std::vector<int> woken_cap_;          // ... and the bin the limiter allows them
  std::vector<std::size_t> all_gas_;  // 0 .. n_gas-1 (multi-rank: the drift's pressure prediction)
  std::uint32_t thermo_epoch_ = 1;    // advanced by each drift (thermo_on_read)
  std::optional<sph::ThermoOnRead> thermo_on_read_;  // (reset by on_store_changed)
  bool thermo_mode_due_ = false;     // a new epoch began: find_active chooses how it computes
  bool thermo_on_read_now_ = false;  // this epoch's values are computed on first read
  sph::StepLengths::BinTable bin_steps_{};  // step length of each time bin (the limiters' StepLengths)
  sph::LimiterScratch limiter_scratch_;
  sph::PairLists force_pairs_;  // the force loop's pairs, for the limiter (sph/pair_lists.hpp)
  double eta_ = 0.025, dt_max_ = 0.01, dt_min_ = 0.0;
  bool limiter_on_ = true;
  std::uint64_t steps_ = 0, max_steps_ = 0;
  std::uint64_t n_woken_ = 0;
  // Particles active at the steps so far (this rank; woken particles' extra
  // force passes not counted): the cost unit of docs/performance.md.
  std::uint64_t updates_ = 0, gas_updates_ = 0;
  bool started_ = false, finished_ = false;
  int snapshot_number_ = 0;
  int files_per_snapshot_ = 1;  // NumFilesPerSnapshot
  double last_snapshot_time_ = -std::numeric_limits<double>::infinity();
  double wall_start_ = 0.0;       // when this process started stepping (or resumed)
  double wall_before_resume_ = 0.0;  // wall seconds of the run up to the checkpoint it resumed from
  // The run's wall time so far, earlier processes of a resumed run included
  // (the cost line of docs/validation.md's suite table).
  double run_wall() const { return wall_before_resume_ + wall_seconds() - wall_start_; }
  double progress_time0_ = 0.0;  // code time at wall_start_ (the ETA's origin)
  long progress_every_ = 0;        // ProgressEvery (0: by wall time)
  double progress_interval_ = 10;  // ProgressInterval (s)
  std::vector<std::string> warnings_;
  double last_progress_wall_ = 0, last_progress_time_ = 0;  // the previous progress line (the ETA's recent rate)
  bool progress_due() const;
  // run control (checkpoint.cpp)
  double checkpoint_every_ = 0.0, time_limit_ = 0.0;  // CpuTimeBetRestartFile, TimeLimitCPU (s)
  bool resubmit_ = false;
  double job_start_wall_ = 0.0, last_checkpoint_wall_ = 0.0;
  double longest_step_wall_ = 0.0, checkpoint_seconds_ = 0.0;
  std::uint64_t checkpoint_generation_ = 0;

  LogFile energy_log_, timings_log_, info_log_;
  struct StepLog {
    std::string file;
    LogFile log;
    std::vector<LogColumn> columns;
  };
  std::vector<StepLog> step_logs_;
};

}  // namespace mpsph::sim
