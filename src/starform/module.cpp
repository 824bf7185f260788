#include "mpsph/starform/module.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/rng.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/thermo.hpp"

namespace mpsph::starform {

namespace {

constexpr const char* kSince = "StarFormationSince";
constexpr const char* kSpawned = "StarsSpawned";
// A particle with less than this many star masses left turns into a star as a whole.
constexpr double kLastGeneration = 1.5;
constexpr std::uint64_t kStream = 0x5f0;  // the random stream of star formation

void declare(ParameterRegistry& r) {
  using namespace param;
  r.add(flag("StarFormationOn", "0", "stochastic star formation from cold dense gas (S06 eq. 7, physics.md section 6)",
             "starformation"));
  r.add(dbl("StarFormationDensityThreshold", std::string("7e-26"), 1e-40, 1e10, "g cm^-3",
            "physical gas density above which gas may form stars (rho*)", "starformation"));
  r.add(dbl("StarFormationTemperatureThreshold", std::string("4e4"), 1, 1e12, "K",
            "temperature below which gas may form stars (T*)", "starformation"));
  r.add(flag("StarFormationConvergentFlow", "1", "also require div v < 0 [unverified P1 condition]", "starformation"));
  r.add(dbl("StarFormationEfficiency", std::string("0.1"), 1e-6, 1, "", "c in d rho*/dt = c rho / tau_dyn",
            "starformation"));
  r.add(integer("StarFormationGenerations", "2", 1, 64, "N_g: star particles per gas particle (star mass m0 / N_g)",
                "starformation"));
  r.add(integer("StarFormationSeed", "1", 0, 1e18, "seed of the counter-based random numbers", "starformation"));
}

std::unique_ptr<Module> create(const ModuleSetup& s) {
  if (!s.params.get_bool("StarFormationOn")) return nullptr;
  if (s.particles.n_gas() == 0) throw Error(s.params.source() + ": StarFormationOn: the ICs hold no gas");
  return std::make_unique<StarFormationModule>(s);
}

double msun_per_yr(const Units& u) {
  return u.mass_g / constants::solar_mass_g / (u.time_s() / constants::seconds_per_year);
}

}  // namespace

ModuleKind module_kind() { return {"starformation", &declare, &create}; }

StarFormationModule::StarFormationModule(const ModuleSetup& s)
    : units_(s.units),
      efficiency_(s.params.get_double("StarFormationEfficiency")),
      generations_(int(s.params.get_int("StarFormationGenerations"))),
      convergent_flow_(s.params.get_bool("StarFormationConvergentFlow")),
      seed_(std::uint64_t(s.params.get_int("StarFormationSeed"))),
      four_pi_g_(4.0 * M_PI * s.units.G()),
      last_time_(s.params.get_double("TimeBegin")) {
  ParticleStore& store = s.particles;
  // Physical thresholds into internal units (h folded in, physics.md §1).
  rho_star_ = s.params.get_double("StarFormationDensityThreshold") / s.units.density_to_cgs(1.0);
  u_star_ = s.units.gas_u(s.params.get_double("StarFormationTemperatureThreshold"));
  double m0 = 0.0;
  for (std::size_t i = 0; i < store.n_gas(); ++i) m0 += store.mass()[i];
  m0 = s.comm.sum(m0) / double(s.comm.sum(std::uint64_t(store.n_gas())));
  star_mass_ = m0 / generations_;
  // IDs of spawned stars: parent ID + k * stride, unique while every ID of
  // the ICs is below the stride (checked) and k < 2^16.
  std::uint64_t max_id = 0;
  for (std::uint64_t id : store.id()) max_id = std::max(max_id, id);
  max_id = s.comm.max(max_id);
  id_stride_ = std::uint64_t(1) << 47;
  if (max_id >= id_stride_)
    throw Error(s.params.source() + ": StarFormationOn: particle IDs up to " + std::to_string(max_id) +
                " leave no room for the IDs of spawned stars (need IDs < 2^47)");
  auto& since = store.add<double>(kSince, Family::Gas);
  std::fill(since.begin(), since.end(), s.params.get_double("TimeBegin"));
  store.add<std::uint32_t>(kSpawned, Family::Gas);
  store.add<double>("StarFormationRate", Family::Gas);
  store.add<double>("StellarFormationTime", Family::Star);
  store.add<double>("InitialMass", Family::Star);
  store.add<std::uint64_t>("ProgenitorParticleID", Family::Star);
  on_store_changed(store);
}

void StarFormationModule::on_store_changed(ParticleStore& store) {
  sph::bind_gas(store);
  entropy_ = &store.get<double>(sph::field::entropy);
  density_ = &store.get<double>(sph::field::density);
  div_v_ = &store.get<double>(sph::field::div_v);
  since_ = &store.get<double>(kSince);
  spawned_ = &store.get<std::uint32_t>(kSpawned);
  store_ = &store;
}

std::string StarFormationModule::summary() const {
  std::ostringstream o;
  o << "starformation: c = " << efficiency_ << ", rho* = " << rho_star_ << " (internal), u(T*) = " << u_star_
    << ", star mass " << star_mass_ << " (N_g = " << generations_ << ")"
    << (convergent_flow_ ? ", convergent flow required" : "");
  return o.str();
}

double StarFormationModule::specific_rate(std::size_t i) const {
  const double rho = (*density_)[i];
  if (!(rho > rho_star_)) return 0.0;
  if (sph::u_from_entropy((*entropy_)[i], rho, constants::gamma) >= u_star_) return 0.0;
  if (convergent_flow_ && !((*div_v_)[i] < 0.0)) return 0.0;
  return efficiency_ * std::sqrt(four_pi_g_ * rho);  // c / tau_dyn
}

std::vector<Spawn> StarFormationModule::choose(RunAccess& run) {
  const double t = run.time();
  step_dt_ = t - last_time_;
  last_time_ = t;
  formed_step_ = 0.0;
  spawned_step_ = 0;
  auto& since = *since_;
  const auto& mass = store_->mass();
  const auto& id = store_->id();
  const std::uint64_t time_key = std::bit_cast<std::uint64_t>(t);
  std::vector<Spawn> out;
  for (const std::size_t i : run.active_gas()) {
    const double dt = t - since[i];
    since[i] = t;
    const double rate = specific_rate(i);
    if (!(dt > 0) || rate == 0.0) continue;
    const double m = mass[i];
    const double p = m / star_mass_ * -std::expm1(-rate * dt);
    if (uniform01(seed_, id[i], time_key, kStream) >= p) continue;
    Spawn sp;
    sp.gas = i;
    sp.whole = m < kLastGeneration * star_mass_;
    sp.mass = sp.whole ? m : star_mass_;
    sp.id = sp.whole ? id[i] : id[i] + std::uint64_t((*spawned_)[i] + 1) * id_stride_;
    if (!sp.whole) ++(*spawned_)[i];
    formed_step_ += sp.mass;
    ++spawned_step_;
    out.push_back(sp);
  }
  formed_total_ += formed_step_;
  spawned_total_ += spawned_step_;
  return out;
}

void StarFormationModule::initialise_stars(ParticleStore& store, std::size_t first, const std::vector<Spawn>& spawns,
                                           double t) {
  const std::size_t s0 = store.star_begin();
  auto& tform = store.get<double>("StellarFormationTime");
  auto& m_init = store.get<double>("InitialMass");
  auto& progenitor = store.get<std::uint64_t>("ProgenitorParticleID");
  for (std::size_t k = 0; k < spawns.size(); ++k) {
    const std::size_t i = first + k;
    tform[i - s0] = t;
    m_init[i - s0] = spawns[k].mass;
    progenitor[i - s0] = spawns[k].id % id_stride_;
    store.mass()[i] = spawns[k].mass;
    store.id()[i] = spawns[k].id;
  }
}

// The instantaneous rate c m / tau_dyn of eligible gas, in Msun/yr.
void StarFormationModule::prepare_output(ParticleStore& store) {
  auto& sfr = store.get<double>("StarFormationRate");
  const double k = msun_per_yr(units_);
  for (std::size_t i = 0; i < store.n_gas(); ++i) sfr[i] = specific_rate(i) * store.mass()[i] * k;
}

std::vector<LogColumn> StarFormationModule::step_columns() const {
  const double k = msun_per_yr(units_);
  return {
      {"sfr_internal", "mass/time", [this] { return step_dt_ > 0 ? formed_step_ / step_dt_ : 0.0; }},
      {"sfr_msun_per_yr", "Msun/yr", [this, k] { return step_dt_ > 0 ? formed_step_ / step_dt_ * k : 0.0; }},
      {"stellar_mass_formed", "mass", [this] { return formed_total_; }},
      {"stars_spawned", "count", [this] { return double(spawned_step_); }},
  };
}

}  // namespace mpsph::starform
