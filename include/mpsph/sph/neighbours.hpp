#pragma once
// What the SPH loops need from a neighbour search, and the hook for pair
// exclusion (multiphase decoupling, physics.md §4).
//
// A finder reports candidates as f(j, dx, r2) with dx = x_j - x (periodic
// minimum image if the finder is periodic) and r2 = |dx|^2:
//   for_each_in_sphere(x, r, f)     - every j with |dx| < r
//   for_each_pair_candidate(x, h, f) - a superset of every j with |dx| < max(h, H_j)
// j indexes the particle store; the loops ignore non-gas j and j == i, and
// re-test the exact radius themselves, so a finder may return a superset.
// tree::Tree provides exactly this interface.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mpsph/core/particles.hpp"
#include "mpsph/sph/gas_state.hpp"

namespace mpsph::sph {

namespace detail {
struct CandidateSink {
  void operator()(std::size_t, const Vec3&, double) const {}
};
}  // namespace detail

template <class N>
concept NeighbourFinder = requires(const N& n, const Vec3& x, double r, detail::CandidateSink f) {
  n.for_each_in_sphere(x, r, f);
  n.for_each_pair_candidate(x, r, f);
};

// Pair-exclusion predicate: excluded(i, j) is true when gas particle i ignores
// j. Density-type sums skip j when excluded(i, j) (one-sided); force-type sums
// skip the pair when either excludes the other. `enabled` is a compile-time
// constant so that the standard-SPH path contains no test at all.
template <class E>
concept PairExclusion = requires(const E& e, std::size_t i, std::size_t j) {
  { E::enabled } -> std::convertible_to<bool>;
  { e(i, j) } -> std::convertible_to<bool>;
};

// body(finder, k) for every target targets[k] (store indices of gas). A finder that
// can serve nearby targets together provides its own visit_targets, found by
// argument-dependent lookup (tree::visit_targets); this default runs the
// targets one by one. `pairs`: the body asks pair queries, not gather spheres.
// `threads`: the body writes only what belongs to target k, so the finder may
// spread the targets over threads (this default does not).
template <class Finder, class Body>
void visit_targets(const Finder& finder, std::span<const Vec3>, std::span<const double>,
                   std::span<const std::size_t> targets, bool /*pairs*/, bool /*threads*/, Body&& body) {
  for (std::size_t k = 0; k < targets.size(); ++k) body(finder, k);
}

// visit_targets with on_block(ks) before each unit of targets that one
// thread visits in a fixed order (here each target alone).
template <class Finder, class OnBlock, class Body>
void visit_target_blocks(const Finder& finder, std::span<const Vec3>, std::span<const double>,
                         std::span<const std::size_t> targets, bool /*pairs*/, bool /*threads*/, OnBlock&& on_block,
                         Body&& body) {
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const std::uint32_t kk = static_cast<std::uint32_t>(k);
    on_block(std::span<const std::uint32_t>(&kk, 1));
    body(finder, k);
  }
}

// visit_targets over the gas of g (positions and support radii).
template <class Finder, class Body>
void visit_gas_targets(const Finder& finder, const GasState& g, std::span<const std::size_t> targets, bool pairs,
                       bool threads, Body&& body) {
  visit_targets(finder, std::span<const Vec3>(g.pos, g.n), std::span<const double>(g.hsml, g.n), targets, pairs,
                threads, body);
}

// visit_target_blocks over the gas of g.
template <class Finder, class OnBlock, class Body>
void visit_gas_target_blocks(const Finder& finder, const GasState& g, std::span<const std::size_t> targets,
                             bool pairs, bool threads, OnBlock&& on_block, Body&& body) {
  visit_target_blocks(finder, std::span<const Vec3>(g.pos, g.n), std::span<const double>(g.hsml, g.n), targets,
                      pairs, threads, on_block, body);
}

struct NoExclusion {
  static constexpr bool enabled = false;
  constexpr bool operator()(std::size_t, std::size_t) const noexcept { return false; }
};

}  // namespace mpsph::sph
