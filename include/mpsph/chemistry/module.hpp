#pragma once
// Chemical enrichment as a physics module (ChemistryOn 1; physics.md §7):
// every gas particle and star carries the mass fractions of 12 species
// (species.hpp). A star returns mass and metals in two events: its Type II
// supernovae in the step it is born (instantaneous recycling, WW95 yields of
// its birth metallicity, Salpeter IMF 8-40 Msun) and its Type Ia supernovae
// (0.3 x N_II, W7 yields) once a delay drawn at birth, uniform in
// [ChemistrySNIaDelayMin, ChemistrySNIaDelayMax] Gyr, has passed. The ejecta
// (all species, with the star's velocity) go to the star's gas neighbours
// with kernel weights; the star keeps its birth composition. Gas metallicity
// (Metallicity = 1 - X - Y) is what cooling reads.
//
// The module computes events and applies deposits to one gas particle at a
// time; the Simulation finds the neighbours and routes deposits to the rank
// that owns each gas particle (Simulation::enrich, docs/mpi.md).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mpsph/chemistry/species.hpp"
#include "mpsph/chemistry/yields.hpp"
#include "mpsph/core/archive.hpp"
#include "mpsph/core/module.hpp"

namespace mpsph::chemistry {

ModuleKind module_kind();

// What one star returns in one step. Trivially copyable: it travels between ranks.
struct Event {
  std::uint64_t star_id = 0;
  Vec3 pos{}, vel{};
  Composition ejecta{};  // mass per species (code units)
  double n_snii = 0, n_snia = 0;
};

class ChemistryModule final : public Module {
 public:
  explicit ChemistryModule(const ModuleSetup& setup);

  // New stars [first, first + parent.size()) were made from gas particles
  // `parent` (still in the store): they inherit the composition and get
  // their SNIa time.
  void birth(ParticleStore& store, std::size_t first, std::span<const std::size_t> parent, double t);
  // The events of this rank's stars now: SNII of the stars born this step
  // ([born_first, store end)) and SNIa of active stars whose delay has
  // passed. The ejecta leave the stars here.
  std::vector<Event> release(ParticleStore& store, std::size_t born_first, std::span<const std::size_t> active,
                             double t);
  // Gas particle i receives `dm` (mass per species) moving with velocity v:
  // mass, composition and momentum are updated; u is kept.
  void receive(ParticleStore& store, std::size_t i, const Composition& dm, const Vec3& v);
  // Sums over this rank's events (energy, counts, metals) for the logs.
  void book(const Event& e);

  std::string name() const override { return "chemistry"; }
  std::pair<std::string, std::string> config() const override { return {"CHEMISTRY", "ww95-w7-12species"}; }
  std::string summary() const override;
  std::vector<OutputField> output_fields() const override;
  double timestep_limit(const ParticleStore& store, std::size_t i) const override;
  std::vector<LogColumn> energy_columns() const override;
  std::vector<LogColumn> step_columns() const override;
  void on_store_changed(ParticleStore& store) override;
  void save_state(ArchiveWriter& a, const std::string& prefix) const override { each_state(*this, ArchiveSave{a, prefix}); }
  void load_state(const ArchiveReader& a, const std::string& prefix) override { each_state(*this, ArchiveLoad{a, prefix}); }

  const Yields& yields() const { return yields_; }
  // Net mass produced per species on this rank so far (ejecta minus what the stars were made of).
  const Composition& produced() const { return produced_; }
  // Code energy of one supernova (EnergyPerSN, h folded in).
  double supernova_energy() const { return e_sn_; }
  // Neighbours that share a star's ejecta (DesNumNgb).
  int neighbours() const { return n_ngb_; }

 private:
  // The running totals and clocks a checkpoint carries (columns travel with the store).
  template <class Self, class F>
  static void each_state(Self& m, F&& f) {
    f("time", m.time_);
    f("snii_step", m.snii_step_);
    f("snia_step", m.snia_step_);
    f("energy_step", m.energy_step_);
    f("energy_total", m.energy_total_);
    f("produced", m.produced_);
  }
  Composition gas_composition(std::size_t i) const;  // mass fractions
  void set_gas_composition(std::size_t i, const Composition& x);

  Yields yields_;
  Units units_;
  double e_sn_;
  double delay_min_, delay_max_;  // code time
  std::uint64_t seed_;
  int n_ngb_;
  double msun_per_mass_;  // Msun per code mass unit (h folded in)
  // columns (re-resolved in on_store_changed)
  std::array<std::vector<double>*, kNumSpecies> gas_x_{}, star_x_{};
  std::vector<double>* gas_z_ = nullptr;
  std::vector<double>* star_z_ = nullptr;
  std::vector<double>* snia_time_ = nullptr;  // code time, < 0 once released
  std::vector<double>* star_m0_ = nullptr;    // InitialMass
  ParticleStore* store_ = nullptr;
  double time_ = 0.0;  // of the last release() (for the SNIa timestep limit)
  // this rank's totals: this step's events, the run's energy and metals
  double snii_step_ = 0, snia_step_ = 0, energy_step_ = 0;
  double energy_total_ = 0;
  Composition produced_{};  // net mass produced per species (ejecta minus what the star was made of)
};

}  // namespace mpsph::chemistry
