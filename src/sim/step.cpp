// One step of the simulation, top to bottom. Read step() first; every piece
// it calls is below it, in the same order.

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/sim/hydro_calls.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/first_hsml.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/time/steps.hpp"

namespace mpsph::sim {

bool Simulation::step() {
  if (finished_) return false;
  if (!started_) {
    start_up();
    return !finished_;
  }
  const double step_wall = wall_seconds();
  // 1. Time: the next tick at which some particle's step ends; drift there.
  drift_to(next_sync_tick());
  find_active();
  updates_ += active_.size();
  gas_updates_ += active_gas_.size();
  // 2. Trees at the drifted positions, rebuilt or refitted (multi-rank: a
  // rebuild first moves particles that left their rank's domain).
  build_tree();
  // 3-6. Forces for the active particles, then close their steps.
  close_active_steps();
  ++steps_;
  // 7. Stars from the gas whose steps closed, and the supernovae of new
  // stars (SNII) and of stars whose SNIa delay has passed: metals, energy,
  // reservoirs and promotions (supernovae.cpp).
  form_stars();
  supernovae();
  write_step_logs();
  // 8. Output times are segment ends, where every particle is synchronised.
  if (ti_now_ == time::kSpan) end_segment();
  if (finished_) return false;
  // 9. New steps (criteria + limiter; woken neighbours whose shortened step
  // ends now get their forces and close it too), then open the steps.
  new_timesteps();
  apply_timestep_limiter();
  close_woken_steps();
  kick_half(true);
  if (progress_due()) write_progress_line();
  write_timings_line();
  write_domain_line();
  // 10. Checkpoints: on a timer, before the job's time limit, on a stop
  // file; MaxSteps ends the run with a checkpoint and a snapshot of the
  // time reached (checkpoint.cpp).
  run_control(wall_seconds() - step_wall);
  return !finished_;
}

// Forces for the active particles (SPH density, gravity, SPH forces), then
// the closing half kick (v and A now refer to this time) and what the closed
// steps radiated.
void Simulation::close_active_steps() {
  compute_density();
  compute_gravity(grav_.opening);
  compute_hydro_forces();
  collect_forces();
  kick_half(false);
  check_finite();
  cool_gas();
}

// Start-up: forces for everyone at TimeBegin (GADGET-2: a geometric-criterion
// walk first, then the relative criterion with those accelerations), the
// first output, and the first steps.
void Simulation::start_up() {
  started_ = true;
  wall_start_ = wall_seconds();
  progress_time0_ = sync_times_.front();
  segment_ = 1;
  seg_ = {sync_times_[0], sync_times_[1]};
  ti_now_ = 0;
  if (comm_.root()) {
    // (checked in the constructor: no other run's outputs, unless --overwrite)
    const std::vector<std::string> removed = prepare_output_dir(run_files(), options_.overwrite);
    if (!removed.empty())
      log::info("output folder: removed " + std::to_string(removed.size()) + " file(s) of an earlier run or killed "
                "write (" + removed.front() + (removed.size() > 1 ? ", ..." : "") + ")");
    params_.write_used_values(out_dir_ / "parameters-usedvalues");
  }
  comm_.barrier();  // the folder exists before any rank writes into it
  info_log_ = LogFile(out_dir_ / "info.txt", "# mpsph run: " + summary(), comm_.root());
  for (const auto& m : modules_) info_log_.line("# " + m->summary());
  for (const ParamSpec& spec : params_.registry().specs()) {
    const auto it = params_.values().find(spec.name);
    if (it == params_.values().end() || (spec.default_value && *spec.default_value == it->second)) continue;
    info_log_.line("# parameter " + spec.name + " " + it->second +
                   (spec.default_value ? " (default " + *spec.default_value + ")" : " (required)"));
  }
  for (const std::string& w : warnings_) log::warn(w);
  energy_log_ = LogFile(out_dir_ / "energy.txt", energy_header(), comm_.root());
  collect_step_logs();
  for (StepLog& l : step_logs_) {
    std::string names = "# time", units = "# units: time=code_time";
    for (const LogColumn& c : l.columns) {
      names += " " + c.name;
      units += " " + c.name + "=" + c.unit;
    }
    l.log = LogFile(out_dir_ / l.file,
                    names + "\n" + units + " (one line per step; rates and events of the step, totals since the start)",
                    comm_.root());
  }
  std::string header = "# step time";
  for (const auto& n : timers_.names()) header += " " + n;
  header += " (wall seconds this step; cumulative totals in the last line of the run)";
  timings_log_ = LogFile(out_dir_ / "timings.txt", header, comm_.root());
  log::info("mpsph: " + summary());
  for (const auto& m : modules_) log::info(m->summary());
  log::info("output folder: " + out_dir_.string());
  if (distributed_) {
    domain_log_ = LogFile(out_dir_ / "domain.txt",
                          "# step time particles_moved cost_imbalance redecomposed top_leaves ranks=" +
                              std::to_string(comm_.size()), comm_.root());
    log::info("domain: " + std::to_string(comm_.size()) + " ranks, Peano-Hilbert decomposition");
    decompose_if_needed();
    write_domain_line();
  }

  for (std::size_t i = 0; i < store_.size(); ++i) {
    (*bin_)[i] = 0;
    (*ti_begin_)[i] = 0;
  }
  active_.resize(store_.size());
  for (std::size_t i = 0; i < store_.size(); ++i) active_[i] = i;
  active_gas_.resize(store_.n_gas());
  for (std::size_t i = 0; i < store_.n_gas(); ++i) active_gas_[i] = i;

  build_tree();
  if (hydro_on_) {
    ParticleStore& s = ws();
    auto& h = s.get<double>(sph::field::hsml);
    if (sph::fill_missing_smoothing_lengths(gas_tree_, std::span<double>(h).first(s.n_gas()), sph_.des_num_ngb) > 0)
      gas_tree_.update_hmax(h);
    // Entropy from the ICs' internal energy needs the density first.
    compute_density();  // (skips the pressure update: no entropy yet)
    sph::entropy_from_internal_energy(s, sph_, ws_active_gas());
    share_active_gas();
    if (decoupling_.on) {
      // The decoupled density needs the entropies, which needed a density:
      // one more pass, then the ICs' u is turned into A at that density.
      compute_density();
      sph::entropy_from_internal_energy(s, sph_, ws_active_gas());
    }
    const auto& a = s.get<double>(sph::field::entropy);
    std::copy(a.begin(), a.end(), s.get<double>(sph::field::entropy_mid).begin());
    s.get<Vec3>(sph::field::predicted_velocity) =
        std::vector<Vec3>(s.vel().begin(), s.vel().begin() + std::ptrdiff_t(s.n_gas()));
    share_active_gas();
  }
  if (gravity_on_) {
    compute_gravity(gravity::Opening::Geometric);
    if (grav_.opening == gravity::Opening::Relative) {
      // A walk's criterion takes the smallest |a_old| of its group, whichever
      // rank holds each member: every replica needs the first pass's.
      if (distributed_) {
        const auto timer = timed(Area::communication);
        replica_.share(world_, w_active_, w_active_, world_, comm_);
      }
      compute_gravity(gravity::Opening::Relative);
    }
  }
  compute_hydro_forces();
  collect_forces();
  check_finite();
  // The energy line first: it computes the potentials the snapshot writes.
  write_energy_line();
  if (is_snapshot_time_[0]) write_snapshot("start");
  new_timesteps();
  kick_half(true);
}

// Per-step logs (sfr.txt, feedback.txt): the columns of every module that names the file.
void Simulation::collect_step_logs() {
  for (const auto& m : modules_) {
    const std::vector<LogColumn> cols = m->step_columns();
    if (cols.empty()) continue;
    auto it = std::find_if(step_logs_.begin(), step_logs_.end(), [&](const StepLog& l) { return l.file == m->step_log(); });
    if (it == step_logs_.end()) it = step_logs_.insert(step_logs_.end(), StepLog{m->step_log(), {}, {}});
    it->columns.insert(it->columns.end(), cols.begin(), cols.end());
  }
}

void Simulation::drift_to(time::Tick ti) {
  const auto timer = timed(Area::drift);
  const double dt = seg_.interval(ti_now_, ti);
  const double t = seg_.time(ti);
  auto& pos = store_.pos();
  const auto& vel = store_.vel();
  for (std::size_t i = 0; i < store_.size(); ++i)
    for (int k = 0; k < 3; ++k) pos[i][k] += vel[i][k] * dt;
  if (box_size_ > 0)
    for (auto& x : pos)
      for (int k = 0; k < 3; ++k) x[k] -= box_size_ * std::floor(x[k] / box_size_);
  if (hydro_on_ && dt > 0) {
    // Gas state predicted to t for the SPH loops (physics.md §2.2, §3.3).
    const sph::GasState g = sph::bind_gas(store_);
    auto& vpred = *col_.vpred;
    const auto& acc = *col_.acc;
    const auto& a_mid = *col_.entropy_mid;
    for (std::size_t i = 0; i < g.n; ++i) {
      const double since_mid = t - step_mid_time(i);
      for (int k = 0; k < 3; ++k) vpred[i][k] = vel[i][k] + acc[i][k] * since_mid;
      g.entropy[i] = std::max(a_mid[i] + g.dadt[i] * since_mid, 0.5 * a_mid[i]);
      const double f = std::exp(g.div_v[i] * dt / 3.0);
      g.hsml[i] *= f;
      g.rho[i] /= f * f * f;
    }
    // Pressure, sound speed, u and Balsara factor at t: on one rank in a new
    // epoch, computed by find_active for all gas or on first read; on
    // several here for every local particle (all_gas_ follows the store),
    // since the replica gathers them.
    if (distributed_) sph::update_thermodynamics(store_, sph_, all_gas_);
    else new_thermo_epoch();
  }
  ti_now_ = ti;
}

void Simulation::new_thermo_epoch() {
  thermo_mode_due_ = true;
  if (++thermo_epoch_ != sph::ThermoOnRead::kComputing) return;
  // (after 2^32 - 2 drifts: stamps that old could equal the new epoch)
  if (store_.has(sph::field::thermo_epoch)) {
    auto& stamp = store_.get<std::uint32_t>(sph::field::thermo_epoch);
    std::fill(stamp.begin(), stamp.end(), 0u);
  }
  thermo_epoch_ = 1;
}

// (Only choose_thermo_mode, after a one-rank drift with hydrodynamics, sets
// thermo_on_read_now_: the start-up's own updates compute every particle's
// values, while its first density pass has no entropy yet.)
const sph::ThermoOnRead* Simulation::thermo_on_read() {
  if (!thermo_on_read_now_) return nullptr;
  if (!thermo_on_read_ || !thermo_on_read_->binds(store_)) thermo_on_read_.emplace(store_, sph_, thermo_epoch_);
  else thermo_on_read_->set_epoch(thermo_epoch_);
  return &*thermo_on_read_;
}

void Simulation::find_active() {
  time::active_set(*bin_, *ti_begin_, ti_now_, active_);
  active_gas_.clear();
  for (std::size_t i : active_)
    if (i < store_.n_gas()) active_gas_.push_back(i);
  if (thermo_mode_due_) choose_thermo_mode();
}

// A read through ThermoOnRead checks the particle's epoch on every pair
// (about 5 ns: the 9000 collapse's force loop took 0.8 s longer when every
// step read so, while the drift saved 0.37 s), and computing the values of
// every gas particle at once costs about 30 ns each: with more than one gas
// particle in kThermoOnReadShare active, this epoch's values are computed
// here for all gas, and the loops read the columns (docs/performance.md).
void Simulation::choose_thermo_mode() {
  thermo_mode_due_ = false;
  thermo_on_read_now_ = active_gas_.size() * kThermoOnReadShare < store_.n_gas();
  if (!thermo_on_read_now_) sph::update_thermodynamics(store_, sph_, all_gas_);
}

// Gravity walks one tree over all particles; the SPH searches a tree over
// the gas only, which is faster to build and to search (docs/performance.md).
// Between builds both are refitted to the drifted positions (GADGET-2's
// TreeDomainUpdateFrequency): a build once the active particles summed since
// the last one exceed that fraction of N, and always after the store was
// permuted, which invalidates the trees' order(). On several ranks the
// particles change rank only before a build (a refit needs the replica in
// the order the trees were built from), and the counts are global.
void Simulation::build_tree(bool store_permuted, bool may_exchange) {
  active_since_build_ += distributed_ ? comm_.sum(std::uint64_t(active_.size())) : active_.size();
  const std::size_t n_all = distributed_ ? comm_.sum(std::uint64_t(store_.size())) : store_.size();
  const bool full = store_permuted || !trees_built_ || tree_update_frequency_ <= 0 ||
                    double(active_since_build_) > tree_update_frequency_ * double(n_all);
  if (full) {
    active_since_build_ = 0;
    trees_built_ = true;
  }
  if (distributed_) {
    if (full && ti_now_ > 0 && may_exchange) {
      decompose_if_needed();
      find_active();
    }
    assemble_replica();
  }
  build_gravity_tree(!full);
  if (!hydro_on_) return;
  const auto timer = timed(Area::tree);
  const ParticleStore& s = ws();
  const auto gas_pos = std::span<const Vec3>(s.pos()).subspan(0, s.n_gas());
  if (!full) {
    gas_tree_.refit(gas_pos, s.get<double>(sph::field::hsml));
    return;
  }
  tree::TreeInput in;
  in.pos = gas_pos;
  in.n_gas = s.n_gas();
  in.h = s.get<double>(sph::field::hsml);
  tree::TreeOptions opt;
  opt.box_size = box_size_;
  gas_tree_.build(in, opt);
}

void Simulation::build_gravity_tree(bool refit) {
  if (!gravity_on_) return;
  const auto timer = timed(Area::tree);
  const ParticleStore& s = ws();
  if (refit) {
    tree_.refit(s.pos());
    return;
  }
  tree::TreeInput in;
  in.pos = s.pos();
  in.mass = s.mass();
  in.hsoft = ws_hsoft();
  tree::TreeOptions opt;
  opt.quadrupole = grav_.quadrupole;
  tree_.build(in, opt);
}

// Particles are kept along the Peano-Hilbert curve within each type block,
// so that walks and neighbour searches in store order touch memory in curve
// order. Only at synchronisation points, where every particle is active.
void Simulation::reorder_along_curve() {
  if (distributed_) {
    reorder_local_along_curve();
    return;
  }
  // The gravity tree covers every particle; without gravity the gas tree
  // covers the gas, and the other particles keep their order.
  const tree::Tree& t = gravity_on_ ? tree_ : gas_tree_;
  std::array<std::size_t, kNumTypes> begin{};
  for (int k = 1; k < kNumTypes; ++k) begin[k] = begin[k - 1] + store_.count(k - 1);
  std::vector<std::size_t> order(store_.size());
  auto fill = begin;
  for (std::uint32_t i : t.order()) order[fill[store_.type()[i]]++] = i;
  if (!gravity_on_)
    for (std::size_t i = store_.n_gas(); i < store_.size(); ++i) order[fill[store_.type()[i]]++] = i;
  store_.permute(order);
  on_store_changed();
  for (std::size_t i = 0; i < active_.size(); ++i) active_[i] = i;
  for (std::size_t i = 0; i < active_gas_.size(); ++i) active_gas_[i] = i;
  build_tree(/*store_permuted=*/true);
}

void Simulation::compute_density() {
  // (every rank takes part in the sharing of new densities, active gas or not)
  if (!hydro_on_ || !comm_.any(!active_gas_.empty())) return;
  const auto timer = timed(Area::sph_density);
  ParticleStore& s = ws();
  const bool running = started_ && steps_ + ti_now_ > 0;
  const double e_predicted = running ? active_gas_thermal_energy() : 0.0;
  std::vector<double> u_predicted, rho_predicted;
  if (running && decoupling_.on) {
    const auto& a = s.get<double>(sph::field::entropy);
    const auto& rho = s.get<double>(sph::field::density);
    for (std::size_t i : ws_active_gas()) {
      u_predicted.push_back(sph::u_from_entropy(a[i], rho[i], sph_.gamma));
      rho_predicted.push_back(rho[i]);
    }
  }
  const sph::DensityReport rep = density_loop(ws_active_gas());
  hold_density_jumps(rep, ws_active_gas(), u_predicted, rho_predicted);
  // At start-up the entropy is only known after the density (start_up).
  if (running) {
    const sph::ThermoOnRead* on_read = thermo_on_read();
    sph::update_thermodynamics(s, sph_, ws_active_gas(), on_read);
    density_renewal_ += active_gas_thermal_energy() - e_predicted;
  }
  share_active_gas();
  // Active particles' new h must be visible to every later pair search.
  gas_tree_.update_hmax(s.get<double>(sph::field::hsml));
}

// The density loop over `w` (world indices). A particle whose h does not
// converge stops the run with the diagnostic snapshot, as every other
// failure of a step does.
sph::DensityReport Simulation::density_loop(std::span<const std::size_t> w) {
  try {
    const sph::ThermoOnRead* on_read = thermo_on_read();
    // The decoupling reads the targets' sound speeds while other threads
    // change the targets' densities: their values of this epoch come first.
    if (on_read && decoupling_.on)
      for (const std::size_t i : w) (*on_read)(i);
    return hydro_density(ws(), gas_tree_, sph_, w, decoupling_, box_size_, on_read);
  } catch (const Error& e) {
    fail(e.what());
  }
}

// With decoupling a hot particle's density counts only the neighbours it
// does not ignore, so it jumps whenever that set changes: a neighbour heated
// above A_i/alpha joins it, the shock test lets one in or out, or the
// particle switches between the decoupled sum and the count-everyone
// fallback (the two differ by 10^5 and more for a hot particle among cold
// gas). At fixed A its u follows by the density ratio^(gamma-1) with no work
// done: F12-0.5 at 645c0be gained 1.1e8 code units of thermal energy so
// (40 |E_0|, booked in density_renewal). Such a jump is a change of
// definition, not of the gas, so a particle whose density switched mode, or
// came out more than kDensityJump times off its prediction (the drift
// predicts the flow's compression, to a few per cent) after supernova
// heating or promotion made it one of the particles with an entropy far
// above its surroundings', keeps the u it had. (Issue 8's jumps of gas
// that no supernova touched stay at fixed A and booked in density_renewal:
// holding them too would also drop their share of the prediction error,
// which the integrator pays for, and break energy.txt's account of them.)
void Simulation::hold_density_jumps(const sph::DensityReport& rep, std::span<const std::size_t> w,
                                    std::span<const double> u_before, std::span<const double> rho_before) {
  if (!decoupling_.on) return;
  ParticleStore& s = ws();
  auto& mode = s.get<std::uint8_t>(kDensityFallback);
  std::vector<std::size_t> fallback = rep.fallback;  // (almost always empty)
  std::sort(fallback.begin(), fallback.end());
  const auto& a = s.get<double>(sph::field::entropy);
  const auto& rho = s.get<double>(sph::field::density);
  const std::vector<double>* heated =
      s.has(feedback::kHeatedAtField) ? &s.get<double>(feedback::kHeatedAtField) : nullptr;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::size_t i = w[k];
    const std::uint8_t now = std::binary_search(fallback.begin(), fallback.end(), i) ? 1 : 0;
    if (!u_before.empty()) {
      const double ratio = rho[i] / rho_before[k];
      const bool jump = heated && std::isfinite((*heated)[i]) && (ratio > kDensityJump || ratio < 1.0 / kDensityJump);
      if (now != mode[i] || jump) {
        held_density_jump_energy_ += s.mass()[i] * (sph::u_from_entropy(a[i], rho[i], sph_.gamma) - u_before[k]);
        hold_thermal_energy(s, i, sph::entropy_from_u(u_before[k], rho[i], sph_.gamma));
        ++held_density_jumps_;
      }
    }
    mode[i] = now;
  }
}

// Sets gas particle i's entropy to a_new, its midpoint entropy and entropy
// rate scaled alike: a shift of the midpoint by a_new - A could turn it
// negative after a step of strong viscous heating (F12-0.5 at 9f6bd20: A =
// -5.9e6), and the physical heating rate du/dt stays what it was.
void Simulation::hold_thermal_energy(ParticleStore& s, std::size_t i, double a_new) {
  auto& a = s.get<double>(sph::field::entropy);
  const double f = a_new / a[i];
  s.get<double>(sph::field::entropy_mid)[i] *= f;
  s.get<double>(sph::field::entropy_rate)[i] *= f;
  a[i] = a_new;
}

double Simulation::active_gas_thermal_energy() {
  ParticleStore& s = ws();
  const auto& a = s.get<double>(sph::field::entropy);
  const auto& rho = s.get<double>(sph::field::density);
  const auto& m = s.mass();
  double e = 0.0;
  for (std::size_t i : ws_active_gas()) e += m[i] * sph::u_from_entropy(a[i], rho[i], sph_.gamma);
  return e;
}

void Simulation::compute_gravity(gravity::Opening opening) {
  if (!gravity_on_ || active_.empty()) return;
  const auto timer = timed(Area::gravity);
  ParticleStore& s = ws();
  auto& ga = s.get<Vec3>("GravAcceleration");
  auto& a_old = s.get<double>("GravAccelerationOld");
  gravity::GravityParams par = grav_;
  par.opening = opening;
  gravity::GravityOutput out;
  out.acc = ga;
  if (distributed_) out.interactions = s.get<std::uint32_t>("DomainCost");  // the next decomposition's cost
  gravity::tree_gravity(tree_, s.pos(), ws_hsoft(), ws_active(), a_old, par, out);
  for (std::size_t i : ws_active())
    a_old[i] = std::sqrt(ga[i][0] * ga[i][0] + ga[i][1] * ga[i][1] + ga[i][2] * ga[i][2]);
}

void Simulation::compute_hydro_forces() {
  ParticleStore& s = ws();
  auto& acc = s.get<Vec3>("Acceleration");
  if (hydro_on_ && !ws_active_gas().empty()) {
    const auto timer = timed(Area::sph_force);
    const sph::ThermoOnRead* on_read = thermo_on_read();
    decoupling_unbalanced_ +=
        hydro_forces(s, gas_tree_, sph_, ws_active_gas(), gas_steps(s, started_ && steps_ > 0), decoupling_, box_size_,
                     limiter_on_ ? &force_pairs_ : nullptr, on_read)
            .unbalanced_energy;
  }
  // Total acceleration of the active particles.
  const Vec3* ga = gravity_on_ ? s.get<Vec3>("GravAcceleration").data() : nullptr;
  const Vec3* ha = hydro_on_ ? s.get<Vec3>(sph::field::hydro_acc).data() : nullptr;
  for (std::size_t i : ws_active()) {
    Vec3 a{0, 0, 0};
    if (ga) a = ga[i];
    if (ha && i < s.n_gas())
      for (int k = 0; k < 3; ++k) a[k] += ha[i][k];
    acc[i] = a;
  }
}

// Half kicks: closing (from the mid-point to the end of the step) or
// opening (from the start to the mid-point of the new step).
void Simulation::kick_half(bool opening) {
  const auto timer = timed(Area::kick);
  auto& vel = store_.vel();
  const auto& acc = *col_.acc;
  double* a_mid = hydro_on_ ? col_.entropy_mid->data() : nullptr;
  double* a_now = hydro_on_ ? col_.entropy->data() : nullptr;
  const double* dadt = hydro_on_ ? col_.entropy_rate->data() : nullptr;
  Vec3* vpred = hydro_on_ ? col_.vpred->data() : nullptr;
  for (std::size_t i : active_) {
    const double h = 0.5 * dt_of(i);
    for (int k = 0; k < 3; ++k) vel[i][k] += acc[i][k] * h;
    if (i < store_.n_gas() && hydro_on_) {
      // Entropy safety (physics.md §3.3): a kick may at most halve A.
      const double dA = dadt[i] * h;
      a_mid[i] = dA < -0.5 * a_mid[i] ? 0.5 * a_mid[i] : a_mid[i] + dA;
      if (!opening) {
        a_now[i] = a_mid[i];
        vpred[i] = vel[i];
      }
    }
  }
}

void Simulation::new_timesteps() {
  const auto timer = timed(Area::timesteps);
  const auto& acc = *col_.acc;
  std::vector<double> courant;
  const bool gas_active = hydro_on_ && !active_gas_.empty();
  if (gas_active) {
    courant.resize(active_gas_.size());
    sph::courant_timesteps(store_, sph_, active_gas_, courant);
  }
  std::size_t kg = 0;
  smallest_step_ = {};
  for (std::size_t i : active_) {
    double dt = dt_max_;
    const char* why = "MaxSizeTimestep";
    auto take = [&](double d, const char* w) {
      if (d < dt) {
        dt = d;
        why = w;
      }
    };
    const double a = std::sqrt(acc[i][0] * acc[i][0] + acc[i][1] * acc[i][1] + acc[i][2] * acc[i][2]);
    if (gravity_on_) take(time::dt_gravity(eta_, eps_[i], a, dt_max_), "gravity");
    if (gas_active && i < store_.n_gas()) take(courant[kg++], "Courant");
    for (const auto& m : modules_) take(m->timestep_limit(store_, i), "module");
    if (dt < smallest_step_.dt) {
      smallest_step_ = {dt, store_.id()[i], why, a, hydro_on_ && i < store_.n_gas()};
      if (smallest_step_.gas) {
        smallest_step_.h = (*col_.hsml)[i];
        smallest_step_.c = store_.get<double>(sph::field::sound_speed)[i];
        smallest_step_.vsig = store_.get<double>(sph::field::max_vsig)[i];
        smallest_step_.rho = (*col_.density)[i];
      }
    }
    if (dt < dt_min_ || time::bin_for_timestep(dt, seg_) < 0) {
      fail("particle ID " + std::to_string(store_.id()[i]) + " (type " + std::to_string(store_.type()[i]) +
           ") needs a timestep of " + std::to_string(dt) + " at t = " + std::to_string(time()) +
           ", below MinSizeTimestep or the timeline's resolution; |a| = " + std::to_string(a));
    }
    const int want = time::bin_for_timestep(dt, seg_);
    const int old = (*bin_)[i];
    (*bin_)[i] = std::uint8_t(time::synchronised_bin(steps_ == 0 && ti_now_ == 0 ? time::kNoStep : old, want, ti_now_));
    (*ti_begin_)[i] = ti_now_;
  }
}

// The current step of every gas particle of `s`, read from its time bin
// (0 for all when `started` is false: no limiter before the first step).
sph::StepLengths Simulation::gas_steps(const ParticleStore& s, bool started) {
  for (int b = 0; b < int(bin_steps_.size()); ++b)
    bin_steps_[b] = started && b <= time::kMaxBin ? seg_.interval(0, time::bin_ticks(b)) : 0.0;
  return {std::span<const std::uint8_t>(s.get<std::uint8_t>("TimeBin")).first(s.n_gas()), bin_steps_};
}

// Saitoh & Makino (2009): an active gas particle's step is at most 4x its
// neighbours' smallest, and inactive neighbours with steps more than 4x
// longer than an active particle's are woken: their step is cut short at the
// last point of the finer grid, their kicks re-done with their stored
// accelerations (physics.md §3.5).
void Simulation::apply_timestep_limiter() {
  if (!hydro_on_ || !limiter_on_ || !comm_.any(!active_gas_.empty())) return;
  const auto timer = timed(Area::timesteps);
  // (multi-rank: the replica learns the new steps of every rank's active gas)
  if (distributed_) share_new_steps();
  ParticleStore& s = ws();
  const sph::ThermoOnRead* on_read = thermo_on_read();
  sph::LimiterResult lim = hydro_limiter(s, gas_tree_, ws_active_gas(), gas_steps(s, true), decoupling_, box_size_,
                                         &force_pairs_, &limiter_scratch_, on_read);
  for (std::size_t k = 0; k < active_gas_.size(); ++k) {
    const std::size_t i = active_gas_[k];
    const int b = time::bin_for_timestep(lim.dt[k] * (1 + 1e-12), seg_);
    (*bin_)[i] = std::uint8_t(std::min<int>((*bin_)[i], b));
  }
  // (multi-rank: every rank's wake-ups of this rank's particles)
  if (distributed_) merge_wake_lists(lim);
  // Target: factor 4 above the step of the active neighbour that woke it.
  for (std::size_t k = 0; k < lim.wake.size(); ++k) wake(lim.wake[k], lim.wake_dt[k]);
}

// Particles woken into a step that ends now take this time's normal path
// (physics.md §3.5): forces, closing kick, cooling and a new step, no longer
// than the limiter asked for; then they open their steps with the others.
void Simulation::close_woken_steps() {
  if (!comm_.any(!woken_now_.empty())) return;
  // (index order, as the loops expect; each with the bin the limiter allows it)
  std::vector<std::pair<std::size_t, int>> woken;
  for (std::size_t k = 0; k < woken_now_.size(); ++k) woken.emplace_back(woken_now_[k], woken_cap_[k]);
  woken_now_.clear();
  woken_cap_.clear();
  std::sort(woken.begin(), woken.end());
  std::vector<std::size_t> late(woken.size());
  for (std::size_t k = 0; k < woken.size(); ++k) late[k] = woken[k].first;
  std::vector<std::size_t> was_active = std::move(active_);
  set_active(late);
  if (distributed_) {
    // The replica holds these particles' state from before the wake-up.
    const auto timer = timed(Area::communication);
    replica_.share(store_, active_, w_active_, world_, comm_);
  }
  close_active_steps();
  new_timesteps();
  for (const auto& [i, cap] : woken) (*bin_)[i] = std::uint8_t(std::min<int>((*bin_)[i], cap));
  // Back to one active set for the opening kick.
  std::vector<std::size_t> merged;
  merged.reserve(was_active.size() + late.size());
  std::merge(was_active.begin(), was_active.end(), late.begin(), late.end(), std::back_inserter(merged));
  set_active(std::move(merged));
}

// active_ and the lists derived from it: its gas, and on several ranks both
// in replica indices (the replica must be this step's).
void Simulation::set_active(std::vector<std::size_t> active) {
  active_ = std::move(active);
  active_gas_.clear();
  for (std::size_t i : active_)
    if (i < store_.n_gas()) active_gas_.push_back(i);
  if (distributed_) {
    w_active_ = replica_.to_world(active_);
    w_active_gas_ = replica_.to_world(active_gas_);
  }
}

void Simulation::cool_gas() {
  if (!cooling_ || active_gas_.empty()) return;
  ScopedTimer timer(timers_, area_of(cooling_));
  cooling_->cool_closed_steps(*this);
}

void Simulation::end_segment() {
  const bool snap = is_snapshot_time_[segment_];
  write_energy_line();  // (first: it computes the potentials the snapshot writes)
  if (snap) write_snapshot("");
  if (segment_ + 1 >= sync_times_.size()) {
    finished_ = true;
    write_progress_line();
    write_timings_line();
    const std::uint64_t updates = comm_.sum(updates_), gas_updates = comm_.sum(gas_updates_);
    const std::string resumed =
        wall_before_resume_ > 0 ? " (" + std::to_string(wall_seconds() - wall_start_) + " s since the resume)" : "";
    log::info("finished at t = " + std::to_string(time()) + " after " + std::to_string(steps_) + " steps, " +
              std::to_string(run_wall()) + " s wall" + resumed + ", " + std::to_string(updates) +
              " particle updates (" + std::to_string(gas_updates) + " gas)");
    for (const auto& m : modules_)
      for (const std::string& w : m->final_report()) log::warn(w);
    if (const std::uint64_t n = comm_.sum(held_density_jumps_); n > 0)
      log::info("decoupling: " + std::to_string(n) +
                " density jumps (a change of the decoupled neighbour set or of the fallback) kept the particle's u; at "
                "fixed A they would have changed the thermal energy by " + std::to_string(comm_.sum(held_density_jump_energy_)) +
                " (code units)");
    return;
  }
  // Start the next segment: everybody is at its beginning, bins re-chosen.
  reorder_along_curve();
  ++segment_;
  seg_ = {sync_times_[segment_ - 1], sync_times_[segment_]};
  ti_now_ = 0;
  for (std::size_t i = 0; i < store_.size(); ++i) (*ti_begin_)[i] = 0;
}

// A run stopped between output times (MaxSteps) ends with a snapshot of
// the time reached, unless one was just written. Every particle is in the
// middle of its step, carrying the mid-step velocity of the kick scheme: the
// snapshot gets each one's velocity predicted to now (as the drift predicts
// the gas's), then the stored ones are put back, so that the checkpoint
// written before it and the run it continues are untouched.
void Simulation::write_stop_snapshot() {
  const double t = time();
  if (std::abs(t - last_snapshot_time_) <= 1e-12 * std::max(1.0, std::abs(t))) return;
  auto& vel = store_.vel();
  const std::vector<Vec3> stored = vel;
  const auto& acc = *col_.acc;
  for (std::size_t i = 0; i < store_.size(); ++i)
    for (int k = 0; k < 3; ++k) vel[i][k] += acc[i][k] * (t - step_mid_time(i));
  if (gravity_on_) compute_potentials();
  write_snapshot("");
  vel = stored;
}

void Simulation::check_finite() {
  const auto& pos = store_.pos();
  const auto& vel = store_.vel();
  for (std::size_t i : active_) {
    bool ok = true;
    const auto& acc = *col_.acc;
    for (int k = 0; k < 3; ++k)
      ok = ok && std::isfinite(pos[i][k]) && std::isfinite(vel[i][k]) && std::isfinite(acc[i][k]);
    if (hydro_on_ && i < store_.n_gas()) {
      const double a = (*col_.entropy)[i];
      ok = ok && std::isfinite(a) && a > 0;
    }
    if (!ok) {
      std::string state = "x = (" + std::to_string(pos[i][0]) + ", " + std::to_string(pos[i][1]) + ", " +
                          std::to_string(pos[i][2]) + "), v = (" + std::to_string(vel[i][0]) + ", " +
                          std::to_string(vel[i][1]) + ", " + std::to_string(vel[i][2]) + "), a = (" +
                          std::to_string((*col_.acc)[i][0]) + ", " + std::to_string((*col_.acc)[i][1]) + ", " +
                          std::to_string((*col_.acc)[i][2]) + ")";
      if (hydro_on_ && i < store_.n_gas())
        state += ", A = " + std::to_string((*col_.entropy)[i]) + ", rho = " + std::to_string((*col_.density)[i]) +
                 ", h = " + std::to_string((*col_.hsml)[i]);
      fail("particle ID " + std::to_string(store_.id()[i]) + " (type " + std::to_string(store_.type()[i]) +
           ") became non-finite at step " + std::to_string(steps_) + ", t = " + std::to_string(time()) + ": " + state);
    }
  }
}

void Simulation::run() {
  while (step()) {
  }
  // However the run ended (TimeMax, MaxSteps, a stop file, the time limit).
  write_timings_totals();
}

}  // namespace mpsph::sim
