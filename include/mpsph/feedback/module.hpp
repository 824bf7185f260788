#pragma once
// Supernova energy feedback as a physics module (FeedbackOn 1; S06 §2.2.1,
// eqs 5-6, footnote 3; physics.md §8): the energy of each star's supernovae
// (the chemistry module's events) is split three ways. A fraction eps_r is
// radiated at once; eps_h is thermalised in the star's hot-phase neighbours;
// eps_c goes into the *reservoirs* of its cold-phase neighbours (cold: T <
// 2 T* and rho > 0.1 rho*), where it waits until the particle can be
// promoted to the hot phase: when the reservoir exceeds the energy needed to
// bring the particle, at constant pressure, to the state of its local hot
// environment (eq. 5) and the entropy it would reach exceeds the
// environment's (eq. 6), the reservoir is dumped and the particle takes the
// entropy of that environment. Metals follow the same split.
//
// The module owns the reservoirs, the phase test, the split, the promotion
// rule and the ledger (feedback.txt); the Simulation finds the neighbours
// and applies the deposits to the gas it owns (src/sim/supernovae.cpp,
// docs/mpi.md).

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/module.hpp"

namespace mpsph::feedback {

ModuleKind module_kind();

// Internal gas column: time of the particle's last hot deposit, noise reset
// or promotion (-inf: never).
inline constexpr const char* kHeatedAtField = "FeedbackHeatedAt";

// A cold particle's hot environment (physics.md §8.3): the neighbours that
// are decoupled from it, and the arithmetic means of their A and rho.
struct HotEnvironment {
  int count = 0;
  double entropy = 0.0;
  double density = 0.0;
};

// Eqs 5 and 6 for a particle of mass m, entropy A and density rho holding
// reservoir E_res: E_prom = gamma/(gamma-1) m (A_hot rho_hot^(gamma-1) - A rho^(gamma-1)),
// A_new = (gamma-1)(U + E_res) / (m rho_hot^(gamma-1)); promote iff the hot
// environment has at least `min_count` members, E_res > E_prom and A_new > A_hot.
struct Promotion {
  double e_prom = 0.0;
  double a_new = 0.0;
  bool promote = false;
};
Promotion promotion_test(double m, double a, double rho, double e_res, const HotEnvironment& hot, double gamma,
                         int min_count);

// Energy taken from a gas particle's reservoir when it forms a star, to be
// passed on to its cold neighbours (physics.md §6). Trivially copyable.
struct Handover {
  std::uint64_t gas_id = 0;  // the parent (excluded from its own receivers)
  Vec3 pos{};
  double energy = 0.0;
};

// The three shares of one event's energy, and the metal fractions.
struct Split {
  double radiated = 0.0, hot = 0.0, cold = 0.0;
};

class FeedbackModule final : public Module {
 public:
  explicit FeedbackModule(const ModuleSetup& setup);

  // --- phases (physics.md §8.1), from a gas particle's A and rho
  bool is_cold(double entropy, double density) const;
  // --- the split of an event with n_sn supernovae
  Split split(double n_sn) const;
  // Metals by phase (eps_h^m = eps_h / (eps_h + eps_c)); false when eps_r = 1,
  // and the ejecta take the single-kernel path of the runs without feedback.
  bool metals_by_phase() const { return eps_r_ < 1.0; }
  double metal_fraction_hot() const { return metal_hot_; }
  int neighbours() const { return n_ngb_; }
  double hot_cap() const { return kHotCap; }  // h_hot <= hot_cap x h_cold
  static constexpr double kHotCap = 10.0;
  // Hot environment of a promotion: at least this many members, searched
  // out to this many smoothing lengths.
  static constexpr int kMinHot = 5;
  static constexpr double kHotSearch = 10.0;

  // --- the ledger of one event batch (this rank's events; the Simulation
  // books each event on the rank that owns its star)
  // `s` as deposited: a phase without members passes its share to the
  // other; `lost` is what found neither.
  void book_event(double n_snii, double n_snia, const Split& s, double lost);

  // --- reservoirs
  double reservoir(std::size_t i) const { return (*reservoir_)[i]; }
  void add_to_reservoir(std::size_t i, double e) { (*reservoir_)[i] += e; }
  void book_handover(double passed, double lost) {
    sf_passed_ += passed;
    sf_lost_ += lost;
  }
  // At star formation, before the store changes: the parents' reservoir
  // share (m*/m_i, or all of it for a whole conversion) leaves them.
  std::vector<Handover> take_reservoirs(ParticleStore& store, std::span<const std::size_t> parent,
                                        std::span<const double> star_mass);
  // The reservoir of particle i is released: by promotion (`promoted`, with
  // the thermal energy the particle actually gained after its density was
  // renewed booked later by book_promotion_heating) or as noise.
  void release_promoted(std::size_t i, double t);
  void release_noise(std::size_t i) { noise_ += std::exchange((*reservoir_)[i], 0.0); }
  void book_promotion_heating(double du) { promotion_heating_ += du; }
  double energy_per_sn() const { return e_sn_; }
  // Marks gas particle i as heated at time t (its step is limited by its new sound speed).
  void mark_heated(std::size_t i, double t) { (*heated_at_)[i] = t; }
  void set_time(double t) { time_ = t; }

  // --- the contract
  std::string name() const override { return "feedback"; }
  std::pair<std::string, std::string> config() const override { return {"FEEDBACK", "s06-two-phase"}; }
  std::string summary() const override;
  std::vector<OutputField> output_fields() const override;
  void prepare_output(ParticleStore& store) override;
  double timestep_limit(const ParticleStore& store, std::size_t i) const override;
  std::vector<LogColumn> energy_columns() const override;
  std::vector<LogColumn> step_columns() const override;
  std::string step_log() const override { return "feedback.txt"; }
  void on_store_changed(ParticleStore& store) override;
  void save_state(ArchiveWriter& a, const std::string& prefix) const override { each_state(*this, ArchiveSave{a, prefix}); }
  void load_state(const ArchiveReader& a, const std::string& prefix) override { each_state(*this, ArchiveLoad{a, prefix}); }
  std::vector<std::string> final_report() const override;

  // The energy the module has put into the gas's thermal energy so far
  // (hot deposits, promotions after the density renewal, noise).
  double injected() const { return hot_ + promotion_heating_ + noise_; }

 private:
  // The running totals and clocks a checkpoint carries (columns travel with the store).
  template <class Self, class F>
  static void each_state(Self& m, F&& f) {
    f("time", m.time_);
    f("previous_snapshot", m.previous_snapshot_);
    f("n_snii", m.n_snii_);
    f("n_snia", m.n_snia_);
    f("e_snii", m.e_snii_);
    f("e_snia", m.e_snia_);
    f("radiated", m.radiated_);
    f("hot", m.hot_);
    f("to_reservoirs", m.to_reservoirs_);
    f("lost", m.lost_);
    f("promoted", m.promoted_);
    f("promotion_heating", m.promotion_heating_);
    f("noise", m.noise_);
    f("sf_passed", m.sf_passed_);
    f("sf_lost", m.sf_lost_);
    f("promotions", m.promotions_);
    f("promoted_mass", m.promoted_mass_);
  }
  Units units_;
  double eps_c_, eps_r_, eps_h_, metal_hot_;
  double e_sn_;              // code energy of one supernova
  double u_cold_max_;        // u(2 T*)
  double rho_cold_min_;      // 0.1 rho*
  double courant_;
  int n_ngb_;
  double time_ = 0.0;
  double previous_snapshot_ = -std::numeric_limits<double>::infinity();
  double reservoir_total() const;  // this rank's
  std::vector<double>* reservoir_ = nullptr;
  std::vector<std::uint8_t>* flag_ = nullptr;
  std::vector<std::uint32_t>* count_ = nullptr;
  std::vector<double>* last_promotion_ = nullptr;
  std::vector<double>* heated_at_ = nullptr;
  const ParticleStore* store_ = nullptr;
  // the ledger, cumulative, this rank (physics.md §8.4)
  double n_snii_ = 0, n_snia_ = 0, e_snii_ = 0, e_snia_ = 0;
  double radiated_ = 0, hot_ = 0, to_reservoirs_ = 0;
  double lost_ = 0;  // no gas of either phase within reach
  double promoted_ = 0, promotion_heating_ = 0, noise_ = 0, sf_passed_ = 0, sf_lost_ = 0;
  double promotions_ = 0, promoted_mass_ = 0;
};

}  // namespace mpsph::feedback
