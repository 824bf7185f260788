// Star formation and enrichment in the step (physics.md §6, §7): the
// star-formation module chooses which gas makes stars, the Simulation changes
// the particle store, and the chemistry module's events are scattered onto
// the stars' gas neighbours, wherever those live.
//
// The scatter is written for distributed memory: each rank releases the
// events of its own stars; the events (star ID, position, velocity, ejecta)
// are gathered by every rank; each rank finds every event's neighbours in
// the gas it can see and applies the deposits to the gas it owns, in the
// order of star IDs. Neighbour sets and weights depend only on positions and
// IDs, so the result does not depend on the rank count (docs/mpi.md).

#include <algorithm>
#include <cmath>
#include <mpi.h>

#include "mpsph/core/error.hpp"
#include "mpsph/sim/simulation.hpp"
#include "mpsph/sph/kernel.hpp"

namespace mpsph::sim {

void Simulation::form_stars() {
  if (!starform_) return;
  {
    ScopedTimer timer(timers_, area_of(starform_));
    const std::vector<starform::Spawn> spawns = starform_->choose(*this);
    if (!comm_.any(!spawns.empty())) return;
    std::vector<std::size_t> parent(spawns.size()), whole;
    for (std::size_t k = 0; k < spawns.size(); ++k) {
      parent[k] = spawns[k].gas;
      if (spawns[k].whole) whole.push_back(spawns[k].gas);
    }
    // The new stars copy their parents (position, velocity, step), so they are
    // active now and open their first step with the others.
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

namespace {
// Every rank's events, on every rank, in star-ID order.
std::vector<chemistry::Event> gather_events(std::vector<chemistry::Event> mine, const Comm& comm) {
  if (comm.size() > 1) {
    const int bytes = int(mine.size() * sizeof(chemistry::Event));
    std::vector<int> count(std::size_t(comm.size())), offset(std::size_t(comm.size()), 0);
    MPI_Allgather(&bytes, 1, MPI_INT, count.data(), 1, MPI_INT, comm.raw());
    for (std::size_t r = 1; r < count.size(); ++r) offset[r] = offset[r - 1] + count[r - 1];
    std::vector<chemistry::Event> all(std::size_t(offset.back() + count.back()) / sizeof(chemistry::Event));
    MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), count.data(), offset.data(), MPI_BYTE, comm.raw());
    mine = std::move(all);
  }
  std::sort(mine.begin(), mine.end(), [](const auto& a, const auto& b) { return a.star_id < b.star_id; });
  return mine;
}
}  // namespace

void Simulation::enrich() {
  if (!chemistry_) return;
  ScopedTimer timer(timers_, area_of(chemistry_));
  const std::vector<chemistry::Event> events =
      gather_events(chemistry_->release(store_, born_first_, active_, time()), comm_);
  born_first_ = store_.size();
  if (events.empty()) return;
  const ParticleStore& s = ws();
  const std::size_t n_gas = s.n_gas();
  if (n_gas == 0) fail("chemistry: a star released ejecta but no gas is left to receive them");
  const auto want = std::size_t(chemistry_->neighbours());
  struct Near {
    double r2;
    std::uint64_t id;
    std::size_t j;
  };
  std::vector<Near> near;
  for (const chemistry::Event& e : events) {
    // The DesNumNgb nearest gas particles (ties by ID); the kernel reaches to
    // the next one, so each of them gets a positive weight.
    double r = std::max(eps_type_[0], 1e-3);
    for (;;) {
      near.clear();
      gas_tree_.for_each_in_sphere(e.pos, r, [&](std::size_t j, const Vec3&, double r2) {
        if (j < n_gas) near.push_back({r2, s.id()[j], j});
      });
      if (near.size() > want || near.size() == n_gas) break;
      r *= 1.5;
    }
    std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) {
      return a.r2 < b.r2 || (a.r2 == b.r2 && a.id < b.id);
    });
    const std::size_t n = std::min(want, near.size());
    const double h = near.size() > n ? std::sqrt(near[n].r2) : 1.01 * std::sqrt(near[n - 1].r2) + 1e-12;
    near.resize(n);
    std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.id < b.id; });
    double sum = 0;
    for (const Near& q : near) sum += sph::kernel::w(std::sqrt(q.r2), h);
    for (const Near& q : near) {
      const auto local = distributed_ ? replica_.local_index(q.j) : std::optional<std::size_t>(q.j);
      if (!local) continue;
      const double f = sph::kernel::w(std::sqrt(q.r2), h) / sum;
      chemistry::Composition dm;
      for (std::size_t k = 0; k < dm.size(); ++k) dm[k] = e.ejecta[k] * f;
      chemistry_->receive(store_, *local, dm, e.vel);
    }
  }
  // Masses moved from stars to gas: the gravity tree's moments must be
  // rebuilt, not refitted, at the next step.
  trees_built_ = false;
}

}  // namespace mpsph::sim
