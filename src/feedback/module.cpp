#include "mpsph/feedback/module.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/thermo.hpp"
#include "mpsph/sph/timestep.hpp"

namespace mpsph::feedback {

namespace {

constexpr const char* kReservoir = "HotPhaseReservoirEnergy";
constexpr const char* kFlag = "PromotionFlag";
constexpr const char* kCount = "PromotionCount";
constexpr const char* kLastPromotion = "LastPromotionTime";
constexpr const char* kHeatedAt = kHeatedAtField;

void declare(ParameterRegistry& r) {
  using namespace param;
  r.add(flag("FeedbackOn", "0",
             "supernova energy feedback with hot/cold phases, reservoirs and promotion (S06, physics.md section 8); "
             "needs ChemistryOn",
             "feedback"));
  r.add(dbl("FeedbackEpsilonC", std::string("0.5"), 0, 1, "",
            "eps_c: fraction of each supernova's energy given to the reservoirs of the star's cold neighbours",
            "feedback"));
  r.add(dbl("FeedbackEpsilonR", std::string("0"), 0, 1, "",
            "eps_r: fraction radiated at once; eps_h = 1 - eps_c - eps_r is thermalised in the hot neighbours",
            "feedback"));
}

std::unique_ptr<Module> create(const ModuleSetup& s) {
  if (!s.params.get_bool("FeedbackOn")) return nullptr;
  if (!s.params.get_bool("ChemistryOn"))
    throw Error(s.params.where("FeedbackOn") + ": needs ChemistryOn 1 (the supernovae are the chemistry module's events)");
  const double ec = s.params.get_double("FeedbackEpsilonC"), er = s.params.get_double("FeedbackEpsilonR");
  if (ec + er > 1.0 + 1e-12)
    throw Error(s.params.where("FeedbackEpsilonC") + ": FeedbackEpsilonC + FeedbackEpsilonR = " + std::to_string(ec + er) +
                " exceeds 1 (" + s.params.where("FeedbackEpsilonR") + "); eps_h = 1 - eps_c - eps_r must not be negative");
  return std::make_unique<FeedbackModule>(s);
}

}  // namespace

ModuleKind module_kind() { return {"feedback", &declare, &create}; }

Promotion promotion_test(double m, double a, double rho, double e_res, const HotEnvironment& hot, double gamma,
                         int min_count) {
  Promotion p;
  if (hot.count < min_count || !(hot.density > 0) || !(hot.entropy > 0)) return p;
  const double gm1 = gamma - 1.0;
  const double u_hot = hot.entropy * std::pow(hot.density, gm1);  // (gamma-1) x specific energy at the hot state
  const double u_now = a * std::pow(rho, gm1);
  p.e_prom = gamma / gm1 * m * (u_hot - u_now);
  p.a_new = gm1 * (m * u_now / gm1 + e_res) / (m * std::pow(hot.density, gm1));
  p.promote = e_res > p.e_prom && p.a_new > hot.entropy;
  return p;
}

FeedbackModule::FeedbackModule(const ModuleSetup& s)
    : units_(s.units),
      eps_c_(s.params.get_double("FeedbackEpsilonC")),
      eps_r_(s.params.get_double("FeedbackEpsilonR")),
      eps_h_(std::max(0.0, 1.0 - eps_c_ - eps_r_)),
      e_sn_(s.units.energy_from_erg(s.params.get_double("EnergyPerSN"))),
      courant_(s.params.get_double("CourantFac")),
      n_ngb_(int(std::lround(s.params.get_double("DesNumNgb")))) {
  // eps^m = eps / (eps_c + eps_h) (physics.md §7)
  metal_hot_ = eps_r_ < 1.0 ? eps_h_ / (eps_h_ + eps_c_) : 0.0;
  // The phase thresholds come from the star-formation thresholds (S06 §2.2.1).
  u_cold_max_ = s.units.gas_u(2.0 * s.params.get_double("StarFormationTemperatureThreshold"));
  rho_cold_min_ = 0.1 * s.params.get_double("StarFormationDensityThreshold") / s.units.density_to_cgs(1.0);
  ParticleStore& store = s.particles;
  store.add<double>(kReservoir, Family::Gas);
  store.add<std::uint8_t>(kFlag, Family::Gas);
  store.add<std::uint32_t>(kCount, Family::Gas);
  auto& last = store.add<double>(kLastPromotion, Family::Gas);
  std::fill(last.begin(), last.end(), -1.0);
  auto& heated = store.add<double>(kHeatedAt, Family::Gas);
  std::fill(heated.begin(), heated.end(), -std::numeric_limits<double>::infinity());
  on_store_changed(store);
}

void FeedbackModule::on_store_changed(ParticleStore& store) {
  reservoir_ = &store.get<double>(kReservoir);
  flag_ = &store.get<std::uint8_t>(kFlag);
  count_ = &store.get<std::uint32_t>(kCount);
  last_promotion_ = &store.get<double>(kLastPromotion);
  heated_at_ = &store.get<double>(kHeatedAt);
  store_ = &store;
}

std::string FeedbackModule::summary() const {
  std::ostringstream o;
  o << "feedback: eps_c = " << eps_c_ << ", eps_r = " << eps_r_ << ", eps_h = " << eps_h_
    << ", E_SN = " << e_sn_ << " (internal); cold phase u < " << u_cold_max_ << " and rho > " << rho_cold_min_ << "; "
    << n_ngb_ << " neighbours per phase, h_hot <= " << kHotCap << " h_cold; metals "
    << (metals_by_phase() ? "split as the energy" : "by one kernel over all gas (eps_r = 1)");
  return o.str();
}

bool FeedbackModule::is_cold(double entropy, double density) const {
  return density > rho_cold_min_ && sph::u_from_entropy(entropy, density, constants::gamma) < u_cold_max_;
}

Split FeedbackModule::split(double n_sn) const {
  const double e = n_sn * e_sn_;
  Split s;
  s.radiated = eps_r_ * e;
  s.cold = eps_c_ * e;
  s.hot = e - s.radiated - s.cold;  // exactly what is left, so that the shares sum to E
  if (s.hot < 0) s.hot = 0;
  return s;
}

void FeedbackModule::book_event(double n_snii, double n_snia, const Split& s, double lost) {
  n_snii_ += n_snii;
  n_snia_ += n_snia;
  e_snii_ += n_snii * e_sn_;
  e_snia_ += n_snia * e_sn_;
  radiated_ += s.radiated;
  hot_ += s.hot;
  to_reservoirs_ += s.cold;
  lost_ += lost;
}

std::vector<Handover> FeedbackModule::take_reservoirs(ParticleStore& store, std::span<const std::size_t> parent,
                                                      std::span<const double> star_mass) {
  std::vector<Handover> out;
  for (std::size_t k = 0; k < parent.size(); ++k) {
    const std::size_t i = parent[k];
    double& e = (*reservoir_)[i];
    if (!(e > 0)) continue;
    const double f = std::min(1.0, star_mass[k] / store.mass()[i]);
    Handover h;
    h.gas_id = store.id()[i];
    h.pos = store.pos()[i];
    h.energy = f * e;
    e -= h.energy;
    out.push_back(h);
  }
  return out;
}

void FeedbackModule::release_promoted(std::size_t i, double t) {
  promoted_ += std::exchange((*reservoir_)[i], 0.0);
  promotions_ += 1;
  promoted_mass_ += store_->mass()[i];
  (*count_)[i] += 1;
  (*last_promotion_)[i] = t;
  (*heated_at_)[i] = t;
}

// A particle heated now steps no further than the Courant time of its new
// sound speed (its stored signal velocity is from before the heating).
double FeedbackModule::timestep_limit(const ParticleStore& store, std::size_t i) const {
  if (i >= store.n_gas() || (*heated_at_)[i] != time_) return std::numeric_limits<double>::infinity();
  const double c = store.get<double>(sph::field::sound_speed)[i];
  return sph::courant_timestep(store.get<double>(sph::field::hsml)[i], 2.0 * c, courant_);
}

std::vector<OutputField> FeedbackModule::output_fields() const {
  constexpr unsigned kGas = 1u;
  return {
      {kReservoir, Family::Gas, kGas, MemType::Double, DiskType::F64, 0, 1, 2, 0, -1, UnitKind::Code, "erg",
       "SN energy accumulated by a cold particle and not yet released (pending promotion); total energy, not specific",
       "feedback"},
      {kFlag, Family::Gas, kGas, MemType::U8, DiskType::U8, 0, 0, 0, 0, 0, UnitKind::None, "dimensionless",
       "1 if the particle was promoted cold -> hot since the previous snapshot", "feedback"},
      {kCount, Family::Gas, kGas, MemType::U32, DiskType::U32, 0, 0, 0, 0, 0, UnitKind::None, "dimensionless",
       "cumulative number of promotions", "feedback"},
      {kLastPromotion, Family::Gas, kGas, MemType::Double, DiskType::F32, 1, 0, -1, 0, -1, UnitKind::Time, "s",
       "code time of the last promotion, -1 if never", "feedback"},
  };
}

// The flag covers the interval since the previous snapshot.
void FeedbackModule::prepare_output(ParticleStore& store) {
  for (std::size_t i = 0; i < store.n_gas(); ++i)
    (*flag_)[i] = (*last_promotion_)[i] >= 0 && (*last_promotion_)[i] > previous_snapshot_;
  previous_snapshot_ = time_;
}

double FeedbackModule::reservoir_total() const {
  double e = 0;
  for (double x : *reservoir_) e += x;
  return e;
}

std::vector<LogColumn> FeedbackModule::energy_columns() const {
  return {{"feedback_injected", "energy", [this] { return injected(); }},
          {"feedback_reservoirs", "energy", [this] { return reservoir_total(); }}};
}

std::vector<LogColumn> FeedbackModule::step_columns() const {
  const double erg = units_.energy_cgs() / units_.hubble;
  return {
      {"n_snii", "count", [this] { return n_snii_; }},
      {"n_snia", "count", [this] { return n_snia_; }},
      {"E_snii", "energy", [this] { return e_snii_; }},
      {"E_snia", "energy", [this] { return e_snia_; }},
      {"E_radiated", "energy", [this] { return radiated_; }},
      {"E_hot", "energy", [this] { return hot_; }},
      {"E_to_reservoirs", "energy", [this] { return to_reservoirs_; }},
      {"E_lost_no_gas", "energy", [this] { return lost_; }},
      {"E_promoted", "energy", [this] { return promoted_; }},
      {"E_promotion_heating", "energy", [this] { return promotion_heating_; }},
      {"E_noise", "energy", [this] { return noise_; }},
      {"E_sf_passed", "energy", [this] { return sf_passed_; }},
      {"E_sf_lost", "energy", [this] { return sf_lost_; }},
      {"E_reservoir_total", "energy", [this] { return reservoir_total(); }},
      {"promotions", "count", [this] { return promotions_; }},
      {"promoted_mass", "mass", [this] { return promoted_mass_; }},
      {"E_sn_erg", "erg", [this, erg] { return (e_snii_ + e_snia_) * erg; }},
  };
}

std::vector<std::string> FeedbackModule::final_report() const {
  std::vector<std::string> w;
  const double e_sn = e_snii_ + e_snia_;
  if (e_sn > 0 && noise_ > 1e-3 * e_sn) {
    std::ostringstream o;
    o << "feedback: " << noise_ / e_sn << " of the supernova energy was thermalised as phase noise (reservoirs of "
      << "particles that turned hot without promotion; S06 expect ~1e-5)";
    w.push_back(o.str());
  }
  if (lost_ > 0) {
    std::ostringstream o;
    o << "feedback: " << lost_ / e_sn << " of the supernova energy found no gas of either phase within reach";
    w.push_back(o.str());
  }
  return w;
}

}  // namespace mpsph::feedback
