#pragma once
// Star formation as a physics module (StarFormationOn 1; physics.md §6,
// S06 §2.2.2 and eq. 7): cold dense gas (rho > rho*, T < T*, optionally a
// convergent flow) forms stars at the rate c rho / tau_dyn, stochastically:
// when a gas particle's step closes, it spawns a star of mass m0 / N_g with
// probability p = (m / m*) [1 - exp(-c dt / tau_dyn)], dt being the time it
// advanced since its last check, and turns into a star as a whole when it
// has less than 1.5 m* left. The random number depends only on (seed,
// particle ID, time), so results do not depend on the rank count or the
// loop order.
//
// The module decides; the Simulation changes the particle store
// (Simulation::form_stars), then the module fills the new stars' columns.

#include <cstdint>
#include <memory>
#include <vector>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/module.hpp"

namespace mpsph::starform {

ModuleKind module_kind();

// One star to make from gas particle `gas`.
struct Spawn {
  std::size_t gas;
  double mass;          // the star's mass
  bool whole;           // the gas particle becomes the star
  std::uint64_t id;     // the star's particle ID
};

class StarFormationModule final : public Module {
 public:
  explicit StarFormationModule(const ModuleSetup& setup);

  // For every gas particle whose step closes now. Spawns are in gas-index order.
  std::vector<Spawn> choose(RunAccess& run);
  // Fills the star columns of the new stars [first, first + spawns.size()),
  // made in the order of `spawns`.
  void initialise_stars(ParticleStore& store, std::size_t first, const std::vector<Spawn>& spawns, double t);

  std::string name() const override { return "starformation"; }
  std::pair<std::string, std::string> config() const override { return {"STARFORMATION", "stochastic-s06"}; }
  std::string summary() const override;
  void prepare_output(ParticleStore& store) override;
  void on_store_changed(ParticleStore& store) override;
  void save_state(ArchiveWriter& a, const std::string& prefix) const override { each_state(*this, ArchiveSave{a, prefix}); }
  void load_state(const ArchiveReader& a, const std::string& prefix) override { each_state(*this, ArchiveLoad{a, prefix}); }
  std::vector<LogColumn> step_columns() const override;

  // c rho / tau_dyn per unit mass if gas particle i may form stars now, else 0.
  double specific_rate(std::size_t i) const;
  // The eligibility thresholds in internal units.
  double density_threshold() const { return rho_star_; }
  double u_threshold() const { return u_star_; }

 private:
  // The running totals and clocks a checkpoint carries (columns travel with the store).
  template <class Self, class F>
  static void each_state(Self& m, F&& f) {
    f("formed_step", m.formed_step_);
    f("formed_total", m.formed_total_);
    f("step_dt", m.step_dt_);
    f("last_time", m.last_time_);
    f("spawned_step", m.spawned_step_);
    f("spawned_total", m.spawned_total_);
  }
  const Units units_;
  double rho_star_, u_star_;  // internal units
  double efficiency_;
  int generations_;
  bool convergent_flow_;
  std::uint64_t seed_;
  double star_mass_;      // m0 / N_g, m0 the ICs' mean gas particle mass
  double four_pi_g_;
  std::uint64_t id_stride_;  // spawned star k of gas ID p gets ID p + k * id_stride_
  // column handles (re-resolved in on_store_changed)
  std::vector<double>* entropy_ = nullptr;
  std::vector<double>* density_ = nullptr;
  std::vector<double>* div_v_ = nullptr;
  std::vector<double>* since_ = nullptr;
  std::vector<std::uint32_t>* spawned_ = nullptr;
  const ParticleStore* store_ = nullptr;
  // this step's and the run's totals (this rank), for sfr.txt
  double formed_step_ = 0.0, formed_total_ = 0.0, step_dt_ = 0.0, last_time_;
  std::uint64_t spawned_step_ = 0, spawned_total_ = 0;
};

}  // namespace mpsph::starform
