#include "mpsph/domain/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::domain {

namespace {

constexpr int kMaxLevel = kPHBits;

// Key range of a level-L cell: 3(21 - L) free low bits.
PHKey cell_span(int level) { return PHKey(1) << (3 * (kMaxLevel - level)); }

struct Leaf {
  PHKey start;
  int level;
};

std::size_t leaf_of(const std::vector<Leaf>& leaves, PHKey key) {
  const auto it = std::upper_bound(leaves.begin(), leaves.end(), key,
                                   [](PHKey k, const Leaf& l) { return k < l.start; });
  return std::size_t(it - leaves.begin()) - 1;
}

}  // namespace

void Decomposition::decompose(std::span<const Vec3> pos, std::span<const double> cost, const Comm& comm,
                              int leaves_per_rank, double margin) {
  if (cost.size() != pos.size()) throw Error("domain decomposition: cost list does not match the particles");
  const int P = comm.size();
  // Global extent.
  std::vector<double> lo(3, 1e308), hi(3, -1e308);
  for (const Vec3& x : pos)
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(x[k]))
        throw Error("domain decomposition: non-finite position component " + std::to_string(x[k]));
      lo[std::size_t(k)] = std::min(lo[std::size_t(k)], x[k]);
      hi[std::size_t(k)] = std::max(hi[std::size_t(k)], x[k]);
    }
  for (int k = 0; k < 3; ++k) {
    lo[std::size_t(k)] = comm.min(lo[std::size_t(k)]);
    hi[std::size_t(k)] = comm.max(hi[std::size_t(k)]);
  }
  double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(side > 0.0)) side = 1.0;
  side *= 1.0 + 2.0 * margin;
  for (int k = 0; k < 3; ++k) cube_.corner[k] = 0.5 * (lo[std::size_t(k)] + hi[std::size_t(k)]) - 0.5 * side;
  cube_.side = side;

  std::vector<PHKey> keys(pos.size());
  compute_keys(pos, cube_, keys);
  double total = 0.0;
  for (double c : cost) total += c;
  total = comm.sum(total);
  const double limit = total / (double(P) * double(std::max(1, leaves_per_rank)));

  // Refine level by level; every rank takes the same decisions from the same sums.
  std::vector<Leaf> leaves{{0, 0}};
  std::vector<double> leaf_cost;
  for (;;) {
    leaf_cost.assign(leaves.size(), 0.0);
    for (std::size_t i = 0; i < keys.size(); ++i) leaf_cost[leaf_of(leaves, keys[i])] += cost[i];
    comm.sum_in_place(leaf_cost);
    std::vector<Leaf> next;
    bool split = false;
    for (std::size_t l = 0; l < leaves.size(); ++l) {
      if (leaf_cost[l] > limit && leaves[l].level < kMaxLevel) {
        const int lv = leaves[l].level + 1;
        for (PHKey c = 0; c < 8; ++c) next.push_back({leaves[l].start + c * cell_span(lv), lv});
        split = true;
      } else {
        next.push_back(leaves[l]);
      }
    }
    if (!split) break;
    leaves.swap(next);
  }

  // Curve order: a leaf goes to the rank whose equal share holds its cost's midpoint.
  leaf_start_.resize(leaves.size());
  leaf_rank_.resize(leaves.size());
  double run = 0.0;
  for (std::size_t l = 0; l < leaves.size(); ++l) {
    leaf_start_[l] = leaves[l].start;
    const double mid = run + 0.5 * leaf_cost[l];
    run += leaf_cost[l];
    const int r = total > 0.0 ? int(std::floor(mid / total * double(P))) : 0;
    leaf_rank_[l] = std::clamp(r, 0, P - 1);
  }
}

bool Decomposition::contains(const Vec3& x) const {
  for (int k = 0; k < 3; ++k)
    if (!(x[k] >= cube_.corner[k] && x[k] < cube_.corner[k] + cube_.side)) return false;
  return true;
}

int Decomposition::owner(const Vec3& x) const {
  if (!valid()) throw Error("domain decomposition: owner() before decompose()");
  const PHKey key = peano_hilbert_key(cell_coords(x, cube_));
  const auto it = std::upper_bound(leaf_start_.begin(), leaf_start_.end(), key);
  return leaf_rank_[std::size_t(it - leaf_start_.begin()) - 1];
}

double cost_imbalance(std::span<const double> cost, const Comm& comm) {
  double mine = 0.0;
  for (double c : cost) mine += c;
  const double total = comm.sum(mine), most = comm.max(mine);
  return total > 0.0 ? most / (total / double(comm.size())) : 1.0;
}

void Decomposition::save(ArchiveWriter& a, const std::string& p) const { each_state(*this, ArchiveSave{a, p}); }

void Decomposition::load(const ArchiveReader& a, const std::string& p) {
  each_state(*this, ArchiveLoad{a, p});
  if (leaf_start_.size() != leaf_rank_.size()) throw a.error(p + ": inconsistent domain decomposition");
}

}  // namespace mpsph::domain
