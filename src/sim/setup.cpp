// Everything the Simulation decides before the first step: units, enabled
// modules, softenings, output times, the particles and their fields.

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <numeric>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/core/threads.hpp"
#include "mpsph/domain/collectives.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/io/snapshot.hpp"
#include "mpsph/sim/hydro_calls.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/sph.hpp"

namespace mpsph::sim {

Simulation::Simulation(const ParameterSet& params, const Comm& comm, const ModuleCatalog& modules,
                       const RunOptions& options)
    : params_(params), comm_(comm), options_(options) {
  job_start_wall_ = last_checkpoint_wall_ = wall_seconds();
  distributed_ = comm_.size() > 1;
  read_parameters();
  read_initial_conditions();
  check_geometry();
  add_fields();
  create_modules(modules);
  // Last of the checks: the output folder (needs the modules' log names).
  // Rank 0 alone: it alone writes there, and may already have started to
  // while another rank would still be looking (its error aborts them all).
  // A resumed run's folder holds its own outputs: it continues them.
  if (comm_.root())
    check_output_dir(run_files(), params_.get_string("InitCondFile"), options_.overwrite || options_.resume,
                     params_.where("OutputDir"));
  if (distributed_) distribute_initial_particles();
  on_store_changed();
  if (options_.resume) resume();
}

// Each kind builds its module if the parameters switch it on; the step
// calls those it knows by name through the typed pointers.
void Simulation::create_modules(const ModuleCatalog& catalog) {
  const ModuleSetup setup{params_, store_, units_, comm_};
  for (const ModuleKind& kind : catalog.kinds()) {
    module_kinds_.push_back(kind.name);
    if (std::unique_ptr<Module> m = kind.create(setup)) modules_.push_back(std::move(m));
  }
  for (const auto& m : modules_)
  {
    if (auto* c = dynamic_cast<cooling::CoolingModule*>(m.get())) cooling_ = c;
    if (auto* sf = dynamic_cast<starform::StarFormationModule*>(m.get())) starform_ = sf;
    if (auto* ch = dynamic_cast<chemistry::ChemistryModule*>(m.get())) chemistry_ = ch;
    if (auto* fb = dynamic_cast<feedback::FeedbackModule*>(m.get())) feedback_ = fb;
  }
  if (starform_ && gravity_on_ && !(eps_type_[4] > 0)) {
    const std::string c = std::to_string(params_.get_int("SofteningClassOfPartType4"));
    throw Error(params_.source() + ": SofteningComovingClass" + c +
                ": must be > 0, because StarFormationOn makes stars (type 4, softening class " + c + ")");
  }
  // timings.txt areas: the step's own (the multi-rank ones come last in
  // kAreaNames, so Area values are indices), then one per module.
  const std::size_t n_areas = distributed_ ? std::size(kAreaNames) : std::size_t(Area::domain);
  for (std::size_t k = 0; k < n_areas; ++k) timers_.area(kAreaNames[k]);
  for (const auto& m : modules_) module_area_.push_back(timers_.area(m->name()));
}

RunFiles Simulation::run_files() const {
  RunFiles f{out_dir_, params_.get_string("SnapshotFileBase"),
             {"info.txt", "energy.txt", "timings.txt", "domain.txt", "parameters-usedvalues", "restart"}};
  for (const auto& m : modules_)
    if (!m->step_columns().empty()) f.logs.push_back(m->step_log());
  return f;
}

// What the start-up's tree builds and loops would stop on, found before any
// work: all particles at one point, a system inside one softening length
// (every pair softened: the gravity walk degenerates into an N^2 direct sum
// that never ends for 10^6 particles), more neighbours wanted than there is gas.
void Simulation::check_geometry() const {
  const std::string ic = params_.get_string("InitCondFile");
  const auto n_type = global_counts();
  const std::uint64_t n_all = std::accumulate(n_type.begin(), n_type.end(), std::uint64_t{0});
  // The extent of particles [0, n) of every rank.
  const auto extent_of = [&](std::size_t n, Vec3& lo) {
    Vec3 hi;
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], store_.pos()[i][k]);
        hi[k] = std::max(hi[k], store_.pos()[i][k]);
      }
    for (int k = 0; k < 3; ++k) {
      lo[k] = comm_.min(lo[k]);
      hi[k] = comm_.max(hi[k]);
    }
    return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  };
  Vec3 lo;
  const double extent = extent_of(store_.size(), lo);
  if (n_all > 1 && !(extent > 0))
    throw Error(ic + ": all " + std::to_string(n_all) + " particles sit at the same point (" +
                io::fmt_value(lo[0]) + ", " + io::fmt_value(lo[1]) + ", " + io::fmt_value(lo[2]) + ")");
  if (gravity_on_ && n_all > 1) {
    double support = 0;  // the smallest softening support of the types present
    for (int t = 0; t < kNumTypes; ++t)
      if (n_type[t] > 0) {
        const double h = gravity::spline_support(eps_type_[t]);
        support = support > 0 ? std::min(support, h) : h;
      }
    if (extent < support)
      throw Error(ic + ": the particles span " + io::fmt_value(extent) + " code lengths, less than the softening "
                  "support " + io::fmt_value(support) + " (2.8 x the smallest SofteningComovingClass in use): every "
                  "pair would be softened; scale the ICs or the softenings");
  }
  if (hydro_on_ && sph_.min_hsml > 0 && n_type[0] > 1) {
    // (a floor on h above the gas's extent makes every pair neighbours: N^2 loops)
    Vec3 glo;
    const double gas_extent = extent_of(store_.n_gas(), glo);
    if (gas_extent < sph_.min_hsml)
      throw Error(params_.where("MinGasHsmlFractional") + ": the smallest smoothing length " +
                  io::fmt_value(sph_.min_hsml) + " exceeds the extent of the gas (" + io::fmt_value(gas_extent) +
                  "): every gas particle would be every other's neighbour");
  }
  if (hydro_on_ && sph_.des_num_ngb > double(n_type[0]))
    throw Error(params_.where("DesNumNgb") + ": " + io::fmt_value(sph_.des_num_ngb) + " neighbours wanted, but the "
                "ICs hold only " + std::to_string(n_type[0]) + " gas particles");
}

std::array<std::uint64_t, kNumTypes> Simulation::global_counts() const {
  std::vector<std::uint64_t> c(kNumTypes);
  for (int t = 0; t < kNumTypes; ++t) c[std::size_t(t)] = store_.count(t);
  if (distributed_) comm_.sum_in_place(c);
  std::array<std::uint64_t, kNumTypes> out{};
  std::copy(c.begin(), c.end(), out.begin());
  return out;
}

// A parallel read checks IDs within each rank's share only: every ID goes
// to rank ID mod P, which then sees all copies of it.
void Simulation::check_unique_ids() const {
  const std::size_t P = std::size_t(comm_.size());
  std::vector<std::vector<std::uint64_t>> to(P);
  for (std::uint64_t id : store_.id()) to[std::size_t(id % P)].push_back(id);
  std::vector<std::uint64_t> flat, bytes(P);
  for (std::size_t r = 0; r < P; ++r) {
    flat.insert(flat.end(), to[r].begin(), to[r].end());
    bytes[r] = to[r].size() * sizeof(std::uint64_t);
  }
  const auto got = domain::exchange_bytes(std::as_bytes(std::span(flat)), bytes, comm_);
  std::vector<std::uint64_t> ids(got.size() / sizeof(std::uint64_t));
  if (!ids.empty()) std::memcpy(ids.data(), got.data(), got.size());
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end())
    throw Error(params_.get_string("InitCondFile") + ": ParticleIDs: the ID " + std::to_string(*dup) +
                " is given to more than one particle");
}

void Simulation::on_store_changed() {
  force_pairs_.invalidate();
  thermo_on_read_.reset();
  eps_.resize(store_.size());
  hsoft_.resize(store_.size());
  for (std::size_t i = 0; i < store_.size(); ++i) {
    eps_[i] = eps_type_[store_.type()[i]];
    hsoft_[i] = gravity::spline_support(eps_[i]);
  }
  if (hydro_on_) {
    all_gas_ = sph::all_gas(store_);
  }
  for (const auto& m : modules_) m->on_store_changed(store_);
  born_first_ = store_.size();  // (stars born this step are marked again by form_stars)
}

void Simulation::read_parameters() {
  const ParameterSet& p = params_;
  const std::string& src = p.source();
  if (p.get_bool("ComovingIntegrationOn"))
    throw Error(src + ": ComovingIntegrationOn: comoving integration is not supported yet; set it to 0");
  units_.length_cm = p.get_double("UnitLength_in_cm");
  units_.mass_g = p.get_double("UnitMass_in_g");
  units_.velocity_cm_s = p.get_double("UnitVelocity_in_cm_per_s");
  units_.hubble = p.get_double("HubbleParam");

  const std::string base = p.get_string("SnapshotFileBase");
  if (base.find('.') != std::string::npos || base.find('/') != std::string::npos || base.empty())
    throw Error(src + ": SnapshotFileBase: '" + base + "' must be a plain name without '.' or '/'");
  out_dir_ = p.get_string("OutputDir");
  files_per_snapshot_ = int(p.get_int("NumFilesPerSnapshot"));
  if (files_per_snapshot_ > comm_.size())
    throw Error(p.where("NumFilesPerSnapshot") + ": " + std::to_string(files_per_snapshot_) + " files need at least " +
                std::to_string(files_per_snapshot_) + " ranks, and this run has " + std::to_string(comm_.size()) +
                " (a file holds the particles of one or more whole ranks)");

  const double t0 = p.get_double("TimeBegin"), t1 = p.get_double("TimeMax");
  if (!(t1 > t0)) throw Error(src + ": TimeMax: must be larger than TimeBegin (" + std::to_string(t0) + ")");
  eta_ = p.get_double("ErrTolIntAccuracy");
  dt_max_ = p.get_double("MaxSizeTimestep");
  dt_min_ = p.get_double("MinSizeTimestep");
  limiter_on_ = p.get_bool("TimestepLimiter");
  max_steps_ = std::uint64_t(p.get_int("MaxSteps"));
  progress_every_ = p.get_int("ProgressEvery");
  progress_interval_ = p.get_double("ProgressInterval");
  checkpoint_every_ = p.get_double("CpuTimeBetRestartFile");
  time_limit_ = p.get_double("TimeLimitCPU");
  resubmit_ = p.get_bool("ResubmitOn");
  if (resubmit_ && p.get_string("ResubmitCommand").empty())
    throw Error(p.where("ResubmitOn") + ": needs ResubmitCommand (the shell command that submits the next job)");
  if (p.get_string("RestartFile").find('/') != std::string::npos)
    throw Error(p.where("RestartFile") + ": a file name prefix without '/' (checkpoints go to OutputDir/restart/)");
  imbalance_tolerance_ = p.get_double("DomainImbalanceTolerance");

  // Segment boundaries: every snapshot time and every statistics time.
  const OutputSchedule snaps = OutputSchedule::from_params(p);
  const std::vector<double> stats = statistics_times(p);
  std::vector<std::pair<double, bool>> all;
  for (double t : snaps.times()) all.emplace_back(t, true);
  for (double t : stats) all.emplace_back(t, false);
  std::sort(all.begin(), all.end());
  sync_times_.push_back(t0);
  is_snapshot_time_.push_back(0);
  for (const auto& [t, snap] : all) {
    const double tol = 1e-9 * std::max(1.0, std::abs(t));
    if (t < t0 - tol) continue;
    if (std::abs(t - sync_times_.back()) <= tol) {
      is_snapshot_time_.back() = is_snapshot_time_.back() || snap;
      continue;
    }
    sync_times_.push_back(t);
    is_snapshot_time_.push_back(snap);
  }
  // A schedule with nothing between the two ends is legal but rarely meant.
  const auto inside = std::count(is_snapshot_time_.begin() + 1, is_snapshot_time_.end() - 1, char(1));
  if (inside == 0) {
    char ends[96];
    std::snprintf(ends, sizeof ends, "only at %g and %g", t0, t1);
    warnings_.push_back(p.where("TimeBetSnapshot") + ": the snapshot schedule writes nothing between TimeBegin and "
                        "TimeMax (" + ends + "); set TimeBetSnapshot or an output list");
  }

  box_size_ = p.get_double("BoxSize");
  gravity_on_ = p.get_bool("GravityOn");
  if (gravity_on_ && box_size_ > 0)
    throw Error(src + ": GravityOn: self-gravity in a periodic box needs the long-range PM force, which is not "
                "built yet; set GravityOn 0 for periodic scenes");
  grav_.G = units_.G();
  grav_.theta = p.get_double("ErrTolTheta");
  grav_.alpha = p.get_double("ErrTolForceAcc");
  grav_.opening = p.get_string("TypeOfOpeningCriterion") == "geometric" ? gravity::Opening::Geometric
                                                                         : gravity::Opening::Relative;
  grav_.quadrupole = p.get_bool("TreeQuadrupole");
  tree_update_frequency_ = p.get_double("TreeDomainUpdateFrequency");

  decoupling_ = decoupling_params(p);
  sph_.des_num_ngb = p.get_double("DesNumNgb");
  sph_.max_num_ngb_deviation = p.get_double("MaxNumNgbDeviation");
  sph_.art_visc = p.get_double("ArtBulkViscConst");
  sph_.courant = p.get_double("CourantFac");
  if (sph_.max_num_ngb_deviation >= sph_.des_num_ngb)
    throw Error(src + ": MaxNumNgbDeviation: must be smaller than DesNumNgb");
}

void Simulation::read_initial_conditions() {
  const ParameterSet& p = params_;
  io::ReadOptions opt;
  opt.expect_units = &units_;
  opt.read_all_fields = false;
  // Several ranks read a share each (docs/mpi.md); the first decomposition
  // then sends every particle to its domain.
  if (distributed_) opt.slice = std::pair{comm_.rank(), comm_.size()};
  const io::SnapshotInfo info = io::read_initial_conditions(p.get_string("InitCondFile"), store_, opt);
  if (distributed_) check_unique_ids();
  const auto n_type = global_counts();
  if (distributed_) {
    const std::uint64_t largest = comm_.max(std::uint64_t(store_.size()));
    log::info("initial conditions: " + std::to_string(comm_.size()) + " ranks read a share each, the largest " +
              std::to_string(largest) + " of " + std::to_string(std::accumulate(n_type.begin(), n_type.end(), std::uint64_t{0})) +
              " particles");
  }
  if (info.box_size > 0 && std::abs(info.box_size - box_size_) > 1e-9 * info.box_size)
    throw Error(p.get_string("InitCondFile") + ": the ICs are for a periodic box of side " +
                std::to_string(info.box_size) + " but BoxSize is " + std::to_string(box_size_) + " in " + p.source());
  if (box_size_ > 0) {
    for (std::size_t i = 0; i < store_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        double& x = store_.pos()[i][k];
        x -= box_size_ * std::floor(x / box_size_);
      }
  }
  if (std::accumulate(n_type.begin(), n_type.end(), std::uint64_t{0}) == 0)
    throw Error(p.get_string("InitCondFile") + ": the ICs contain no particles");

  // Softening of each type from its class (GADGET-4 parameter names); the
  // per-particle arrays follow the store (on_store_changed).
  auto& eps_type = eps_type_;
  for (int t = 0; t < kNumTypes; ++t) {
    const long c = p.get_int("SofteningClassOfPartType" + std::to_string(t));
    const std::string key = "SofteningComovingClass" + std::to_string(c);
    eps_type[t] = p.get_double(key);
    if (n_type[t] == 0) continue;
    if (gravity_on_ && !(eps_type[t] > 0))
      throw Error(p.source() + ": " + key + ": must be > 0, because the ICs hold " + std::to_string(n_type[t]) +
                  " particles of type " + std::to_string(t) + " (softening class " + std::to_string(c) + ")");
    const double maxphys = p.get_double("SofteningMaxPhysClass" + std::to_string(c));
    if (maxphys > 0 && std::abs(maxphys - eps_type[t]) > 1e-12 * eps_type[t])
      throw Error(p.source() + ": SofteningMaxPhysClass" + std::to_string(c) +
                  ": in non-comoving runs it must equal SofteningComovingClass" + std::to_string(c) + " (or be 0)");
  }
  hydro_on_ = n_type[0] > 0;
  if (hydro_on_) {
    if (const double T = p.get_double("InitGasTemp"); T > 0) {
      auto& u = store_.get<double>(sph::field::internal_energy);
      std::fill(u.begin(), u.end(), units_.gas_u(T));
    }
    double m_gas = 0;
    for (std::size_t i = 0; i < store_.n_gas(); ++i) m_gas += store_.mass()[i];
    sph_.mean_gas_mass = distributed_ ? comm_.sum(m_gas) / double(n_type[0]) : sph::mean_gas_mass(store_);
    const double eps_gas = eps_type[0];
    sph_.min_hsml = p.get_double("MinGasHsmlFractional") * eps_gas;
  }
  if (!gravity_on_ && !hydro_on_)
    throw Error(p.source() + ": GravityOn is 0 and the ICs hold no gas: nothing would move but inertia");
}

void Simulation::add_fields() {
  col_.acc = &store_.add<Vec3>("Acceleration", Family::All);
  bin_ = &store_.add<std::uint8_t>("TimeBin", Family::All);
  ti_begin_ = &store_.add<std::int64_t>("StepBeginTick", Family::All);
  if (gravity_on_) {
    store_.add<double>("Potential", Family::All);
    store_.add<double>("GravAccelerationOld", Family::All);
    store_.add<Vec3>("GravAcceleration", Family::All);
  }
  if (hydro_on_) {
    sph::bind_gas(store_);
    col_.vpred = &store_.add<Vec3>(sph::field::predicted_velocity, Family::Gas);
    col_.entropy_mid = &store_.add<double>(sph::field::entropy_mid, Family::Gas);
    col_.entropy = &store_.get<double>(sph::field::entropy);
    col_.entropy_rate = &store_.get<double>(sph::field::entropy_rate);
    col_.density = &store_.get<double>(sph::field::density);
    col_.hsml = &store_.get<double>(sph::field::hsml);
    // (sph::ThermoOnRead's stamps: a column from the start, as a checkpoint has it)
    store_.add<std::uint32_t>(sph::field::thermo_epoch, Family::Gas);
    // which density each gas particle last had: decoupled sum (0) or the fallback (1)
    if (decoupling_.on) store_.add<std::uint8_t>(kDensityFallback, Family::Gas);
  }
}

std::string Simulation::summary() const {
  std::ostringstream o;
  o << "particles:";
  const auto n_type = global_counts();  // (collective: every rank builds the summary)
  static const char* names[kNumTypes] = {"gas", "halo", "disk", "bulge", "stars", "bndry"};
  for (int t = 0; t < kNumTypes; ++t)
    if (n_type[t]) o << " " << n_type[t] << " " << names[t];
  o << "; modules: " << (gravity_on_ ? "gravity (tree" + std::string(grav_.quadrupole ? ", quadrupole" : "") + ") " : "")
    << (hydro_on_ ? "sph " : "") << (decoupling_.on ? "decoupling(alpha=" + std::to_string(decoupling_.alpha) + ") " : "");
  for (const auto& m : modules_) o << m->name() << " ";
  o << (box_size_ > 0 ? "periodic box " + std::to_string(box_size_) : "isolated")
    << "; time " << sync_times_.front() << " -> " << sync_times_.back() << " with " << sync_times_.size() - 1
    << " output segments; G = " << units_.G() << "; " << comm_.size() << (comm_.size() == 1 ? " rank" : " ranks")
    << " x threads " << thread_count() << " (OMP_NUM_THREADS)";
  return o.str();
}

double Simulation::time() const { return seg_.time(ti_now_); }

}  // namespace mpsph::sim
