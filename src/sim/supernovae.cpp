// The supernovae of the step (physics.md §7, §8): the chemistry module's
// events (SNII of the stars born this step, SNIa of stars whose delay has
// passed) and, with feedback, the reservoirs handed on by gas that formed
// stars, scattered onto gas neighbours; then the promotions and noise
// resets of cold particles with reservoirs.
//
// Written for distributed memory (docs/mpi.md): each rank releases the
// events of its own stars; every rank receives every event (there are few)
// and, in star-ID order, finds its neighbours in the gas it can see and
// applies the deposits to the gas it owns. Neighbour sets, phases and
// weights are read from the state before any deposit of the step, and
// wake-ups wait until every deposit is done, so the result does not depend
// on the rank count or on the order in which ranks work. Promotion
// decisions read the deposited state of the neighbours (shared first), and
// are all taken before any is applied.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "mpsph/core/error.hpp"
#include "mpsph/domain/collectives.hpp"
#include "mpsph/sim/hydro_calls.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/kernel.hpp"
#include "mpsph/sph/sph.hpp"

namespace mpsph::sim {

namespace {

// Every rank's records, on every rank, sorted by `key`.
template <class T, class Key>
std::vector<T> gather_all(std::vector<T> mine, const Comm& comm, Key key) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (comm.size() > 1) {
    const auto all = domain::gather_bytes(std::as_bytes(std::span(mine)), comm, true);
    mine.resize(all.size() / sizeof(T));
    if (!mine.empty()) std::memcpy(mine.data(), all.data(), all.size());
  }
  std::sort(mine.begin(), mine.end(), [&](const T& a, const T& b) { return key(a) < key(b); });
  return mine;
}

struct Near {
  double r2;
  std::uint64_t id;
  std::size_t j;
};
bool nearer(const Near& a, const Near& b) { return a.r2 < b.r2 || (a.r2 == b.r2 && a.id < b.id); }

// Kernel weights over `near`, which holds the `n` nearest of a set (sorted
// by distance) and possibly more: h reaches to the next member, or to
// `h_full` when the set has no more than n members inside it.
KernelSet kernel_set(std::vector<Near>& near, std::size_t n, double h_full) {
  KernelSet k;
  if (near.empty()) return k;
  std::sort(near.begin(), near.end(), nearer);
  k.h = near.size() > n ? std::sqrt(near[n].r2) : h_full;
  near.resize(std::min(n, near.size()));
  std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.id < b.id; });
  double sum = 0;
  for (const Near& q : near) sum += sph::kernel::w(std::sqrt(q.r2), k.h);
  for (const Near& q : near) {
    // (all members exactly at h: equal shares)
    const double w = sum > 0 ? sph::kernel::w(std::sqrt(q.r2), k.h) / sum : 1.0 / double(near.size());
    k.members.push_back({q.j, w});
  }
  return k;
}

}  // namespace

// The `want` nearest gas particles (ties by ID); the kernel reaches to the
// next one, so each of them gets a positive weight.
KernelSet Simulation::nearest_gas(const Vec3& pos, std::size_t want) const {
  const ParticleStore& s = const_cast<Simulation*>(this)->ws();
  const std::size_t n_gas = s.n_gas();
  std::vector<Near> near;
  double r = std::max(eps_type_[0], 1e-3);
  const double r_max = box_size_ > 0 ? 0.49 * box_size_ : std::numeric_limits<double>::infinity();
  for (;;) {
    near.clear();
    gas_tree_.for_each_in_sphere(pos, r, [&](std::size_t j, const Vec3&, double r2) {
      if (j < n_gas) near.push_back({r2, s.id()[j], j});
    });
    if (near.size() > want || near.size() == n_gas || r >= r_max) break;
    r = std::min(1.5 * r, r_max);
  }
  double far = 0;
  for (const Near& q : near) far = std::max(far, q.r2);
  return kernel_set(near, want, 1.01 * std::sqrt(far) + 1e-12);
}

// The star's cold and hot neighbours (physics.md §8.1): each phase's
// DesNumNgb nearest, the cold search reaching at most the largest gas
// smoothing length, the hot one at most kHotCap x h_cold. Gas particle
// `exclude` (an ID) takes no part.
PhaseSets Simulation::phase_neighbours(const Vec3& pos, std::uint64_t exclude, double r_cap,
                                                   bool want_hot) const {
  const ParticleStore& s = const_cast<Simulation*>(this)->ws();
  const auto& a = s.get<double>(sph::field::entropy);
  const auto& rho = s.get<double>(sph::field::density);
  const std::size_t want = std::size_t(feedback_->neighbours());
  const double r_box = box_size_ > 0 ? 0.49 * box_size_ : std::numeric_limits<double>::infinity();
  std::vector<Near> cold, hot;
  double r = std::min(std::max(eps_type_[0], 1e-3), r_cap);
  for (;;) {
    cold.clear();
    hot.clear();
    std::size_t seen = 0;
    gas_tree_.for_each_in_sphere(pos, r, [&](std::size_t j, const Vec3&, double r2) {
      if (j >= s.n_gas() || s.id()[j] == exclude) return;
      ++seen;
      if (!feedback_->is_cold(a[j], rho[j])) hot.push_back({r2, s.id()[j], j});
      else if (r2 < r_cap * r_cap) cold.push_back({r2, s.id()[j], j});
    });
    const bool all = seen + (exclude ? 1 : 0) >= s.n_gas();
    const bool cold_done = cold.size() > want || r >= r_cap || all;
    double h_cold = r_cap;
    if (cold_done && cold.size() > want) {
      std::nth_element(cold.begin(), cold.begin() + std::ptrdiff_t(want), cold.end(), nearer);
      h_cold = std::sqrt(cold[want].r2);
    }
    const double hot_cap = std::min(feedback::FeedbackModule::kHotCap * h_cold, r_box);
    const bool hot_done = !want_hot || hot.size() > want || r >= hot_cap || all;
    if ((cold_done && hot_done) || r >= r_box) {
      PhaseSets p;
      p.cold = kernel_set(cold, want, r_cap);
      // h_hot <= kHotCap h_cold: fewer hot members when the cap binds.
      hot.erase(std::remove_if(hot.begin(), hot.end(), [&](const Near& q) { return q.r2 >= hot_cap * hot_cap; }),
                hot.end());
      if (want_hot) p.hot = kernel_set(hot, want, hot_cap);
      return p;
    }
    r = std::min(1.5 * r, std::max(r_cap, hot_cap));
  }
}

void Simulation::supernovae() {
  if (!chemistry_) return;
  std::vector<chemistry::Event> events;
  {
    ScopedTimer timer(timers_, area_of(chemistry_));
    events = gather_all(chemistry_->release(store_, born_first_, active_, time()), comm_,
                        [](const chemistry::Event& e) { return e.star_id; });
  }
  born_first_ = store_.size();
  if (!feedback_) {
    if (events.empty()) return;
    ScopedTimer timer(timers_, area_of(chemistry_));
    if (ws().n_gas() == 0) fail("chemistry: a star released ejecta but no gas is left to receive them");
    for (const chemistry::Event& e : events) deposit_metals(nearest_gas(e.pos, std::size_t(chemistry_->neighbours())), e, 1.0);
    // Masses moved from stars to gas: the gravity tree's moments must be
    // rebuilt, not refitted, at the next step.
    trees_built_ = false;
    return;
  }
  ScopedTimer timer(timers_, area_of(feedback_));
  feedback_->set_time(time());
  const std::vector<feedback::Handover> handovers =
      gather_all(std::exchange(handovers_, {}), comm_, [](const feedback::Handover& h) { return h.gas_id; });
  // (multi-rank: the replica learns the closed steps' entropies, after the kicks and cooling)
  if (distributed_) share_new_steps();
  std::vector<std::size_t> touched;  // local gas that received energy or mass
  std::vector<std::size_t> heated;   // ... thermal energy
  // (heating changes entropies and smoothing lengths: the limiter searches its neighbours again)
  if (!events.empty() || !handovers.empty()) force_pairs_.invalidate();
  if (!events.empty() || !handovers.empty()) {
    if (ws().n_gas() == 0) fail("feedback: a star released supernovae but no gas is left to receive them");
    const ParticleStore& s = ws();
    double r_cap = 0;  // the largest gas smoothing length (physics.md §8.1)
    for (std::size_t j = 0; j < s.n_gas(); ++j) r_cap = std::max(r_cap, s.get<double>(sph::field::hsml)[j]);
    if (box_size_ > 0) r_cap = std::min(r_cap, 0.49 * box_size_);
    const bool root = comm_.root();  // books each event once
    for (const chemistry::Event& e : events) {
      const PhaseSets p = phase_neighbours(e.pos, 0, r_cap, true);
      feedback::Split sh = feedback_->split(e.n_snii + e.n_snia);
      double lost = 0;
      // A phase without members passes its share to the other.
      if (p.hot.members.empty()) sh.cold += std::exchange(sh.hot, 0.0);
      if (p.cold.members.empty()) sh.hot += std::exchange(sh.cold, 0.0);
      if (p.hot.members.empty()) lost = std::exchange(sh.hot, 0.0);
      if (root) feedback_->book_event(e.n_snii, e.n_snia, sh, lost);
      // Mass first: the ejecta join the gas at its specific energy (as without
      // feedback), and the supernova energy then adds exactly what is booked.
      if (!feedback_->metals_by_phase() || (p.hot.members.empty() && p.cold.members.empty())) {
        deposit_metals(nearest_gas(e.pos, std::size_t(feedback_->neighbours())), e, 1.0, &touched);
      } else {
        const double f_hot = p.cold.members.empty() ? 1.0 : p.hot.members.empty() ? 0.0 : feedback_->metal_fraction_hot();
        deposit_metals(p.hot, e, f_hot, &touched);
        deposit_metals(p.cold, e, 1.0 - f_hot, &touched);
      }
      for (const auto& [j, w] : p.hot.members)
        if (const auto i = owned(j)) {
          add_thermal_energy(*i, sh.hot * w);
          feedback_->mark_heated(*i, time());
          touched.push_back(*i);
          heated.push_back(*i);
        }
      for (const auto& [j, w] : p.cold.members)
        if (const auto i = owned(j)) {
          feedback_->add_to_reservoir(*i, sh.cold * w);
          touched.push_back(*i);
        }
    }
    for (const feedback::Handover& h : handovers) {
      const KernelSet cold = phase_neighbours(h.pos, h.gas_id, r_cap, false).cold;
      if (root) feedback_->book_handover(cold.members.empty() ? 0.0 : h.energy, cold.members.empty() ? h.energy : 0.0);
      for (const auto& [j, w] : cold.members)
        if (const auto i = owned(j)) {
          feedback_->add_to_reservoir(*i, h.energy * w);
          touched.push_back(*i);
        }
    }
    if (!events.empty()) trees_built_ = false;  // masses moved from stars to gas
  }
  for (auto* v : {&touched, &heated}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  // (multi-rank: the deposited state, for the density renewals and the promotion tests)
  if (distributed_) {
    const auto t = timed(Area::communication);
    replica_.share(store_, touched, replica_.to_world(touched), world_, comm_);
  }
  renew_density_keeping_energy(heated);
  std::vector<std::size_t> candidates = touched;
  for (std::size_t i : active_gas_) candidates.push_back(i);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  promote_and_reset(candidates);
  // Wake-ups after every deposit: each heated particle steps no further than
  // its new sound speed allows (FeedbackModule::timestep_limit; promoted and
  // noise-reset particles were woken by promote_and_reset).
  for (std::size_t i : heated) wake_heated(i);
}

void Simulation::deposit_metals(const KernelSet& k, const chemistry::Event& e, double fraction,
                                std::vector<std::size_t>* receivers) {
  const auto kinetic = [](double m, const Vec3& v) { return 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
  const auto& a = store_.get<double>(sph::field::entropy);
  const auto& rho = store_.get<double>(sph::field::density);
  for (const auto& [j, w] : k.members)
    if (const auto i = owned(j)) {
      if (receivers) receivers->push_back(*i);
      chemistry::Composition dm;
      double dm_total = 0;
      for (std::size_t x = 0; x < dm.size(); ++x) dm_total += dm[x] = e.ejecta[x] * fraction * w;
      const double before = kinetic(store_.mass()[*i], store_.vel()[*i]) + kinetic(dm_total, e.vel);
      chemistry_->receive(store_, *i, dm, e.vel);
      mass_exchange_energy_ += kinetic(store_.mass()[*i], store_.vel()[*i]) - before +
                             dm_total * sph::u_from_entropy(a[*i], rho[*i], sph_.gamma);
    }
}

std::optional<std::size_t> Simulation::owned(std::size_t w) const {
  return distributed_ ? replica_.local_index(w) : std::optional<std::size_t>(w);
}

// Cold particles with reservoirs that are active now or received energy
// (physics.md §8.3): promoted when eqs 5-6 allow, their density and
// neighbours renewed at once; particles with reservoirs that are hot
// without promotion thermalise them (noise).
void Simulation::promote_and_reset(std::span<const std::size_t> candidates) {
  ParticleStore& s = ws();
  const double gamma = sph_.gamma;
  sph::DecouplingParams dec = decoupling_;
  dec.on = true;  // the hot environment is defined by the decoupling test even when SPH does not decouple
  const sph::EntropyDecoupling decoupled = sph::make_decoupling(s, dec, box_size_);
  const auto& a = s.get<double>(sph::field::entropy);
  const auto& rho = s.get<double>(sph::field::density);
  const auto& hsml = s.get<double>(sph::field::hsml);
  const double r_box = box_size_ > 0 ? 0.49 * box_size_ : std::numeric_limits<double>::infinity();
  struct Decision {
    std::size_t i;
    double a_new;  // promotion; < 0: noise reset
  };
  std::vector<Decision> decisions;
  // Only gas with A_j > alpha A_i can be decoupled from i: each node's
  // largest entropy lets the search skip the cold disc around a cold
  // candidate, which the search out to kHotSearch h_i otherwise visits
  // whole. The visits that can count remain, in the same order.
  std::vector<double> a_node;
  if (std::any_of(candidates.begin(), candidates.end(), [&](std::size_t i) { return feedback_->reservoir(i) > 0; })) {
    std::vector<double> a_tree(gas_tree_.n_gas(), -std::numeric_limits<double>::infinity());
    std::copy_n(a.begin(), std::min(a_tree.size(), s.n_gas()), a_tree.begin());
    gas_tree_.gas_node_max(a_tree, a_node);
  }
  for (std::size_t i : candidates) {
    if (!(feedback_->reservoir(i) > 0)) continue;
    const std::size_t w = distributed_ ? replica_.world_index(i) : i;
    if (!feedback_->is_cold(a[w], rho[w])) {
      decisions.push_back({i, -1.0});
      continue;
    }
    // Hot environment: neighbours decoupled from i, searched out to
    // kHotSearch h_i until kMinHot are found.
    feedback::HotEnvironment env;
    const double a_min = decoupled.alpha() * a[w];
    const auto may_hold_hot = [&](std::size_t n) { return a_node[n] > a_min; };
    for (double r = hsml[w];; r = std::min(2.0 * r, feedback::FeedbackModule::kHotSearch * hsml[w])) {
      env = {};
      gas_tree_.for_each_in_sphere_if(s.pos()[w], std::min(r, r_box), may_hold_hot, [&](std::size_t j, const Vec3&, double) {
        if (j >= s.n_gas() || j == w || !decoupled(j, w)) return;
        ++env.count;
        env.entropy += a[j];
        env.density += rho[j];
      });
      if (env.count >= feedback::FeedbackModule::kMinHot || r >= feedback::FeedbackModule::kHotSearch * hsml[w] ||
          r >= r_box)
        break;
    }
    if (env.count > 0) {
      env.entropy /= env.count;
      env.density /= env.count;
    }
    const feedback::Promotion p = feedback::promotion_test(s.mass()[w], a[w], rho[w], feedback_->reservoir(i), env,
                                                           gamma, feedback::FeedbackModule::kMinHot);
    if (p.promote) decisions.push_back({i, p.a_new});
  }
  std::vector<std::size_t> promoted, noisy;
  std::vector<double> u_before, u_promoted;
  for (const Decision& d : decisions) {
    const std::size_t i = d.i;
    const double m = store_.mass()[i], r = (*col_.density)[i], a_i = (*col_.entropy)[i];
    if (d.a_new < 0) {
      add_thermal_energy(i, feedback_->reservoir(i));
      feedback_->release_noise(i);
      feedback_->mark_heated(i, time());
      noisy.push_back(i);
    } else {
      u_before.push_back(m * sph::u_from_entropy(a_i, r, gamma));
      u_promoted.push_back(u_before.back() / m + feedback_->reservoir(i) / m);
      add_thermal_energy(i, m * (sph::u_from_entropy(d.a_new, r, gamma) - sph::u_from_entropy(a_i, r, gamma)));
      feedback_->release_promoted(i, time());
      promoted.push_back(i);
    }
  }
  renew_density_keeping_energy(noisy);
  // The promoted particle enters its renewal with A_new of eq. 6 (so that it
  // decouples from the cold gas) and leaves it holding U + E_res: at the
  // renewed density rho_new, A = A_new (rho_hot / rho_new)^(gamma-1), which
  // is A_new when the particle finds the hot environment's density.
  renew_density_keeping_energy(promoted, u_promoted);
  for (std::size_t k = 0; k < promoted.size(); ++k) {
    const std::size_t i = promoted[k];
    feedback_->book_promotion_heating(store_.mass()[i] * sph::u_from_entropy((*col_.entropy)[i], (*col_.density)[i], gamma) -
                                      u_before[k]);
  }
  for (const Decision& d : decisions) wake_heated(d.i);
}

void Simulation::wake_heated(std::size_t i) {
  const double dt = feedback_->timestep_limit(store_, i);
  if (std::isfinite(dt)) wake(i, dt);
}

// Heated particles (hot deposits, noise resets) get their density and
// neighbours renewed at once, as promoted ones do: an entropy raised many
// times decouples the particle from neighbours it counted before, and its
// density, and with it the thermal energy its entropy stands for, would
// jump at its next density computation by far more than it received. The
// entropy is rescaled to hold the thermal energy it had after the deposit
// at the renewed density, and the renewal repeated while the density still
// moves (the rescaled entropy may change the decoupling again), so that the
// gas gains exactly the energy booked as injected.
void Simulation::renew_density_keeping_energy(std::span<const std::size_t> local, std::vector<double> target) {
  if (!comm_.any(!local.empty())) return;
  const double gamma = sph_.gamma;
  std::vector<double> rho_old(local.size());
  if (target.empty()) {
    target.resize(local.size());
    for (std::size_t k = 0; k < local.size(); ++k)
      target[k] = sph::u_from_entropy((*col_.entropy)[local[k]], (*col_.density)[local[k]], gamma);
  }
  constexpr int kRenewals = 4;
  for (int pass = 0; pass < kRenewals; ++pass) {
    for (std::size_t k = 0; k < local.size(); ++k) rho_old[k] = (*col_.density)[local[k]];
    renew_density(local);
    bool moved = false;
    for (std::size_t k = 0; k < local.size(); ++k) {
      const std::size_t i = local[k];
      const double rho = (*col_.density)[i];
      hold_thermal_energy(store_, i, sph::entropy_from_u(target[k], rho, gamma));
      moved = moved || std::abs(rho / rho_old[k] - 1.0) > 1e-3;
    }
    const sph::ThermoOnRead* on_read = thermo_on_read();
    sph::update_thermodynamics(store_, sph_, local, on_read);
    if (!comm_.any(moved)) break;
  }
  if (distributed_) {
    const auto t = timed(Area::communication);
    std::vector<std::size_t> list(local.begin(), local.end());
    replica_.share(store_, list, replica_.to_world(list), world_, comm_);
  }
}

// Density, h and neighbour list of particles whose state changed at once
// (S06 §2.1.1), outside the step's density loop: no density_renewal booking.
void Simulation::renew_density(std::span<const std::size_t> local) {
  if (!comm_.any(!local.empty())) return;
  std::vector<std::size_t> list(local.begin(), local.end());
  std::vector<std::size_t> w = list;
  if (distributed_) {
    const auto t = timed(Area::communication);
    w = replica_.to_world(list);
    replica_.share(store_, list, w, world_, comm_);
  }
  ParticleStore& s = ws();
  // (the callers decide what the particles' energies do across the renewal)
  hold_density_jumps(density_loop(w), w, {}, {});
  const sph::ThermoOnRead* on_read = thermo_on_read();
  sph::update_thermodynamics(s, sph_, w, on_read);
  if (distributed_) {
    const auto t = timed(Area::communication);
    replica_.share(world_, w, w, world_, comm_);
    replica_.pull(world_, list, store_);
  }
  gas_tree_.update_hmax(s.get<double>(sph::field::hsml));
}

}  // namespace mpsph::sim
