#pragma once
// Peano-Hilbert domain decomposition (GADGET-2 style): a top-level tree of
// key ranges, refined until no leaf carries more than 1/(ranks x
// leaves_per_rank) of the total cost, and its leaves dealt out to the ranks
// in curve order so that each rank gets a contiguous segment of the curve
// with about the same cost.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mpsph/core/comm.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/domain/peano.hpp"

namespace mpsph {
class ArchiveWriter;
class ArchiveReader;
}  // namespace mpsph

namespace mpsph::domain {

class Decomposition {
 public:
  // Collective. Chooses the global cube (the particles' extent plus `margin`
  // of its side on each end, so that drifting particles stay inside for a
  // while), the leaves and their ranks from every rank's positions and
  // per-particle costs (cost.size() == pos.size(), cost > 0).
  void decompose(std::span<const Vec3> pos, std::span<const double> cost, const Comm& comm,
                 int leaves_per_rank = 16, double margin = 0.05);

  bool valid() const { return !leaf_start_.empty(); }
  bool contains(const Vec3& x) const;
  // Rank owning the position (clamped to the cube).
  int owner(const Vec3& x) const;
  const BoundingCube& cube() const { return cube_; }
  std::size_t n_leaves() const { return leaf_start_.size(); }
  // Key range [start, end) of each leaf and its rank, in curve order.
  const std::vector<PHKey>& leaf_start() const { return leaf_start_; }
  const std::vector<int>& leaf_rank() const { return leaf_rank_; }

  // Checkpoints: the cube and the leaves, under `prefix`.
  void save(ArchiveWriter& a, const std::string& prefix) const;
  void load(const ArchiveReader& a, const std::string& prefix);

 private:
  template <class Self, class F>
  static void each_state(Self& d, F&& f) {
    f("cube", d.cube_);
    f("leaf_start", d.leaf_start_);
    f("leaf_rank", d.leaf_rank_);
  }

  BoundingCube cube_;
  std::vector<PHKey> leaf_start_;
  std::vector<int> leaf_rank_;
};

// Cost imbalance: largest rank's share over the mean (1 = perfect). Collective.
double cost_imbalance(std::span<const double> cost, const Comm& comm);

}  // namespace mpsph::domain
