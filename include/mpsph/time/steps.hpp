#pragma once
// Step bookkeeping on top of timeline.hpp: which particles are active, the
// next synchronisation tick, the GADGET synchronisation rule, kick intervals
// and the kick/drift factors. Free functions on the per-particle columns the
// Simulation owns: `bin` (uint8, step 2^bin ticks) and `t_begin` (tick at
// which the current step began; always a multiple of 2^bin).
//
// Intended call sequence of one step (sim/):
//   t_next = next_sync(bin, t_begin);
//   drift every particle: x += v * drift_factor(seg, t_now, t_next)  (gas: predicted v, A, rho, h)
//   t_now = t_next;  active_set(bin, t_begin, t_now, active);
//   rebuild the tree; forces for `active` -> a_i, |a_grav,i| (the next a_old)
//   for each active i:
//     wanted  = bin_for_timestep(min(dt_gravity(eta, eps_i, |a_i|, dt_max), dt_hydro_i), seg)
//     nb      = synchronised_bin(bin[i], wanted, t_now)
//     k       = kick_interval(t_begin[i], bin[i], t_now, nb)    // closing + opening half-kick
//     v_i    += a_i * kick_factor(seg, k.from, k.to);   bin[i] = nb;   t_begin[i] = t_now
//   progress line: bin_summary(bin, t_begin, t_now)
// At the very start pass bin_old = kNoStep: the kick is only the opening half [0, step/2].
// All kick and drift lengths come from kick_factor/drift_factor, so comoving
// integration (integrals of da/(a^3 H), da/(a^2 H)) replaces them here only.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mpsph/time/timeline.hpp"

namespace mpsph::time {

inline constexpr int kNoStep = -1;  // bin_old of a particle that has had no step yet

inline Tick step_of(int bin) { return bin < 0 ? 0 : bin_ticks(bin); }
inline bool is_active(int bin, Tick t_begin, Tick t_now) { return t_begin + step_of(bin) == t_now; }

// min(dt_max, sqrt(2 eta eps / |a|)), eps the Plummer-equivalent softening;
// |a| = 0 gives dt_max. Throws mpsph::Error on eta, eps or dt_max <= 0 or a
// non-finite |a|.
double dt_gravity(double eta, double eps, double acc, double dt_max);

// GADGET-2 synchronisation (physics.md §3.3): shrinking is always allowed;
// enlarging to `wanted` only if t_now is a multiple of its step, otherwise
// the old bin is kept. old_bin == kNoStep: the largest bin <= wanted whose
// step divides t_now. Throws if wanted is outside [0, kMaxBin].
int synchronised_bin(int old_bin, int wanted_bin, Tick t_now);

struct KickInterval {
  Tick from, to;
};
// From the midpoint of the step that ends at t_now to the midpoint of the new one.
inline KickInterval kick_interval(Tick t_begin_old, int bin_old, Tick t_now, int bin_new) {
  return {t_begin_old + step_of(bin_old) / 2, t_now + step_of(bin_new) / 2};
}

// dt to use in x += v dt / v += a dt between ticks t0 and t1 (t1 < t0 allowed: undoing a kick).
inline double drift_factor(const Segment& seg, Tick t0, Tick t1) { return seg.interval(t0, t1); }
inline double kick_factor(const Segment& seg, Tick t0, Tick t1) { return seg.interval(t0, t1); }

// The arithmetic of waking a particle (physics.md §3.5). Its step
// [t_begin, t_begin + 2^old_bin] is running at t_now and must shrink to
// 2^new_bin: the step is restarted at the last point t_b' of the finer grid
// before t_now, as if the particle had taken steps of 2^new_bin from
// t_begin with its stored acceleration a (and dA/dt):
//   v += a * kick,  A_mid += dA/dt * kick,  x += a * drift;
// its predicted v and A at t_now are then v + a since_mid, A_mid + dA/dt
// since_mid. If the restarted step ends at t_now (ends_now), the particle is
// active now and takes the normal force/kick/timestep path at t_now.
struct WakePlan {
  Tick new_begin = 0;
  bool ends_now = false;
  double kick = 0.0, drift = 0.0, since_mid = 0.0;
};
// Requires t_begin < t_now < t_begin + 2^old_bin and 0 <= new_bin < old_bin.
WakePlan plan_wake(const Segment& seg, Tick t_begin, int old_bin, int new_bin, Tick t_now);

// Smallest step end over all particles; throws on an empty set or mismatched spans.
Tick next_sync(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin);

// Indices of the particles whose step ends at t_now (out is overwritten).
void active_set(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin, Tick t_now,
                std::vector<std::size_t>& out);

// "bins 22:10 21:300* 20:1234*": count per occupied bin, largest step first,
// * marks bins active at t_now.
std::string bin_summary(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin, Tick t_now);

}  // namespace mpsph::time
