#include "mpsph/chemistry/module.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/rng.hpp"

namespace mpsph::chemistry {

namespace {

constexpr std::uint64_t kStream = 0x1a;  // the random stream of SNIa delays
// How late an SNIa may come, as a fraction of the shortest delay.
constexpr double kSniaResolution = 1e-2;
// The nine species yt and pynbody know inside ElementAbundance (docs/snapshot-format.md §8.5).
constexpr bool core_element(int s) { return s != species::S && s != species::Ca && s != species::Other; }

std::string dataset(int s) {
  return std::string(core_element(s) ? "ElementAbundance/" : "ElementAbundanceExtra/") +
         std::string(kNames[std::size_t(s)]);
}
std::string star_column(int s) { return "Star" + dataset(s); }

void declare(ParameterRegistry& r) {
  using namespace param;
  r.add(flag("ChemistryOn", "0", "SNII and SNIa enrichment, 12 species (physics.md section 7)", "chemistry"));
  r.add(text("YieldTableDir", ParamType::Path, std::string(""),
             "folder of the yield tables (empty: the data/yields of this source tree)", "chemistry"));
  r.add(dbl("ChemistrySNIaDelayMin", std::string("0.1"), 0, 1e3, "Gyr",
            "shortest SNIa delay after a star's birth (physical)", "chemistry"));
  r.add(dbl("ChemistrySNIaDelayMax", std::string("1.0"), 0, 1e3, "Gyr",
            "longest SNIa delay; each star draws one delay uniformly in [min, max]", "chemistry"));
  r.add(dbl("EnergyPerSN", std::string("1e51"), 0, 1e60, "erg", "energy of one supernova (SNII or SNIa)",
            "chemistry"));
  r.add(integer("ChemistrySeed", "2", 0, 1e18, "seed of the SNIa delays", "chemistry"));
}

std::unique_ptr<Module> create(const ModuleSetup& s) {
  if (!s.params.get_bool("ChemistryOn")) return nullptr;
  if (s.particles.n_gas() == 0) throw Error(s.params.source() + ": ChemistryOn: the ICs hold no gas to enrich");
  if (s.params.get_double("ChemistrySNIaDelayMax") < s.params.get_double("ChemistrySNIaDelayMin"))
    throw Error(s.params.source() + ": ChemistrySNIaDelayMax: must not be below ChemistrySNIaDelayMin");
  return std::make_unique<ChemistryModule>(s);
}

Yields load_yields(const ParameterSet& p) {
  std::filesystem::path dir = p.get_string("YieldTableDir");
  if (dir.empty()) dir = std::filesystem::path(MPSPH_DATA_DIR) / "yields";
  return Yields::load(dir);
}

}  // namespace

ModuleKind module_kind() { return {"chemistry", &declare, &create}; }

ChemistryModule::ChemistryModule(const ModuleSetup& s)
    : yields_(load_yields(s.params)),
      units_(s.units),
      e_sn_(s.units.energy_from_erg(s.params.get_double("EnergyPerSN"))),
      seed_(std::uint64_t(s.params.get_int("ChemistrySeed"))),
      n_ngb_(int(std::lround(s.params.get_double("DesNumNgb")))),
      msun_per_mass_(s.units.mass_to_g(1.0) / constants::solar_mass_g) {
  const double code_per_gyr = constants::seconds_per_gyr / s.units.time_to_s(1.0);
  delay_min_ = s.params.get_double("ChemistrySNIaDelayMin") * code_per_gyr;
  delay_max_ = s.params.get_double("ChemistrySNIaDelayMax") * code_per_gyr;
  ParticleStore& store = s.particles;
  // Initial gas: primordial H/He scaled to 1 - Z, metals in the solar (AG89)
  // pattern scaled to the particle's Z (the ICs' Metallicity or
  // InitialMetallicity), "Other" taking what the tracked metals leave.
  const bool had_z = store.has("Metallicity");
  auto& z = store.add<double>("Metallicity", Family::Gas);
  if (!had_z) std::fill(z.begin(), z.end(), s.params.get_double("InitialMetallicity"));
  for (int k = 0; k < kNumSpecies; ++k) {
    store.add<double>(dataset(k), Family::Gas);
    store.add<double>(star_column(k), Family::Star);
  }
  store.add<double>("StarMetallicity", Family::Star);
  store.add<double>("SNIaTime", Family::Star);
  store.add<double>("InitialMass", Family::Star);
  on_store_changed(store);
  // Stars of the ICs (old disc and bulge) make no supernovae (physics.md §10.2).
  std::fill(snia_time_->begin(), snia_time_->end(), -1.0);
  const Composition& sun = yields_.solar_mass_fractions();
  const double z_sun = yields_.solar_metallicity();
  for (std::size_t i = 0; i < store.n_gas(); ++i) {
    Composition x = primordial_composition(1.0 - z[i]);
    double tracked = 0;
    for (int k = species::C; k < species::Other; ++k) {
      x[std::size_t(k)] = z[i] * sun[std::size_t(k)] / z_sun;
      tracked += x[std::size_t(k)];
    }
    x[species::Other] = std::max(0.0, z[i] - tracked);
    set_gas_composition(i, x);
  }
}

void ChemistryModule::on_store_changed(ParticleStore& store) {
  for (int k = 0; k < kNumSpecies; ++k) {
    gas_x_[std::size_t(k)] = &store.get<double>(dataset(k));
    star_x_[std::size_t(k)] = &store.get<double>(star_column(k));
  }
  gas_z_ = &store.get<double>("Metallicity");
  star_z_ = &store.get<double>("StarMetallicity");
  snia_time_ = &store.get<double>("SNIaTime");
  star_m0_ = &store.get<double>("InitialMass");
  store_ = &store;
}

Composition ChemistryModule::gas_composition(std::size_t i) const {
  Composition x;
  for (int k = 0; k < kNumSpecies; ++k) x[std::size_t(k)] = (*gas_x_[std::size_t(k)])[i];
  return x;
}

void ChemistryModule::set_gas_composition(std::size_t i, const Composition& x) {
  for (int k = 0; k < kNumSpecies; ++k) (*gas_x_[std::size_t(k)])[i] = x[std::size_t(k)];
  (*gas_z_)[i] = metal_mass(x);
}

std::string ChemistryModule::summary() const {
  std::ostringstream o;
  o << "chemistry: 12 species, SNII " << yields_.snii_per_msun() << " and SNIa " << yields_.snia_per_msun()
    << " per Msun formed, SNIa delay in [" << delay_min_ << ", " << delay_max_ << "] code time, ejecta to "
    << n_ngb_ << " gas neighbours";
  return o.str();
}

void ChemistryModule::birth(ParticleStore& store, std::size_t first, std::span<const std::size_t> parent, double t) {
  const std::size_t s0 = store.star_begin();
  for (std::size_t k = 0; k < parent.size(); ++k) {
    const std::size_t j = first + k - s0;
    const Composition x = gas_composition(parent[k]);
    for (int e = 0; e < kNumSpecies; ++e) (*star_x_[std::size_t(e)])[j] = x[std::size_t(e)];
    (*star_z_)[j] = (*gas_z_)[parent[k]];
    const double u = uniform01(seed_, store.id()[first + k], 0, kStream);
    (*snia_time_)[j] = t + delay_min_ + u * (delay_max_ - delay_min_);
  }
}

std::vector<Event> ChemistryModule::release(ParticleStore& store, std::size_t born_first,
                                            std::span<const std::size_t> active, double t) {
  time_ = t;
  snii_step_ = snia_step_ = energy_step_ = 0;
  const std::size_t s0 = store.star_begin();
  std::vector<Event> out;
  // Star i returns per_mass x its initial mass of every species; it keeps its
  // birth composition, so the net production of species k is
  // ejecta_k - (total ejecta) x X_star,k (zero summed over k).
  auto emit = [&](std::size_t i, const Composition& per_mass, double snii_per_msun, double snia_per_msun) {
    const std::size_t j = i - s0;
    const double m0 = (*star_m0_)[j];
    Event e;
    e.star_id = store.id()[i];
    e.pos = store.pos()[i];
    e.vel = store.vel()[i];
    double total = 0;
    for (int k = 0; k < kNumSpecies; ++k) {
      e.ejecta[std::size_t(k)] = per_mass[std::size_t(k)] * m0;
      total += e.ejecta[std::size_t(k)];
    }
    for (int k = 0; k < kNumSpecies; ++k)
      produced_[std::size_t(k)] += e.ejecta[std::size_t(k)] - total * (*star_x_[std::size_t(k)])[j];
    e.n_snii = snii_per_msun * m0 * msun_per_mass_;
    e.n_snia = snia_per_msun * m0 * msun_per_mass_;
    store.mass()[i] -= total;
    book(e);
    out.push_back(e);
  };
  for (std::size_t i = born_first; i < store.size(); ++i)
    emit(i, yields_.snii_ejecta_per_msun((*star_z_)[i - s0]), yields_.snii_per_msun(), 0.0);
  const Composition snia = yields_.snia_ejecta_per_msun();
  for (const std::size_t i : active) {
    if (i < s0) continue;
    double& t_ia = (*snia_time_)[i - s0];
    if (t_ia < 0 || t < t_ia) continue;
    t_ia = -1.0;  // released
    emit(i, snia, 0.0, yields_.snia_per_msun());
  }
  return out;
}

void ChemistryModule::book(const Event& e) {
  snii_step_ += e.n_snii;
  snia_step_ += e.n_snia;
  energy_step_ += (e.n_snii + e.n_snia) * e_sn_;
  energy_total_ += (e.n_snii + e.n_snia) * e_sn_;
}

void ChemistryModule::receive(ParticleStore& store, std::size_t i, const Composition& dm, const Vec3& v) {
  const double m = store.mass()[i];
  double dm_total = 0;
  for (double x : dm) dm_total += x;
  const double m_new = m + dm_total;
  Composition x = gas_composition(i);
  for (int k = 0; k < kNumSpecies; ++k) x[std::size_t(k)] = (m * x[std::size_t(k)] + dm[std::size_t(k)]) / m_new;
  set_gas_composition(i, x);
  // momentum conserved; the ejecta bring no heat, so u (and at fixed density A) is kept
  auto& vel = store.vel()[i];
  for (int k = 0; k < 3; ++k) vel[k] = (m * vel[k] + dm_total * v[k]) / m_new;
  if (store.has("PredictedVelocity")) {
    auto& vp = store.get<Vec3>("PredictedVelocity")[i];
    for (int k = 0; k < 3; ++k) vp[k] = (m * vp[k] + dm_total * v[k]) / m_new;
  }
  store.mass()[i] = m_new;
}

std::vector<OutputField> ChemistryModule::output_fields() const {
  constexpr unsigned kGas = 1u, kStar = 1u << 4;
  std::vector<OutputField> f;
  for (int k = 0; k < kNumSpecies; ++k) {
    const std::string what = "mass fraction of " + std::string(kNames[std::size_t(k)]) +
                             (k == species::Other ? " (metals not tracked by name)" : "");
    f.push_back({dataset(k), Family::Gas, kGas, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0, UnitKind::None,
                 "dimensionless", what, "chemistry"});
    f.push_back({dataset(k), Family::Star, kStar, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0, UnitKind::None,
                 "dimensionless", what + " at birth", "chemistry", star_column(k)});
  }
  f.push_back({"SNIaTime", Family::Star, kStar, MemType::Double, DiskType::F32, 1, 0, -1, 0, -1, UnitKind::Time, "s",
               "time of the star's SNIa event in code units (-1: released)", "chemistry"});
  return f;
}

// A star with its SNIa ahead steps no further than that time, down to a
// hundredth of the shortest delay: the event comes at the first step end at
// or after its time, at most that much late (1 Myr for the 0.1 Gyr default).
double ChemistryModule::timestep_limit(const ParticleStore& store, std::size_t i) const {
  if (i < store.star_begin()) return std::numeric_limits<double>::infinity();
  const double t_ia = (*snia_time_)[i - store.star_begin()];
  if (t_ia < 0) return std::numeric_limits<double>::infinity();
  const double resolution = kSniaResolution * (delay_min_ > 0 ? delay_min_ : delay_max_ > 0 ? delay_max_ : 1.0);
  return std::max(t_ia - time_, resolution);
}

std::vector<LogColumn> ChemistryModule::energy_columns() const {
  return {{"sn_energy_produced", "energy", [this] { return energy_total_; }}};
}

std::vector<LogColumn> ChemistryModule::step_columns() const {
  const double erg_per_energy = units_.energy_cgs() / units_.hubble;
  std::vector<LogColumn> c = {
      {"snii_events", "count", [this] { return snii_step_; }},
      {"snia_events", "count", [this] { return snia_step_; }},
      {"sn_energy_erg", "erg", [this, erg_per_energy] { return energy_step_ * erg_per_energy; }},
  };
  for (int k = 0; k < kNumSpecies; ++k)
    c.push_back({"produced_" + std::string(kSymbols[std::size_t(k)]), "mass",
                 [this, k] { return produced_[std::size_t(k)]; }});
  return c;
}

}  // namespace mpsph::chemistry
