#pragma once
// Radiative cooling as a physics module (CoolingOn 1; physics.md §5): the
// template of the module contract (core/module.hpp).
//
// When a gas particle's step closes, the isochoric implicit solve removes
// what it radiated over the time it actually advanced since it was last
// cooled (CoolingSince), at its end-of-step density. Applied after the
// hydrodynamics of that interval, the result is never below the 10^4 K floor
// and never negative however long the step, so no cap is needed; and a step
// cut short by a wake-up is cooled for exactly the part it took.

#include <memory>
#include <vector>

#include "mpsph/cooling/cooling.hpp"
#include "mpsph/cooling/tables.hpp"
#include "mpsph/core/module.hpp"

namespace mpsph::cooling {

ModuleKind module_kind();

class CoolingModule final : public Module {
 public:
  explicit CoolingModule(const ModuleSetup& setup);

  // The step's entry point: cools every active gas particle over the time
  // since it was last cooled, through RunAccess::add_thermal_energy.
  void cool_closed_steps(RunAccess& run);

  std::string name() const override { return "cooling"; }
  std::pair<std::string, std::string> config() const override { return {"COOLING", "sutherland-dopita-1993"}; }
  std::string summary() const override;
  std::vector<OutputField> output_fields() const override;
  void prepare_output(ParticleStore& store) override;
  double timestep_limit(const ParticleStore& store, std::size_t i) const override;
  void on_store_changed(ParticleStore& store) override;
  std::vector<std::string> final_report() const override;

  const Cooling& cooling() const { return *cooling_; }

 private:
  std::unique_ptr<CoolingTables> tables_;
  std::unique_ptr<Cooling> cooling_;
  double gamma_;
  double dt_factor_;     // CoolingTimestepFactor (0: no cooling-time criterion)
  bool output_tcool_;
  // Columns, resolved once (the store's columns never move in memory).
  std::vector<double>* entropy_ = nullptr;
  std::vector<double>* density_ = nullptr;
  std::vector<double>* metallicity_ = nullptr;
  std::vector<double>* since_ = nullptr;  // code time up to which each gas particle has been cooled
  std::vector<double>* mass_ = nullptr;
};

}  // namespace mpsph::cooling
