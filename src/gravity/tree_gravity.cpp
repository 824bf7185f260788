#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <string>

#include "interaction_list.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/threads.hpp"
#include "mpsph/gravity/gravity.hpp"

namespace mpsph::gravity {

namespace {

void check_common(std::size_t n, std::span<const Vec3> pos, std::span<const double> hsoft,
                  std::span<const std::size_t> active, const GravityOutput& out) {
  if (pos.size() != n || hsoft.size() != n)
    throw Error("tree_gravity: positions (" + std::to_string(pos.size()) + ") and softenings (" +
                std::to_string(hsoft.size()) + ") must match the tree's " + std::to_string(n) + " particles");
  if (out.acc.size() != n) throw Error("tree_gravity: acceleration output must have one entry per particle");
  if (!out.potential.empty() && out.potential.size() != n)
    throw Error("tree_gravity: potential output must be empty or have one entry per particle");
  if (!out.interactions.empty() && out.interactions.size() != n)
    throw Error("tree_gravity: interaction-count output must be empty or have one entry per particle");
  for (std::size_t i : active) {
    if (i >= n) throw Error("tree_gravity: active index " + std::to_string(i) + " out of range");
    if (!(hsoft[i] > 0.0) || !std::isfinite(hsoft[i]))
      throw Error("tree_gravity: particle " + std::to_string(i) + " has invalid softening " + std::to_string(hsoft[i]));
  }
}

// The group node of curve position rk: the first node on the way down from
// the root that is a leaf or holds at most `max_count` particles (children of
// n are n+1, then each one's `next`, in curve order).
std::uint32_t group_of(const std::vector<tree::Node>& nodes, std::uint32_t rk, std::uint32_t max_count) {
  std::uint32_t n = 0;
  while (!nodes[n].leaf && nodes[n].count > max_count) {
    std::uint32_t c = n + 1;
    while (rk >= nodes[c].first + nodes[c].count) c = nodes[c].next;
    n = c;
  }
  return n;
}

// One walk for the active particles of one group node. The walk opens nodes
// for the bounding box of all the group's particles, with the largest
// softening and the smallest |a_old| among them, so it is conservative for
// every member, and what a particle feels does not depend on which others
// are active (or, with several ranks, on which rank holds them). Every member
// then sums the same lists in vectorised loops.
class GroupWalk {
  struct Scratch {
    detail::MonopoleList mono;
    detail::QuadrupoleList quad;
  };
  static Scratch& scratch() {
    thread_local Scratch s;
    return s;
  }

 public:
  GroupWalk(const tree::Tree& tree, std::span<const Vec3> pos, std::span<const double> hsoft,
            std::span<const double> a_old, const GravityParams& par, const GravityOutput& out)
      : tree_(tree), pos_(pos), hsoft_(hsoft), a_old_(a_old), par_(par), out_(out) {}

  void run(std::uint32_t group, std::span<const std::uint32_t> members) {
    collect(group);
    const auto& order = tree_.order();
    const std::uint32_t first = tree_.nodes()[group].first;
    const bool want_pot = !out_.potential.empty();
    for (const std::uint32_t rk : members) {
      const std::size_t i = order[rk];
      const std::size_t self = own_offset_ + (rk - first);  // i's own entry among the particles
      double ax = 0.0, ay = 0.0, az = 0.0, pot = 0.0;
      if (want_pot)
        sum<true>(i, self, ax, ay, az, pot);
      else
        sum<false>(i, self, ax, ay, az, pot);
      const double G = par_.G;
      out_.acc[i] = {G * ax, G * ay, G * az};
      if (want_pot) out_.potential[i] = G * pot;
      if (!out_.interactions.empty())
        out_.interactions[i] = static_cast<std::uint32_t>(mono_.size() + quad_.size() - 1);
    }
  }

 private:
  template <bool Pot>
  void sum(std::size_t i, std::size_t self, double& ax, double& ay, double& az, double& pot) const {
    const Vec3& x = pos_[i];
    const double hinv = 1.0 / hsoft_[i];
    mono_.sum<Pot>(0, self, x, hinv, ax, ay, az, pot);
    mono_.sum<Pot>(self + 1, mono_.size(), x, hinv, ax, ay, az, pot);
    quad_.sum<Pot>(x, ax, ay, az, pot);
  }

  // Fills the lists for the group of node `group`.
  void collect(std::uint32_t group) {
    const auto& nodes = tree_.nodes();
    const auto& spos = tree_.sorted_pos();
    const auto& smass = tree_.sorted_mass();
    const auto& shsoft = tree_.sorted_hsoft();
    const auto& order = tree_.order();
    const tree::Node& own = nodes[group];
    Vec3 lo = spos[own.first], hi = lo;
    double h_group = 0.0, a_min = std::numeric_limits<double>::infinity();
    for (std::uint32_t k = own.first; k < own.first + own.count; ++k) {
      const std::size_t i = order[k];
      for (int a = 0; a < 3; ++a) {
        // (the store positions as well, should they differ from the tree's copies)
        lo[a] = std::min({lo[a], spos[k][a], pos_[i][a]});
        hi[a] = std::max({hi[a], spos[k][a], pos_[i][a]});
      }
      h_group = std::max(h_group, hsoft_[i]);
      if (par_.opening == Opening::Relative && a_old_[i] > 0.0) a_min = std::min(a_min, a_old_[i]);
    }
    // (a particle without a previous force takes its group's; a group with
    // none at all falls back to the geometric criterion)
    const bool rel = par_.opening == Opening::Relative && a_min < std::numeric_limits<double>::infinity();
    // Accept if G M l^2 <= alpha |a_old| r^4, i.e. M l^2 <= crit r^4.
    const double crit = rel ? par_.alpha * a_min / par_.G : 0.0;
    const double theta2 = par_.theta * par_.theta;
    const auto& quad = tree_.quadrupoles();

    mono_.clear();
    quad_.clear();
    own_offset_ = 0;
    const auto nn = static_cast<std::uint32_t>(nodes.size());
    std::uint32_t nd_i = 0;
    while (nd_i < nn) {
      const tree::Node& nd = nodes[nd_i];
      // Squared distance from the centre of mass to the group's box.
      double r2 = 0.0;
      bool overlaps = true;  // the node's box enlarged by 20% meets the group's box
      const double half = 0.6 * nd.side;
      for (int a = 0; a < 3; ++a) {
        const double c = nd.com[a];
        const double d = c < lo[a] ? lo[a] - c : (c > hi[a] ? c - hi[a] : 0.0);
        r2 += d * d;
        overlaps = overlaps && nd.centre[a] - half <= hi[a] && nd.centre[a] + half >= lo[a];
      }
      const double l = nd.side;
      bool open = rel ? nd.mass * l * l > crit * r2 * r2 : l * l > theta2 * r2;
      open = open || overlaps;
      const double h = std::max(h_group, nd.hsoft_max);
      open = open || (r2 < h * h && nd.hsoft_min != nd.hsoft_max);
      // A single particle is always used directly (same softening rule either way).
      open = open || nd.count == 1;
      if (nd_i == group) own_offset_ = mono_.size();  // (the group's own node is always opened)
      if (open && nd.leaf) {
        for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) mono_.push(spos[k], smass[k], shsoft[k]);
        nd_i = nd.next;
      } else if (open) {
        ++nd_i;
      } else {
        if (par_.quadrupole && r2 >= h * h)
          quad_.push(nd.com, nd.mass, quad[nd_i]);
        else
          mono_.push(nd.com, nd.mass, nd.hsoft_max);
        nd_i = nd.next;
      }
    }
  }

  const tree::Tree& tree_;
  std::span<const Vec3> pos_;
  std::span<const double> hsoft_;
  std::span<const double> a_old_;
  const GravityParams& par_;
  const GravityOutput& out_;
  // (per thread, kept from call to call: a walk allocates nothing once warm)
  detail::MonopoleList& mono_ = scratch().mono;
  detail::QuadrupoleList& quad_ = scratch().quad;
  std::size_t own_offset_ = 0;
};

}  // namespace

void tree_gravity(const tree::Tree& tree, std::span<const Vec3> pos, std::span<const double> hsoft,
                  std::span<const std::size_t> active, std::span<const double> a_old, const GravityParams& par,
                  const GravityOutput& out) {
  const std::size_t n = tree.size();
  check_common(n, pos, hsoft, active, out);
  if (!(par.G > 0.0)) throw Error("tree_gravity: G must be > 0, got " + std::to_string(par.G));
  if (par.group_size < 1) throw Error("tree_gravity: group_size must be >= 1");
  if (!(par.theta > 0.0)) throw Error("tree_gravity: ErrTolTheta must be > 0, got " + std::to_string(par.theta));
  const bool relative = par.opening == Opening::Relative;
  if (relative) {
    if (!(par.alpha > 0.0)) throw Error("tree_gravity: ErrTolForceAcc must be > 0, got " + std::to_string(par.alpha));
    if (a_old.size() != n) throw Error("tree_gravity: relative criterion needs |a_old| for every particle");
  }
  if (par.quadrupole && !tree.has_quadrupole())
    throw Error("tree_gravity: quadrupole requested but the tree was built without quadrupole moments");
  if (n > 0 && !(tree.sorted_hsoft()[0] > 0.0))
    throw Error("tree_gravity: the tree was built without softenings (search-only tree)");

  // One walk per group node with active particles, in curve order, so that
  // consecutive walks touch the same nodes.
  const auto& nodes = tree.nodes();
  const auto& rank = tree.rank();
  std::vector<std::uint32_t> walk_order;
  walk_order.reserve(active.size());
  for (const std::size_t i : active) walk_order.push_back(rank[i]);
  std::sort(walk_order.begin(), walk_order.end());

  struct Group {
    std::uint32_t node;
    std::size_t begin, end;  // members: walk_order[begin, end)
  };
  std::vector<Group> groups;
  for (std::size_t g = 0; g < walk_order.size();) {
    const std::uint32_t node = group_of(nodes, walk_order[g], par.group_size);
    const std::uint32_t end = nodes[node].first + nodes[node].count;
    std::size_t e = g + 1;
    while (e < walk_order.size() && walk_order[e] < end) ++e;
    groups.push_back({node, g, e});
    g = e;
  }
  parallel_for(
      groups.size(), [&] { return GroupWalk(tree, pos, hsoft, a_old, par, out); },
      [&](GroupWalk& walk, std::size_t k) {
        const Group& gr = groups[k];
        walk.run(gr.node, std::span<const std::uint32_t>(walk_order).subspan(gr.begin, gr.end - gr.begin));
      });
}

}  // namespace mpsph::gravity
