#pragma once
// The pairs the force loop summed, kept for the time-step limiter (issue 19
// item 3): the limiter's neighbours are exactly the pairs that exchange
// forces (|dx| < max(H_i, H_j), not decoupled), so with these lists it needs
// no search of its own. The lists belong to one set of targets; whoever
// changes the gas between the force loop and the limiter (star formation,
// supernovae) calls invalidate(), and the limiter searches again.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace mpsph::sph {

class PairLists {
 public:
  // Empties the lists and ties them to `targets` (kept capacity: after the
  // first steps this allocates nothing).
  void prepare(std::span<const std::size_t> targets) {
    targets_.assign(targets.begin(), targets.end());
    if (neighbours_.size() < targets.size()) neighbours_.resize(targets.size());
    for (std::size_t k = 0; k < targets.size(); ++k) neighbours_[k].clear();
    valid_ = true;
  }
  void invalidate() { valid_ = false; }
  // True when the lists were made for exactly these targets and are current.
  bool serve(std::span<const std::size_t> targets) const {
    return valid_ && std::equal(targets.begin(), targets.end(), targets_.begin(), targets_.end());
  }

  // Gas neighbours of targets[k], in the force loop's order.
  std::vector<std::uint32_t>& of(std::size_t k) { return neighbours_[k]; }
  const std::vector<std::uint32_t>& of(std::size_t k) const { return neighbours_[k]; }

 private:
  std::vector<std::size_t> targets_;
  std::vector<std::vector<std::uint32_t>> neighbours_;
  bool valid_ = false;
};

}  // namespace mpsph::sph
