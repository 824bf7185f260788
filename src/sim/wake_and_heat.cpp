// The one way to change a gas particle's thermal energy and the one way to
// wake a particle: used by the limiter, cooling, and (later) supernova
// heating and promotion, so that the entropy, the mid-step entropy the kicks
// advance and the drift's predictions never disagree.

#include <cmath>
#include <limits>

#include "mpsph/core/error.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/time/steps.hpp"

namespace mpsph::sim {

// dU at the particle's current density is dA = (gamma-1) dU / (m rho^(gamma-1)).
// A is the predicted entropy at the current time and A_mid the step's
// midpoint value that the drift predicts from (A = A_mid + dA/dt (t - t_mid)),
// so adding dA to both keeps every later prediction consistent.
void Simulation::add_thermal_energy(std::size_t i, double dU) {
  if (i >= store_.n_gas()) throw Error("add_thermal_energy: particle index " + std::to_string(i) + " is not gas");
  auto& a = *col_.entropy;
  auto& a_mid = *col_.entropy_mid;
  const double rho = (*col_.density)[i];
  const double da = (sph_.gamma - 1.0) * dU / (store_.mass()[i] * std::pow(rho, sph_.gamma - 1.0));
  if (!(a[i] + da > 0) || !(a_mid[i] + da > 0))
    fail("particle ID " + std::to_string(store_.id()[i]) + ": a thermal energy change of " + std::to_string(dU) +
         " would make its entropy non-positive (A = " + std::to_string(a[i]) + ", rho = " + std::to_string(rho) + ")");
  a[i] += da;
  a_mid[i] += da;
  const std::size_t one[1] = {i};
  const sph::ThermoOnRead* on_read = thermo_on_read();
  sph::update_thermodynamics(store_, sph_, one, on_read);
}

void Simulation::wake(std::size_t j, double max_step) {
  const int b = time::bin_for_timestep(max_step * (1 + 1e-12), seg_);
  if (b < 0) fail("particle ID " + std::to_string(store_.id()[j]) + " woken to a step below the timeline's resolution");
  if (wake_into_bin(j, b)) {
    woken_now_.push_back(j);
    woken_cap_.push_back(b);
  }
}

bool Simulation::wake_into_bin(std::size_t j, int new_bin) {
  const int old_bin = (*bin_)[j];
  const time::Tick tb = (*ti_begin_)[j];
  if (new_bin >= old_bin || tb == ti_now_ || tb + time::bin_ticks(old_bin) == ti_now_) return false;
  const time::WakePlan w = time::plan_wake(seg_, tb, old_bin, new_bin, ti_now_);
  const Vec3& acc = (*col_.acc)[j];
  auto& v = store_.vel()[j];
  auto& x = store_.pos()[j];
  for (int k = 0; k < 3; ++k) {
    v[k] += acc[k] * w.kick;
    x[k] += acc[k] * w.drift;
    if (box_size_ > 0) x[k] -= box_size_ * std::floor(x[k] / box_size_);
  }
  if (hydro_on_ && j < store_.n_gas()) {
    // Its pressure and sound speed stay those of the drift until its
    // density is renewed, as for every other particle: fixed before A moves.
    if (const sph::ThermoOnRead* on_read = thermo_on_read()) (*on_read)(j);
    auto& a_mid = (*col_.entropy_mid)[j];
    const double dadt = (*col_.entropy_rate)[j];
    // (the kicks' entropy safety: a kick may at most halve A)
    a_mid = std::max(a_mid + dadt * w.kick, 0.5 * a_mid);
    (*col_.entropy)[j] = std::max(a_mid + dadt * w.since_mid, 0.5 * a_mid);
    for (int k = 0; k < 3; ++k) (*col_.vpred)[j][k] = v[k] + acc[k] * w.since_mid;
  }
  (*bin_)[j] = std::uint8_t(new_bin);
  (*ti_begin_)[j] = w.new_begin;
  ++n_woken_;
  return w.ends_now;
}

}  // namespace mpsph::sim
