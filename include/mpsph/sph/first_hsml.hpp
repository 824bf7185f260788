#pragma once
// First smoothing lengths for gas that the initial conditions gave none.
//
// Without one, every particle started from a single guess sized to the
// extent of all the gas, and the density iteration shrank it by 1.26 per
// pass, counting thousands of neighbours on the way: 11 s for the first
// step of the quarter Milky-Way IC, 278 s at full size, whose hot halo
// reaches 160 h^-1 kpc around a 0.5 h^-1 kpc thick disc (docs/performance.md).
// Here each particle takes the local number density of the deepest gas-tree
// node around it that holds at least n_ngb gas particles (its gas bounding
// box, so a thin layer gives the layer's density) and the radius that would
// hold n_ngb of them there.

#include <span>

#include "mpsph/tree/tree.hpp"

namespace mpsph::sph {

// Sets hsml[i] for every gas particle i with hsml[i] <= 0 (or not finite);
// hsml is indexed like the tree's gas, [0, tree.n_gas()). Returns how many
// were set.
std::size_t fill_missing_smoothing_lengths(const tree::Tree& gas_tree, std::span<double> hsml, double n_ngb);

}  // namespace mpsph::sph
