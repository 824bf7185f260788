#pragma once
// Hydro time-step criteria: Courant condition (physics.md §2.7) and the
// neighbour scan for the Saitoh & Makino (2009) limiter (physics.md §3.5).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/core/threads.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/neighbours.hpp"
#include "mpsph/sph/pair_lists.hpp"
#include "mpsph/sph/params.hpp"
#include "mpsph/sph/step_lengths.hpp"

namespace mpsph::sph {

// dt = 2 C H / v_sig,max (H is the full support, hence the 2). Infinite if
// the particle had no signal (no neighbours): other criteria then decide.
inline double courant_timestep(double h, double vsig_max, double courant) {
  return vsig_max > 0.0 ? 2.0 * courant * h / vsig_max : std::numeric_limits<double>::infinity();
}

// Courant step of each listed gas particle into out[k] (out.size() == gas.size()).
void courant_timesteps(const ParticleStore& store, const Params& p, std::span<const std::size_t> gas,
                       std::span<double> out);

struct LimiterResult {
  // Per entry of `active`: smallest step among its hydro neighbours (pairs
  // r < max(H_i, H_j) that exchange forces: decoupled pairs are not
  // neighbours here), +inf if it has none.
  std::vector<double> min_neighbour_dt;
  // Gas indices (sorted, unique) of inactive neighbours whose step exceeds
  // factor x the (limited) step of an active neighbour: wake them.
  std::vector<std::size_t> wake;
  // Per entry of `wake`: the step it must take, factor x the (limited) step
  // of the smallest-step active neighbour that woke it.
  std::vector<double> wake_dt;
  std::vector<double> dt;      // per entry of `active`: its step, capped
  std::size_t n_limited = 0;  // active particles whose step was reduced
};

// Flags the limiter keeps per gas particle, held between calls so that a
// call costs O(active + woken) rather than O(N_gas): every entry is back to
// zero when a call returns (resized, and so O(N_gas), only when the gas count
// changes).
struct LimiterScratch {
  std::vector<std::uint8_t> is_active;
  std::vector<double> woken;  // 0: not woken; else the step to take
  std::vector<std::size_t> touched;
};

// dt_gas[j]: step of every gas particle; for active ones the newly chosen
// step (already rounded to the time-bin grid). Each active particle's step is
// capped at factor x its neighbours' smallest step, reading neighbours' steps
// as they were on entry (so the result does not depend on the order of
// `active`); the capped step of active[k] is res.dt[k]. Steps on the
// power-of-two grid stay on the grid for factor = 4 (two bins). Then the wake
// list is built against the capped steps.
// `pairs`: the force loop's pairs (pair_lists.hpp); used when they serve
// `active`, which spares the search and gives the same neighbours.
// With decoupling, pairs that either partner ignores exchange no force, so
// no signal: they neither limit nor wake each other (a hot particle whose
// kernel spans the galaxy because it ignores the cold gas would otherwise
// hold every particle in it to 4x its step).
template <NeighbourFinder Finder, PairExclusion Excl = NoExclusion>
LimiterResult limit_timesteps(ParticleStore& store, const Finder& finder, std::span<const std::size_t> active,
                              StepLengths dt_gas, double factor = 4.0, const Excl& excluded = {},
                              const PairLists* pairs = nullptr, LimiterScratch* scratch = nullptr) {
  const GasState g = bind_gas(store);
  if (dt_gas.size() != g.n) throw Error("SPH limiter: step-length array does not match the gas count");
  for (const std::size_t i : active)
    if (i >= g.n) throw Error("SPH limiter: active index " + std::to_string(i) + " is not a gas particle");
  LimiterScratch local;
  LimiterScratch& w = scratch ? *scratch : local;
  if (w.is_active.size() != g.n) {
    w.is_active.assign(g.n, 0);
    w.woken.assign(g.n, 0.0);
  }
  std::vector<std::uint8_t>& is_active = w.is_active;
  std::vector<double>& woken = w.woken;
  for (const std::size_t i : active) is_active[i] = 1;
  LimiterResult res;
  res.min_neighbour_dt.assign(active.size(), std::numeric_limits<double>::infinity());
  res.dt.resize(active.size());
  for (std::size_t k = 0; k < active.size(); ++k) res.dt[k] = dt_gas[active[k]];

  // The first sweep runs on several threads (each target writes its own
  // entries); the wake-ups, which write to neighbours, follow in target order.
  // The neighbours come from the force loop's pairs when they serve these
  // targets, else from a search.
  const bool listed = pairs && pairs->serve(active);
  const auto in_pair = [&](std::size_t i, std::size_t j, double r2) {
    const double hmax = std::max(g.hsml[i], g.hsml[j]);
    if (!(j < g.n && j != i && r2 < hmax * hmax)) return false;
    if constexpr (Excl::enabled) return !excluded(i, j) && !excluded(j, i);
    return true;
  };
  const auto for_each_neighbour = [&](const auto& near, std::size_t k, auto&& f) {
    const std::size_t i = active[k];
    if (listed) {
      for (const std::uint32_t j : pairs->of(k)) f(std::size_t(j));
      return;
    }
    near.for_each_pair_candidate(g.pos[i], g.hsml[i], [&](auto jj, const Vec3&, double r2) {
      const auto j = static_cast<std::size_t>(jj);
      if (j < g.n && in_pair(i, j, r2)) f(j);
    });
  };
  std::atomic<std::size_t> n_limited{0};
  std::vector<std::uint8_t> may_wake(active.size(), 0);
  const auto first_sweep = [&](const auto& near, const std::size_t k) {
    double dt_min = std::numeric_limits<double>::infinity();
    double max_inactive = 0.0;
    for_each_neighbour(near, k, [&](std::size_t j) {
      dt_min = std::min(dt_min, dt_gas[j]);
      if (!is_active[j]) max_inactive = std::max(max_inactive, dt_gas[j]);
    });
    res.min_neighbour_dt[k] = dt_min;
    if (res.dt[k] > factor * dt_min) {
      res.dt[k] = factor * dt_min;
      ++n_limited;
    }
    // A second sweep only when some inactive neighbour's step is long
    // enough to need waking (rare), known from the first sweep.
    may_wake[k] = max_inactive > factor * res.dt[k];
  };
  if (listed)
    parallel_for(active.size(), [] { return 0; }, [&](int, std::size_t k) { first_sweep(finder, k); });
  else
    visit_gas_targets(finder, g, active, true, /*threads=*/true, first_sweep);
  res.n_limited = n_limited;
  w.touched.clear();
  for (std::size_t k = 0; k < active.size(); ++k) {
    if (!may_wake[k]) continue;
    const double wake_above = factor * res.dt[k];
    for_each_neighbour(finder, k, [&](std::size_t j) {
      if (is_active[j] || !(dt_gas[j] > wake_above)) return;
      if (woken[j] == 0.0) w.touched.push_back(j);
      woken[j] = woken[j] > 0.0 ? std::min(woken[j], wake_above) : wake_above;
    });
  }
  std::sort(w.touched.begin(), w.touched.end());
  for (const std::size_t j : w.touched) {
    if (!(woken[j] > 0.0)) continue;
    res.wake.push_back(j);
    res.wake_dt.push_back(woken[j]);
    woken[j] = 0.0;
  }
  for (const std::size_t i : active) is_active[i] = 0;
  return res;
}

// The same with one step per gas particle, capped in place (tests).
template <NeighbourFinder Finder, PairExclusion Excl = NoExclusion>
LimiterResult limit_timesteps(ParticleStore& store, const Finder& finder, std::span<const std::size_t> active,
                              std::span<double> dt_gas, double factor = 4.0, const Excl& excluded = {},
                              const PairLists* pairs = nullptr) {
  LimiterResult res = limit_timesteps(store, finder, active, StepLengths(std::span<const double>(dt_gas)), factor,
                                      excluded, pairs);
  for (std::size_t k = 0; k < active.size(); ++k) dt_gas[active[k]] = res.dt[k];
  return res;
}

}  // namespace mpsph::sph
