#include "mpsph/cooling/module.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "mpsph/core/constants.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/thermo.hpp"

namespace mpsph::cooling {

namespace {

constexpr const char* kSince = "CoolingSince";

void declare(ParameterRegistry& r) {
  using namespace param;
  r.add(flag("CoolingOn", "0", "radiative cooling (Sutherland & Dopita 1993 CIE tables, none below 1e4 K)", "cooling"));
  r.add(text("CoolingTableDir", ParamType::Path, std::string(""),
             "folder of the SD93 tables (empty: the data/cooling/sd93 of this source tree)", "cooling"));
  r.add(dbl("CoolingTimestepFactor", std::string("0"), 0, 1e300, "",
            "if > 0, limit dt to this fraction of the cooling time (GADGET: off)", "cooling"));
  r.add(dbl("InitialMetallicity", std::string("0"), 0, 1, "",
            "metal mass fraction Z of gas whose ICs carry no Metallicity", "cooling"));
  r.add(flag("OutputCoolingTime", "0", "write CoolingTime into snapshots", "cooling"));
}

std::unique_ptr<Module> create(const ModuleSetup& s) {
  if (!s.params.get_bool("CoolingOn")) return nullptr;
  if (s.particles.n_gas() == 0) throw Error(s.params.source() + ": CoolingOn: the ICs hold no gas to cool");
  return std::make_unique<CoolingModule>(s);
}

}  // namespace

ModuleKind module_kind() { return {"cooling", &declare, &create}; }

CoolingModule::CoolingModule(const ModuleSetup& s)
    : gamma_(constants::gamma),
      dt_factor_(s.params.get_double("CoolingTimestepFactor")),
      output_tcool_(s.params.get_bool("OutputCoolingTime")) {
  std::filesystem::path dir = s.params.get_string("CoolingTableDir");
  if (dir.empty()) dir = std::filesystem::path(MPSPH_DATA_DIR) / "cooling" / "sd93";
  tables_ = std::make_unique<CoolingTables>(CoolingTables::load(dir));
  cooling_ = std::make_unique<Cooling>(*tables_, s.units, [](const std::string& w) { log::warn(w); });
  ParticleStore& store = s.particles;
  if (!store.has("Metallicity")) {
    auto& z = store.add<double>("Metallicity", Family::Gas);
    std::fill(z.begin(), z.end(), s.params.get_double("InitialMetallicity"));
  }
  store.add<double>("ElectronAbundance", Family::Gas);
  if (output_tcool_) store.add<double>("CoolingTime", Family::Gas);
  auto& since = store.add<double>(kSince, Family::Gas);
  std::fill(since.begin(), since.end(), s.params.get_double("TimeBegin"));
  on_store_changed(store);
}

void CoolingModule::on_store_changed(ParticleStore& store) {
  sph::bind_gas(store);
  entropy_ = &store.get<double>(sph::field::entropy);
  density_ = &store.get<double>(sph::field::density);
  metallicity_ = &store.get<double>("Metallicity");
  since_ = &store.get<double>(kSince);
  mass_ = &store.mass();
}

std::string CoolingModule::summary() const {
  return "cooling: Sutherland & Dopita (1993) CIE, implicit over each closed step, floor u(1e4 K) = " +
         std::to_string(cooling_->u_floor()) + (dt_factor_ > 0 ? ", dt <= " + std::to_string(dt_factor_) + " t_cool" : "");
}

void CoolingModule::cool_closed_steps(RunAccess& run) {
  const double t = run.time();
  const auto& a = *entropy_;
  const auto& rho = *density_;
  const auto& z = *metallicity_;
  auto& since = *since_;
  double radiated = 0.0;
  for (const std::size_t i : run.active_gas()) {
    const double dt = t - since[i];
    since[i] = t;
    if (!(dt > 0)) continue;
    const double u = sph::u_from_entropy(a[i], rho[i], gamma_);
    const double loss = u - cooling_->cool(u, rho[i], dt, z[i]);
    if (!(loss > 0)) continue;
    const double m = (*mass_)[i];
    run.add_thermal_energy(i, -m * loss);
    radiated += m * loss;
  }
  run.book_radiated(radiated);
}

std::vector<OutputField> CoolingModule::output_fields() const {
  constexpr unsigned kGas = 1u;
  return {
      {"ElectronAbundance", Family::Gas, kGas, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0, UnitKind::None,
       "dimensionless", "electron number density relative to hydrogen (SD93 table at the particle's T and Z)",
       "cooling"},
      {"CoolingTime", Family::Gas, kGas, MemType::Double, DiskType::F32, 1, 0, -1, 0, -1, UnitKind::Code, "s",
       "radiative cooling time at output", "cooling"},
  };
}

// The table's own ionisation state at each particle's temperature.
void CoolingModule::prepare_output(ParticleStore& store) {
  const auto& a = *entropy_;
  const auto& rho = *density_;
  const auto& z = *metallicity_;
  auto& ne = store.get<double>("ElectronAbundance");
  double* tcool = output_tcool_ ? store.get<double>("CoolingTime").data() : nullptr;
  for (std::size_t i = 0; i < store.n_gas(); ++i) {
    const double u = sph::u_from_entropy(a[i], rho[i], gamma_);
    const double logt = std::clamp(std::log10(cooling_->temperature(u)), CoolingTables::log_t_min,
                                   CoolingTables::log_t_max);
    const double feh = std::clamp(Cooling::feh_from_metallicity(z[i]), CoolingTables::feh_nodes.front(),
                                  CoolingTables::feh_nodes.back());
    ne[i] = tables_->ne_over_nh(logt, feh);
    if (tcool) tcool[i] = std::min(cooling_->cooling_time(u, rho[i], z[i]), 1e30);
  }
}

double CoolingModule::timestep_limit(const ParticleStore& store, std::size_t i) const {
  if (dt_factor_ <= 0 || i >= store.n_gas()) return std::numeric_limits<double>::infinity();
  const double u = sph::u_from_entropy((*entropy_)[i], (*density_)[i], gamma_);
  return cooling_->timestep_limit(u, (*density_)[i], (*metallicity_)[i], dt_factor_);
}

std::vector<std::string> CoolingModule::final_report() const {
  if (cooling_->clamped_count() == 0) return {};
  return {"cooling: " + std::to_string(cooling_->clamped_count()) +
          " cooling calls had a metallicity outside the tables and were clamped to the nearest table"};
}

}  // namespace mpsph::cooling
