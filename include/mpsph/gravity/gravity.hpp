#pragma once
// Gravitational accelerations: tree walk (GADGET-2 opening criteria) and
// direct summation (the reference), both with the spline softening of
// softening.hpp. Inputs are spans indexed by particle (store index):
//   pos    - positions the tree was built from
//   hsoft  - spline support h_g = 2.8 eps per particle (> 0)
//   active - store indices of the particles that need a force
// Outputs are spans of length N indexed by store index; only active entries
// are written. An empty `potential` or `interactions` span skips that output.
// The potential excludes the particle's self-energy.

#include <cstddef>
#include <cstdint>
#include <span>

#include "mpsph/core/particles.hpp"
#include "mpsph/tree/tree.hpp"

namespace mpsph::gravity {

enum class Opening {
  Geometric,  // Barnes-Hut: open if l > theta r (first force computation)
  Relative,   // GADGET-2 eq. 18: accept if G M l^2 / r^4 <= alpha |a_old|
};

struct GravityParams {
  double G = 1.0;
  Opening opening = Opening::Relative;
  double theta = 0.5;    // ErrTolTheta
  double alpha = 0.005;  // ErrTolForceAcc
  // Use the tree's quadrupole moments for accepted nodes (tree must have been
  // built with TreeOptions::quadrupole).
  bool quadrupole = false;
  // Targets share one walk per tree node of at most this many particles (a
  // leaf if larger): docs/gravity.md "Grouped walks". 1 walks every leaf
  // separately.
  std::uint32_t group_size = 128;
};

struct GravityOutput {
  std::span<Vec3> acc;
  std::span<double> potential;              // optional
  std::span<std::uint32_t> interactions;    // optional: nodes + particles used (walk cost)
};

// Tree walk for every active particle. The active particles of one group
// node (GravityParams::group_size) share one walk, whose criterion is applied
// to the bounding box of all the node's particles, active or not, with the
// smallest a_old among them; so a particle's force does not depend on which
// others are active. `a_old` (size N) is |a_grav| from the previous force
// computation, needed for Opening::Relative; entries <= 0 are ignored, and a
// group without any falls back to the geometric criterion. In every case a
// node whose box enlarged by 20% meets the group's box is opened, and a node
// that a member's pair softening may reach and that holds mixed softenings is
// opened. Throws mpsph::Error on invalid parameters or inputs.
void tree_gravity(const tree::Tree& tree, std::span<const Vec3> pos, std::span<const double> hsoft,
                  std::span<const std::size_t> active, std::span<const double> a_old, const GravityParams& par,
                  const GravityOutput& out);

// O(N_active * N) direct summation over all sources with the same softening.
void direct_gravity(std::span<const Vec3> pos, std::span<const double> mass, std::span<const double> hsoft,
                    std::span<const std::size_t> active, double G, std::span<Vec3> acc,
                    std::span<double> potential = {});

}  // namespace mpsph::gravity
