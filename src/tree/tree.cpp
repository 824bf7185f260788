#include "mpsph/tree/tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/threads.hpp"

namespace mpsph::tree {

namespace {

constexpr int kLevels = domain::kPHBits;

// Octant (0..7, in curve order) of a key when a level-`level` cell is split.
inline unsigned digit(domain::PHKey key, int level) {
  return static_cast<unsigned>((key >> (3 * (kLevels - 1 - level))) & 7u);
}

void check_finite_nonneg(std::span<const double> v, const char* what, bool strictly_positive) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x = v[i];
    if (!std::isfinite(x) || x < 0.0 || (strictly_positive && x == 0.0))
      throw Error(std::string("tree build: particle ") + std::to_string(i) + " has invalid " + what + " " +
                  std::to_string(x) + (strictly_positive ? " (must be finite and > 0)" : " (must be finite and >= 0)"));
  }
}

}  // namespace

void Tree::build(const TreeInput& in, const TreeOptions& opt) {
  const std::size_t n = in.pos.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error("tree build: " + std::to_string(n) + " particles exceed the 32-bit node index range");
  if (!in.mass.empty() && in.mass.size() != n)
    throw Error("tree build: " + std::to_string(in.mass.size()) + " masses for " + std::to_string(n) + " particles");
  if (!in.hsoft.empty() && in.hsoft.size() != n)
    throw Error("tree build: " + std::to_string(in.hsoft.size()) + " softenings for " + std::to_string(n) +
                " particles");
  if (in.n_gas > n) throw Error("tree build: n_gas " + std::to_string(in.n_gas) + " > particle count " + std::to_string(n));
  if (!in.h.empty() && in.h.size() != in.n_gas)
    throw Error("tree build: " + std::to_string(in.h.size()) + " SPH smoothing lengths for " + std::to_string(in.n_gas) +
                " gas particles");
  if (opt.bucket < 1) throw Error("tree build: leaf bucket size must be >= 1, got " + std::to_string(opt.bucket));
  if (!(opt.box_size >= 0.0) || !std::isfinite(opt.box_size))
    throw Error("tree build: invalid periodic box size " + std::to_string(opt.box_size));
  check_finite_nonneg(in.mass, "mass", false);
  check_finite_nonneg(in.hsoft, "gravitational softening", true);
  check_finite_nonneg(in.h, "SPH smoothing length", false);

  cube_ = domain::bounding_cube(in.pos);  // throws on NaN/Inf
  if (n > 1 && std::all_of(in.pos.begin(), in.pos.end(), [&](const Vec3& x) { return x == in.pos[0]; }))
    throw Error("tree build: all " + std::to_string(n) + " particles sit at the same point (" +
                std::to_string(in.pos[0][0]) + ", " + std::to_string(in.pos[0][1]) + ", " +
                std::to_string(in.pos[0][2]) + ")");
  box_ = opt.box_size;
  half_box_ = 0.5 * box_;
  n_gas_ = in.n_gas;

  // The keys on the threads, in chunks (each writes its own entries).
  std::vector<std::pair<domain::PHKey, std::uint32_t>> kv(n);
  constexpr std::size_t kKeyChunk = 4096;
  parallel_for((n + kKeyChunk - 1) / kKeyChunk, [] { return 0; }, [&](int, std::size_t c) {
    for (std::size_t i = c * kKeyChunk; i < std::min(n, (c + 1) * kKeyChunk); ++i)
      kv[i] = {domain::peano_hilbert_key(domain::cell_coords(in.pos[i], cube_)), static_cast<std::uint32_t>(i)};
  });
  std::sort(kv.begin(), kv.end());

  order_.resize(n);
  rank_.resize(n);
  keys_.resize(n);
  pos_.resize(n);
  mass_.assign(n, 0.0);
  hsoft_.assign(n, 0.0);
  h_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = kv[k].second;
    keys_[k] = kv[k].first;
    order_[k] = i;
    rank_[i] = static_cast<std::uint32_t>(k);
    pos_[k] = in.pos[i];
    if (!in.mass.empty()) mass_[k] = in.mass[i];
    if (!in.hsoft.empty()) hsoft_[k] = in.hsoft[i];
    if (!in.h.empty() && i < in.n_gas) h_[k] = in.h[i];
  }

  nodes_.clear();
  nodes_.reserve(n / static_cast<std::size_t>(opt.bucket) * 2 + 16);
  if (n > 0) build_node(0, static_cast<std::uint32_t>(n), 0, opt.bucket);
  if (nodes_.size() >= SearchNode::kLeaf)
    throw Error("tree build: " + std::to_string(nodes_.size()) + " nodes exceed the 31-bit search index range");
  cell_side_.resize(nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) cell_side_[k] = nodes_[k].side;
  quad_.clear();
  if (opt.quadrupole) compute_quadrupoles();
  keys_.clear();
  keys_.shrink_to_fit();
  index_search_nodes();
}

void Tree::index_search_nodes() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  search_.resize(nodes_.size());
  search_count_.resize(nodes_.size());
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& nd = nodes_[n];
    SearchNode& s = search_[n];
    for (int k = 0; k < 3; ++k) {
      s.mid[k] = nd.n_gas ? 0.5 * (nd.gas_lo[k] + nd.gas_hi[k]) : 0.0;
      s.half[k] = nd.n_gas ? 0.5 * (nd.gas_hi[k] - nd.gas_lo[k]) : -inf;
    }
    s.hmax = nd.hmax;
    s.next = nd.next | (nd.leaf ? SearchNode::kLeaf : 0u);
    s.first = nd.first;
    search_count_[n] = nd.count;
  }
  // Coordinate arrays for the vectorised leaf loops of the gas searches.
  for (auto* v : {&px_, &py_, &pz_}) v->resize(pos_.size());
  for (std::size_t k = 0; k < pos_.size(); ++k) {
    px_[k] = pos_[k][0];
    py_[k] = pos_[k][1];
    pz_[k] = pos_[k][2];
  }
}

std::uint32_t Tree::build_node(std::uint32_t first, std::uint32_t count, int level, int bucket) {
  const std::uint32_t last = first + count - 1;
  // Collapse chains of single-child cells.
  while (count > static_cast<std::uint32_t>(bucket) && level < kLevels &&
         digit(keys_[first], level) == digit(keys_[last], level))
    ++level;

  const auto idx = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  {
    Node& nd = nodes_[idx];
    nd.first = first;
    nd.count = count;
    nd.side = cube_.side / static_cast<double>(1u << level);
    std::array<std::uint32_t, 3> c{0, 0, 0};
    if (level > 0) c = domain::peano_hilbert_coords(keys_[first] >> (3 * (kLevels - level)), level);
    for (int k = 0; k < 3; ++k) nd.centre[k] = cube_.corner[k] + (static_cast<double>(c[k]) + 0.5) * nd.side;
  }

  if (count <= static_cast<std::uint32_t>(bucket) || level == kLevels) {
    Node& nd = nodes_[idx];
    nd.leaf = true;
    nd.next = idx + 1;
    leaf_moments(nd);
    return idx;
  }
  std::uint32_t b = first;
  while (b <= last) {
    const unsigned d = digit(keys_[b], level);
    std::uint32_t e = b + 1;
    while (e <= last && digit(keys_[e], level) == d) ++e;
    build_node(b, e - b, level + 1, bucket);
    b = e;
  }
  nodes_[idx].next = static_cast<std::uint32_t>(nodes_.size());
  internal_moments(idx);
  return idx;
}

namespace {
// The sums a leaf or an internal node collects, stored into the node.
void set_moments(Node& nd, double m, const Vec3& mx, double smax, double smin, double hmax, const Vec3& lo,
                 const Vec3& hi, std::uint32_t ng) {
  nd.mass = m;
  for (int a = 0; a < 3; ++a) nd.com[a] = m > 0.0 ? mx[a] / m : nd.centre[a];
  nd.hsoft_max = smax;
  nd.hsoft_min = smin;
  nd.hmax = hmax;
  nd.gas_lo = lo;
  nd.gas_hi = hi;
  nd.n_gas = ng;
}
}  // namespace

void Tree::leaf_moments(Node& nd) const {
  double m = 0.0;
  Vec3 mx{0.0, 0.0, 0.0};
  double smax = 0.0, smin = std::numeric_limits<double>::infinity(), hmax = 0.0;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  std::uint32_t ng = 0;
  for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
    m += mass_[k];
    for (int a = 0; a < 3; ++a) mx[a] += mass_[k] * pos_[k][a];
    smax = std::max(smax, hsoft_[k]);
    smin = std::min(smin, hsoft_[k]);
    if (order_[k] < n_gas_) {
      ++ng;
      hmax = std::max(hmax, h_[k]);
      for (int a = 0; a < 3; ++a) {
        const double p = near_image(pos_[k][a], nd.centre[a]);
        lo[a] = std::min(lo[a], p);
        hi[a] = std::max(hi[a], p);
      }
    }
  }
  set_moments(nd, m, mx, smax, smin, hmax, lo, hi, ng);
}

void Tree::internal_moments(std::uint32_t n) {
  Node& nd = nodes_[n];
  double m = 0.0;
  Vec3 mx{0.0, 0.0, 0.0};
  double smax = 0.0, smin = std::numeric_limits<double>::infinity(), hmax = 0.0;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  std::uint32_t ng = 0;
  for (std::uint32_t c = n + 1; c < nd.next; c = nodes_[c].next) {
    const Node& ch = nodes_[c];
    m += ch.mass;
    for (int a = 0; a < 3; ++a) {
      mx[a] += ch.mass * ch.com[a];
      if (ch.n_gas == 0) continue;
      // Periodic: the child's box as the image nearest this cell's centre.
      const double mid = 0.5 * (ch.gas_lo[a] + ch.gas_hi[a]);
      const double shift = near_image(mid, nd.centre[a]) == mid ? 0.0 : (mid > nd.centre[a] ? -box_ : box_);
      lo[a] = std::min(lo[a], ch.gas_lo[a] + shift);
      hi[a] = std::max(hi[a], ch.gas_hi[a] + shift);
    }
    smax = std::max(smax, ch.hsoft_max);
    smin = std::min(smin, ch.hsoft_min);
    hmax = std::max(hmax, ch.hmax);
    ng += ch.n_gas;
  }
  set_moments(nd, m, mx, smax, smin, hmax, lo, hi, ng);
}

void Tree::compute_quadrupoles() {
  quad_.assign(nodes_.size(), Quadrupole{});
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& nd = nodes_[n];
    Quadrupole q{};
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
      const double dx = pos_[k][0] - nd.com[0], dy = pos_[k][1] - nd.com[1], dz = pos_[k][2] - nd.com[2];
      const double m = mass_[k], r2 = dx * dx + dy * dy + dz * dz;
      q[0] += m * (3.0 * dx * dx - r2);
      q[1] += m * (3.0 * dy * dy - r2);
      q[2] += m * (3.0 * dz * dz - r2);
      q[3] += m * 3.0 * dx * dy;
      q[4] += m * 3.0 * dx * dz;
      q[5] += m * 3.0 * dy * dz;
    }
    quad_[n] = q;
  }
}

void Tree::update_hmax(std::span<const double> h) {
  if (h.size() != n_gas_)
    throw Error("update_hmax: " + std::to_string(h.size()) + " smoothing lengths for " + std::to_string(n_gas_) +
                " gas particles");
  check_finite_nonneg(h, "SPH smoothing length", false);
  for (std::size_t k = 0; k < order_.size(); ++k) h_[k] = order_[k] < n_gas_ ? h[order_[k]] : 0.0;
  // Reverse pre-order visits children before parents.
  for (std::size_t n = nodes_.size(); n-- > 0;) {
    Node& nd = nodes_[n];
    double m = 0.0;
    if (nd.leaf) {
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) m = std::max(m, h_[k]);
    } else {
      for (std::uint32_t c = static_cast<std::uint32_t>(n) + 1; c < nd.next; c = nodes_[c].next)
        m = std::max(m, nodes_[c].hmax);
    }
    nd.hmax = m;
    search_[n].hmax = m;
  }
}

void Tree::gas_node_max(std::span<const double> value, std::vector<double>& out) const {
  if (value.size() != n_gas_)
    throw Error("gas_node_max: " + std::to_string(value.size()) + " values for " + std::to_string(n_gas_) +
                " gas particles");
  out.assign(nodes_.size(), -std::numeric_limits<double>::infinity());
  // Reverse pre-order visits children before parents.
  for (std::size_t n = nodes_.size(); n-- > 0;) {
    const Node& nd = nodes_[n];
    double m = -std::numeric_limits<double>::infinity();
    if (nd.leaf) {
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k)
        if (order_[k] < n_gas_) m = std::max(m, value[order_[k]]);
    } else {
      for (std::uint32_t c = static_cast<std::uint32_t>(n) + 1; c < nd.next; c = nodes_[c].next) m = std::max(m, out[c]);
    }
    out[n] = m;
  }
}

void Tree::refit(std::span<const Vec3> pos, std::span<const double> h) {
  const std::size_t n = order_.size();
  if (nodes_.empty() && n == 0 && !pos.empty()) throw Error("tree refit: the tree was never built");
  if (pos.size() != n)
    throw Error("tree refit: " + std::to_string(pos.size()) + " positions for a tree of " + std::to_string(n) +
                " particles (a changed particle set needs a build)");
  if (!h.empty() && h.size() != n_gas_)
    throw Error("tree refit: " + std::to_string(h.size()) + " SPH smoothing lengths for " + std::to_string(n_gas_) +
                " gas particles");
  check_finite_nonneg(h, "SPH smoothing length", false);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order_[k];
    const Vec3& x = pos[i];
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      throw Error("tree refit: particle " + std::to_string(i) + " has a non-finite position (" +
                  std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + ")");
    pos_[k] = x;
    if (!h.empty()) h_[k] = i < n_gas_ ? h[i] : 0.0;
  }

  // Reverse pre-order visits children before parents.
  constexpr double inf = std::numeric_limits<double>::infinity();
  ext_lo_.resize(nodes_.size());
  ext_hi_.resize(nodes_.size());
  for (std::size_t m = nodes_.size(); m-- > 0;) {
    Node& nd = nodes_[m];
    Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    if (nd.leaf) {
      leaf_moments(nd);
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k)
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], pos_[k][a]);
          hi[a] = std::max(hi[a], pos_[k][a]);
        }
    } else {
      internal_moments(static_cast<std::uint32_t>(m));
      for (std::uint32_t c = static_cast<std::uint32_t>(m) + 1; c < nd.next; c = nodes_[c].next)
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], ext_lo_[c][a]);
          hi[a] = std::max(hi[a], ext_hi_[c][a]);
        }
    }
    ext_lo_[m] = lo;
    ext_hi_[m] = hi;
    // The walk's opening tests (distance to the com, and the 20%-enlarged
    // cube around `centre`) assume the cube of side l around the centre
    // holds the node's particles; never below the built cell side, so a
    // refit is never less conservative than the build it came from.
    double half = 0.5 * cell_side_[m];
    for (int a = 0; a < 3; ++a) half = std::max({half, hi[a] - nd.centre[a], nd.centre[a] - lo[a]});
    nd.side = 2.0 * half;
  }
  if (!quad_.empty()) compute_quadrupoles();
  index_search_nodes();
}

void Tree::save(ArchiveWriter& a, const std::string& p) const { each_state(*this, ArchiveSave{a, p}); }

void Tree::load(const ArchiveReader& a, const std::string& p) {
  each_state(*this, ArchiveLoad{a, p});
  half_box_ = 0.5 * box_;
  if (cell_side_.size() != nodes_.size() || order_.size() != pos_.size())
    throw a.error(p + ": inconsistent tree arrays");
  index_search_nodes();
}

}  // namespace mpsph::tree
