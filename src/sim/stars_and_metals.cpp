// Star formation in the step (physics.md §6): the star-formation module
// chooses which gas makes stars, the Simulation changes the particle store,
// and the chemistry and feedback modules take what the new stars inherit
// (composition, SNIa time) and what the parents pass on (reservoirs, handed
// to their cold neighbours in supernovae.cpp).

#include <algorithm>
#include <cmath>

#include "mpsph/core/error.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/sph.hpp"

namespace mpsph::sim {

void Simulation::form_stars() {
  if (!starform_) return;
  {
    ScopedTimer timer(timers_, area_of(starform_));
    const std::vector<starform::Spawn> spawns = starform_->choose(*this);
    if (!comm_.any(!spawns.empty())) return;
    force_pairs_.invalidate();  // (the gas changes: the limiter searches its neighbours again)
    std::vector<std::size_t> parent(spawns.size()), whole;
    const auto& a = store_.get<double>(sph::field::entropy);
    const auto& rho = store_.get<double>(sph::field::density);
    for (std::size_t k = 0; k < spawns.size(); ++k) {
      parent[k] = spawns[k].gas;
      if (spawns[k].whole) whole.push_back(spawns[k].gas);
      // (a star copies its parent's velocity and place: only the thermal energy leaves)
      mass_exchange_energy_ -= spawns[k].mass * sph::u_from_entropy(a[spawns[k].gas], rho[spawns[k].gas], sph_.gamma);
    }
    // The new stars copy their parents (position, velocity, step), so they are
    // active now and open their first step with the others.
    if (feedback_) {
      // (before the store changes: the parents pass on their reservoirs' share)
      std::vector<double> star_mass(spawns.size());
      for (std::size_t k = 0; k < spawns.size(); ++k) star_mass[k] = spawns[k].mass;
      for (const auto& h : feedback_->take_reservoirs(store_, parent, star_mass)) handovers_.push_back(h);
    }
    const std::size_t first = store_.append_stars(parent);
    starform_->initialise_stars(store_, first, spawns, time());
    if (chemistry_) chemistry_->birth(store_, first, parent, time());
    for (const starform::Spawn& sp : spawns)
      if (!sp.whole) store_.mass()[sp.gas] -= sp.mass;
    store_.remove(whole);
    on_store_changed();
    born_first_ = store_.size() - spawns.size();
    find_active();
  }
  // New trees over the changed store (timed as "tree"); no exchange between
  // ranks here, so the newborn stay where born_first_ says.
  build_tree(/*store_permuted=*/true, /*may_exchange=*/false);
}

}  // namespace mpsph::sim
