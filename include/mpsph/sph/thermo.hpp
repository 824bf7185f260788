#pragma once
// Equation of state in terms of the entropic function A = P / rho^gamma
// (physics.md §2.3), and the per-particle quantities derived from it.

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsph/core/particles.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/params.hpp"

namespace mpsph::sph {

inline double pressure_from_entropy(double a, double rho, double gamma) { return a * std::pow(rho, gamma); }
inline double entropy_from_u(double u, double rho, double gamma) {
  return (gamma - 1.0) * u / std::pow(rho, gamma - 1.0);
}
inline double u_from_entropy(double a, double rho, double gamma) {
  return a * std::pow(rho, gamma - 1.0) / (gamma - 1.0);
}
inline double balsara_factor(double div_v, double curl_v, double c, double h, double eps) {
  const double d = std::abs(div_v);
  const double denom = d + curl_v + eps * c / h;
  return denom > 0.0 ? d / denom : 0.0;
}

// What follows from a gas particle's A, rho, H, div v and |curl v|.
struct GasThermo {
  double pressure, sound, u, balsara;
};

// Gas particle i's GasThermo. Throws mpsph::Error naming the particle if A or
// rho is not positive and finite.
GasThermo thermodynamics_of(const GasState& g, const Params& p, std::size_t i);

class ThermoOnRead;

// t into gas particle i's Pressure, SoundSpeed, InternalEnergy and BalsaraFactor.
inline void store_thermodynamics(const GasState& g, std::size_t i, const GasThermo& t) {
  g.pressure[i] = t.pressure;
  g.sound[i] = t.sound;
  g.u[i] = t.u;
  g.balsara[i] = t.balsara;
}

// For each listed gas particle: P, c, u and the Balsara factor
// (thermodynamics_of) into its columns; with `on_read` (which must bind
// `store`), also marked as computed in its current epoch.
void update_thermodynamics(ParticleStore& store, const Params& p, std::span<const std::size_t> gas,
                           const ThermoOnRead* on_read = nullptr);

// P, c, u and the Balsara factor of gas computed when the SPH loops first read
// them after a drift, so that a step computes them for the active particles
// and their neighbours only, not for every gas particle (docs/performance.md,
// issue 19 item 3). The drift starts a new epoch; each gas particle carries
// the epoch its columns were computed in (the ThermoEpoch column, which moves
// with the store). A read of a particle of an older epoch computes its values
// from its present A, rho, H, div v and |curl v|, which the drift predicted
// and nothing changes before its first read (the loops' targets are brought
// up to date before any thread changes them), so the values are those the
// drift would have computed for every particle. Reads may come from several
// threads: the first to claim the particle stores the values; operator()
// gives the others their own copy of the same values, ensure() makes them
// wait for the stored ones.
class ThermoOnRead {
 public:
  static constexpr std::uint32_t kComputing = 0xffffffffu;  // a thread is storing the values

  // epoch: the current one, never 0 (the column starts at 0, "never computed")
  // and never kComputing. The store must not be resized or reordered while
  // this is in use.
  ThermoOnRead(ParticleStore& store, const Params& p, std::uint32_t epoch);

  // Particle j's values in this epoch, computed and stored if they were not.
  GasThermo operator()(std::size_t j) const {
    const std::atomic_ref<std::uint32_t> stamp(stamp_[j]);
    std::uint32_t seen = stamp.load(std::memory_order_acquire);
    if (seen == epoch_) return {g_.pressure[j], g_.sound[j], g_.u[j], g_.balsara[j]};
    const GasThermo t = thermodynamics_of(g_, p_, j);
    if (seen != kComputing && stamp.compare_exchange_strong(seen, kComputing, std::memory_order_acquire)) {
      store_thermodynamics(g_, j, t);
      stamp.store(epoch_, std::memory_order_release);
    }
    return t;
  }
  // Makes the columns of the n particles j[0..n) this epoch's, computing
  // those that are not (waiting for a thread that is), so that plain reads
  // of them are safe on every thread: a loop's reads then need no check of
  // their own.
  void ensure(std::size_t j) const {
    const std::atomic_ref<std::uint32_t> stamp(stamp_[j]);
    std::uint32_t seen = stamp.load(std::memory_order_acquire);
    while (seen != epoch_) {
      if (seen == kComputing) {
        seen = stamp.load(std::memory_order_acquire);
      } else if (stamp.compare_exchange_weak(seen, kComputing, std::memory_order_acquire)) {
        compute_claimed(j, seen);
        return;
      }
    }
  }
  void ensure(const std::uint32_t* j, std::size_t n) const {
    for (std::size_t k = 0; k < n; ++k) ensure(j[k]);
  }
  // Marks j's columns as computed in this epoch (update_thermodynamics has written them).
  void mark(std::size_t j) const { std::atomic_ref<std::uint32_t>(stamp_[j]).store(epoch_, std::memory_order_release); }
  std::uint32_t epoch() const { return epoch_; }
  void set_epoch(std::uint32_t epoch);
  // Whether this still binds `store` (same gas count and position array: a
  // reorder or resize moves or shrinks them).
  bool binds(const ParticleStore& store) const { return g_.n == store.n_gas() && g_.pos == store.pos().data(); }
  const GasState& gas() const { return g_; }

 private:
  // Stores j's values and stamps them (j was claimed from epoch `before`,
  // which a failure puts back, so that no other thread waits for ever).
  void compute_claimed(std::size_t j, std::uint32_t before) const;
  GasState g_;
  Params p_;
  std::uint32_t* stamp_;
  std::uint32_t epoch_;
};

// Start-up conversion (physics.md §2.3): A = (gamma-1) u / rho^(gamma-1) from
// the InternalEnergy column and a density already computed, then
// update_thermodynamics. Throws mpsph::Error naming the particle (ID, index,
// value) if u is zero, negative or not finite.
void entropy_from_internal_energy(ParticleStore& store, const Params& p, std::span<const std::size_t> gas);

// All gas indices 0..n_gas-1 (the "everyone active" list).
std::vector<std::size_t> all_gas(const ParticleStore& store);

}  // namespace mpsph::sph
