// What a multi-rank run adds to the step (docs/mpi.md): the Peano-Hilbert
// decomposition and particle exchange, the replica the force loops read, and
// the reductions that make per-rank bookkeeping global. On one rank none of
// this runs.

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>

#include <mpi.h>

#include "mpsph/core/log.hpp"
#include "mpsph/domain/exchange.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/sph.hpp"
#include "mpsph/time/steps.hpp"

namespace mpsph::sim {

// Each rank has read its share of the ICs (a slice of each type in file
// order); the first decomposition sends every particle to its domain.
void Simulation::distribute_initial_particles() {
  cost_ = &store_.add<std::uint32_t>("DomainCost", Family::All);
}

time::Tick Simulation::next_sync_tick() const {
  time::Tick t = store_.size() ? time::next_sync(*bin_, *ti_begin_) : std::numeric_limits<time::Tick>::max();
  return distributed_ ? comm_.min(std::int64_t(t)) : t;
}

// Cost of a particle per unit time: its last walk's interactions (a floor
// for particles not walked yet, and the neighbour loops of gas), times how
// often it is active.
void Simulation::decompose_if_needed() {
  if (!distributed_) return;
  const auto timer = timed(Area::domain);
  const auto& pos = store_.pos();
  std::vector<double> cost(store_.size());
  for (std::size_t i = 0; i < cost.size(); ++i) {
    const double walk = 1.0 + double((*cost_)[i]) + (i < store_.n_gas() ? 2.0 * sph_.des_num_ngb : 0.0);
    cost[i] = std::ldexp(walk, -int((*bin_)[i]));
  }
  imbalance_ = domain::cost_imbalance(cost, comm_);
  bool outside = false;
  for (const Vec3& x : pos) outside = outside || !decomp_.contains(x);
  redecomposed_ = !decomp_.valid() || comm_.any(outside) || imbalance_ > 1.0 + imbalance_tolerance_;
  if (redecomposed_) decomp_.decompose(pos, cost, comm_, int(params_.get_int("TopLeavesPerRank")));
  std::vector<int> dest(store_.size());
  for (std::size_t i = 0; i < dest.size(); ++i) dest[i] = decomp_.owner(pos[i]);
  const domain::ExchangeStats st = domain::exchange_particles(store_, dest, comm_);
  moved_ = comm_.sum(st.sent);
  if (st.sent || st.received) on_store_changed();
}

void Simulation::assemble_replica() {
  const auto timer = timed(Area::communication);
  replica_.assemble(store_, world_, comm_);
  w_active_ = replica_.to_world(active_);
  w_active_gas_ = replica_.to_world(active_gas_);
  w_hsoft_.resize(world_.size());
  for (std::size_t i = 0; i < world_.size(); ++i) w_hsoft_[i] = gravity::spline_support(eps_type_[world_.type()[i]]);
}

// Densities, h and pressures of every rank's active gas into every replica.
void Simulation::share_active_gas() {
  if (!distributed_) return;
  const auto timer = timed(Area::communication);
  replica_.share(world_, w_active_gas_, w_active_gas_, world_, comm_);
}

void Simulation::share_new_steps() {
  const auto timer = timed(Area::communication);
  replica_.share(store_, active_gas_, w_active_gas_, world_, comm_);
}

// The force results (and everything else the force loops wrote) back into
// the local store.
void Simulation::collect_forces() {
  if (!distributed_) return;
  {
    // Waiting here is the load imbalance of the force loops.
    const auto timer = timed(Area::imbalance);
    comm_.barrier();
  }
  const auto timer = timed(Area::communication);
  replica_.pull(world_, active_, store_);
}

// Every rank's wake list (each wake-up with the step it asks for; the
// shortest wins, as on one rank), minus the particles active anywhere (the
// limiter only knew this rank's active set), restricted to this rank's
// particles and turned into local indices.
void Simulation::merge_wake_lists(sph::LimiterResult& lim) {
  const auto timer = timed(Area::communication);
  std::vector<double> want(world_.n_gas(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < lim.wake.size(); ++k) want[lim.wake[k]] = std::min(want[lim.wake[k]], lim.wake_dt[k]);
  MPI_Allreduce(MPI_IN_PLACE, want.data(), int(want.size()), MPI_DOUBLE, MPI_MIN, comm_.raw());
  const auto& tb = world_.get<std::int64_t>("StepBeginTick");
  lim.wake.clear();
  lim.wake_dt.clear();
  for (std::size_t j = 0; j < want.size(); ++j) {
    if (!std::isfinite(want[j]) || tb[j] == ti_now_) continue;
    if (const auto i = replica_.local_index(j)) {
      lim.wake.push_back(*i);
      lim.wake_dt.push_back(want[j]);
    }
  }
}

// Local particles along the curve within each type block (the serial
// reorder uses the tree's order, which here covers every rank's particles).
void Simulation::reorder_local_along_curve() {
  std::vector<domain::PHKey> keys(store_.size());
  domain::compute_keys(store_.pos(), decomp_.cube(), keys);
  std::vector<std::pair<std::pair<std::uint8_t, domain::PHKey>, std::size_t>> kv(store_.size());
  for (std::size_t i = 0; i < kv.size(); ++i) kv[i] = {{store_.type()[i], keys[i]}, i};
  std::sort(kv.begin(), kv.end());
  std::vector<std::size_t> order(kv.size());
  for (std::size_t k = 0; k < kv.size(); ++k) order[k] = kv[k].second;
  store_.permute(order);
  on_store_changed();
  for (std::size_t i = 0; i < store_.size(); ++i) active_[i] = i;
  for (std::size_t i = 0; i < active_gas_.size(); ++i) active_gas_[i] = i;
  build_tree(/*store_permuted=*/true);
}

std::string Simulation::global_bin_summary() const {
  if (!distributed_) return time::bin_summary(*bin_, *ti_begin_, ti_now_);
  std::vector<std::uint64_t> count(2 * (time::kMaxBin + 1), 0);
  for (std::size_t i = 0; i < store_.size(); ++i) {
    const int b = (*bin_)[i];
    if (b > time::kMaxBin) continue;
    ++count[std::size_t(b)];
    if ((*ti_begin_)[i] + time::bin_ticks(b) == ti_now_) ++count[std::size_t(time::kMaxBin + 1 + b)];
  }
  comm_.sum_in_place(count);
  std::string s = "bins";
  for (int b = time::kMaxBin; b >= 0; --b)
    if (count[std::size_t(b)] > 0)
      s += " " + std::to_string(b) + ":" + std::to_string(count[std::size_t(b)]) +
           (count[std::size_t(time::kMaxBin + 1 + b)] ? "*" : "");
  return s;
}

void Simulation::write_domain_line() {
  if (!distributed_) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%" PRIu64 " %.10g %" PRIu64 " %.4f %d %zu", steps_, time(), moved_, imbalance_,
                redecomposed_ ? 1 : 0, decomp_.n_leaves());
  domain_log_.line(buf);
}

}  // namespace mpsph::sim
