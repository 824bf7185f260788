#pragma once
// Oct-tree over particles ordered along the Peano-Hilbert curve.
//
// The tree never permutes the caller's particle store: it keeps `order()`
// (store index of the k-th particle along the curve) and its own copies of
// the positions, masses and softenings in that order, so that every node
// covers the contiguous range [first, first+count) of `order()` and a walk
// touches memory sequentially. Nodes are stored in depth-first pre-order in
// one array: the first child of an internal node n is n+1, and `next` is the
// index after n's subtree, so walks are stackless (open: n+1, skip: next).
//
// Cells with all particles in one octant are collapsed into the smallest
// cell containing them. The depth is capped at the key resolution (21
// levels); a finest-level cell becomes a leaf however many particles it has,
// so coincident particles terminate the build.
//
// Particles [0, n_gas) of the input are gas (the store's type order); the
// neighbour searches report gas particles only, and prune nodes by a
// bounding box of the gas below them, so one tree over all particles serves
// SPH as well as gravity.
//
// The tree is a snapshot of the positions at build time. After a drift,
// either rebuild, or refit(): same topology (order(), node ranges), fresh
// positions, moments and bounds, no sort (GADGET-2 keeps its tree between
// domain decompositions the same way; the choice of the gravity extent l is
// explained in docs/gravity.md, the cost in docs/performance.md).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "mpsph/core/particles.hpp"
#include "mpsph/domain/peano.hpp"

namespace mpsph {
class ArchiveWriter;
class ArchiveReader;
}  // namespace mpsph

namespace mpsph::tree {

struct Node {
  Vec3 centre{};          // geometric centre of the cubic cell (fixed at build)
  // Extent l of the gravity walk: the cell side at build; after refit(),
  // max(cell side, 2 max_k |x_k - centre|_inf), so that the cube of side l
  // around `centre` still contains every particle of the node.
  double side = 0.0;
  Vec3 com{};             // centre of mass
  double mass = 0.0;
  double hsoft_max = 0.0; // largest gravitational spline support h_g below
  double hsoft_min = 0.0; // smallest h_g below (== max: one softening, no opening needed)
  double hmax = 0.0;      // largest SPH support radius h of gas below (0: no gas)
  // Bounding box of the gas below (lo > hi when no gas). Periodic trees use,
  // per particle, the image nearest the cell centre, so the box of a node
  // whose particles drifted across the box face stays tight.
  Vec3 gas_lo{};
  Vec3 gas_hi{};
  std::uint32_t first = 0;  // range into order()
  std::uint32_t count = 0;
  std::uint32_t next = 0;   // pre-order index after this subtree
  std::uint32_t n_gas = 0;  // gas particles below
  bool leaf = false;
};

// What the SPH searches read of a node, one cache line each (the full Node is
// 160 bytes over three lines, most of it the gravity walk's): the gas box as
// centre and half-widths (the same expressions the box test evaluated from
// gas_lo/gas_hi, so the pruning is unchanged), hmax, the pre-order skip and
// the leaf's first particle. A node without gas has half-widths -inf and is
// always pruned.
struct alignas(64) SearchNode {
  double mid[3];
  double half[3];
  double hmax;
  std::uint32_t next;   // pre-order index after this subtree; top bit: leaf
  std::uint32_t first;  // range into order() (leaves; the count is in search_count_)
  static constexpr std::uint32_t kLeaf = 0x80000000u;
};

// Traceless quadrupole about the node's centre of mass,
// Q_ab = sum m (3 x_a x_b - |x|^2 delta_ab), stored xx, yy, zz, xy, xz, yz.
using Quadrupole = std::array<double, 6>;

struct TreeInput {
  std::span<const Vec3> pos;
  std::span<const double> mass;    // empty: search-only tree (mass moments zero)
  std::span<const double> hsoft;   // gravitational spline support h_g = 2.8 eps per particle; may be empty
  std::size_t n_gas = 0;           // particles [0, n_gas) are gas
  std::span<const double> h;       // SPH support radius of the gas, size n_gas (or empty: 0)
};

#if defined(__AVX512F__) && defined(__AVX512VL__)
namespace simd {
// The lanes of v selected by m, packed to the front and stored as a whole
// vector at p: p needs room for 8 entries, of which the first popcount(m)
// are kept. (AMD's cores run a compress straight to memory as microcode; a
// compress into a register and a plain store avoid it.)
inline void store_packed(double* p, __mmask8 m, __m512d v) { _mm512_storeu_pd(p, _mm512_maskz_compress_pd(m, v)); }
inline void store_packed(std::uint32_t* p, __mmask8 m, __m256i v) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm256_maskz_compress_epi32(m, v));
}
// Lanes [0, n) of eight, n <= 8.
inline __mmask8 first_lanes(std::size_t n) { return n >= 8 ? __mmask8(0xff) : __mmask8((1u << n) - 1u); }

// The tree's minimum image (Tree::wrap) of eight differences, as two selects
// (the second can only fire when the first did not), so that the lanes hold
// the bits the scalar form gives.
struct Image8 {
  __m512d box, half, mhalf;
  bool periodic;
  explicit Image8(double box_size)
      : box(_mm512_set1_pd(box_size)), half(_mm512_set1_pd(0.5 * box_size)), mhalf(_mm512_set1_pd(-0.5 * box_size)),
        periodic(box_size > 0.0) {}
  __m512d operator()(__m512d d) const {
    if (periodic) {
      d = _mm512_mask_sub_pd(d, _mm512_cmp_pd_mask(d, half, _CMP_GT_OQ), d, box);
      d = _mm512_mask_add_pd(d, _mm512_cmp_pd_mask(d, mhalf, _CMP_LT_OQ), d, box);
    }
    return d;
  }
};
// (a*a + b*b) + c*c, as the scalar loops evaluate it.
inline __m512d norm2(__m512d a, __m512d b, __m512d c) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(a, a), _mm512_mul_pd(b, b)), _mm512_mul_pd(c, c));
}
// The lanes of `live` with d2 below the reach of collect_gas: r^2, or with
// scatter std::max(r, h + pad)^2, i.e. (r < h + pad ? h + pad : r)^2.
inline __mmask8 within_reach(__mmask8 live, __m512d d2, __m512d h, double r, double pad, bool scatter) {
  __m512d lim2 = _mm512_set1_pd(r * r);
  if (scatter) {
    const __m512d vr = _mm512_set1_pd(r), hp = _mm512_add_pd(h, _mm512_set1_pd(pad));
    const __m512d lim = _mm512_mask_mov_pd(vr, _mm512_cmp_pd_mask(vr, hp, _CMP_LT_OQ), hp);
    lim2 = _mm512_mul_pd(lim, lim);
  }
  return _mm512_mask_cmp_pd_mask(live, d2, lim2, _CMP_LT_OQ);
}
}  // namespace simd
#endif

// Gas particles collected by Tree::collect_gas, as a structure of arrays
// (so that scans over them vectorise): tree positions, h, store index.
// The arrays are kept at their capacity and only the first n entries hold
// candidates, so that a gather writes each leaf without branches or
// per-element checks, and a reused buffer allocates nothing.
struct GasCandidates {
  std::vector<double> x, y, z, h;
  std::vector<std::uint32_t> j;
  std::size_t n = 0;
  // Room for `more` entries past n.
  void reserve_more(std::size_t more) {
    if (n + more <= j.size()) return;
    const std::size_t cap = std::max<std::size_t>(2 * (n + more), 256);
    for (auto* v : {&x, &y, &z, &h}) v->resize(cap);
    j.resize(cap);
  }
};

struct TreeOptions {
  int bucket = 16;          // max particles per leaf (except finest-level cells) (16: see docs/performance.md)
  double box_size = 0.0;    // > 0: periodic cube, neighbour searches use the minimum image
  bool quadrupole = false;  // also compute quadrupole moments
};

class Tree {
 public:
  Tree() = default;
  // Throws mpsph::Error on NaN/Inf positions, non-positive or non-finite
  // softenings or masses, mismatched spans, or more than 2^32-1 particles, and
  // when more than one particle is given and all sit at the same point.
  void build(const TreeInput& in, const TreeOptions& opt = {});

  // Replaces the SPH support radii (h.size() == n_gas, indexed like the
  // input) and refreshes every node's hmax bottom-up, without rebuilding.
  void update_hmax(std::span<const double> h);

  // Keeps the topology (order(), every node's particle range) but takes new
  // positions (indexed like the build input) and, when given, new SPH
  // support radii (size n_gas), and recomputes bottom-up every node's mass
  // moments (quadrupoles if built), gas box, hmax and extent `side`. Masses
  // and softenings stay those of the build. The searches stay exact for any
  // displacement (they prune by gas boxes and hmax only); the gravity walk
  // stays as accurate as long as the particles have not mixed far across
  // cells (rebuild every TreeDomainUpdateFrequency, docs/gravity.md).
  // Throws mpsph::Error on a size mismatch, NaN/Inf positions, invalid h, or
  // before any build.
  void refit(std::span<const Vec3> pos, std::span<const double> h = {});

  // f(j, dx, r2) for every gas particle j with |x_j - x| < r, dx = x_j - x
  // (minimum image when periodic), r2 = |dx|^2. Requires r < box_size/2.
  template <class F>
  void for_each_in_sphere(const Vec3& x, double r, F&& f) const;

  // for_each_in_sphere without the nodes n (and everything below them) for
  // which keep(n) is false: for searches whose test a bound per node can
  // rule out (gas_node_max). The visits that remain come in the same order.
  template <class Keep, class F>
  void for_each_in_sphere_if(const Vec3& x, double r, Keep&& keep, F&& f) const;

  // out[n] = the largest value[j] over the gas particles j below node n
  // (value indexed like the build input, one per gas particle); -inf for a
  // node without gas.
  void gas_node_max(std::span<const double> value, std::vector<double>& out) const;

  // f(j, dx, r2) for every gas particle j with |x_j - x| < max(h, h_j)
  // (gather + scatter), pruning nodes with their hmax.
  template <class F>
  void for_each_pair_candidate(const Vec3& x, double h, F&& f) const;

  // Appends to `out`, in walk order, every gas particle j with
  // |x_j - c| < r, or, with `scatter`, with |x_j - c| < max(r, h_j + pad):
  // the candidates of every gather query (x, h) with |x - c| + h <= r, and
  // with `scatter` of every pair query with also |x - c| <= pad (GasGroup).
  // x_j and h_j are the tree's copies, which its own queries use.
  void collect_gas(const Vec3& c, double r, double pad, bool scatter, GasCandidates& out) const;
  // The same selection made from `from` instead of the tree: the candidates
  // of `from` that collect_gas(c, r, pad, scatter) would give, in their
  // order. Equal to collect_gas when `from` holds all of those (a list
  // collected by collect_gas around a centre C with radius R and pad P such
  // that |c - C| + r <= R and, with scatter, |c - C| + pad <= P).
  void filter_gas(const GasCandidates& from, const Vec3& c, double r, double pad, bool scatter,
                  GasCandidates& out) const;

  // Minimum-image coordinate difference (the difference itself when not periodic).
  double minimum_image(double d) const { return wrap(d); }

  std::size_t size() const { return order_.size(); }
  std::size_t n_gas() const { return n_gas_; }
  double box_size() const { return box_; }
  bool has_quadrupole() const { return !quad_.empty(); }
  const domain::BoundingCube& cube() const { return cube_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Quadrupole>& quadrupoles() const { return quad_; }
  // Store index of the k-th particle along the curve.
  const std::vector<std::uint32_t>& order() const { return order_; }
  // Position along the curve of store index i (inverse of order()).
  const std::vector<std::uint32_t>& rank() const { return rank_; }
  // Copies in curve order.
  const std::vector<Vec3>& sorted_pos() const { return pos_; }
  const std::vector<double>& sorted_mass() const { return mass_; }
  const std::vector<double>& sorted_hsoft() const { return hsoft_; }
  const std::vector<double>& sorted_h() const { return h_; }

  // The whole tree under `prefix` (checkpoints): a run resumed with the
  // loaded tree refits it exactly as the uninterrupted run would have.
  void save(ArchiveWriter& a, const std::string& prefix) const;
  void load(const ArchiveReader& a, const std::string& prefix);

 private:
  std::uint32_t build_node(std::uint32_t first, std::uint32_t count, int level, int bucket);
  void leaf_moments(Node& nd) const;
  void internal_moments(std::uint32_t n);
  void compute_quadrupoles();
  // Coordinate a of gas position p as the image nearest the centre c
  // (periodic trees; p itself otherwise or when already nearest).
  double near_image(double p, double c) const {
    if (box_ > 0.0) {
      if (p - c > half_box_) return p - box_;
      if (p - c < -half_box_) return p + box_;
    }
    return p;
  }

  // (A branch-free form is 1.5x slower in the walks of open boxes, where
  // the one test on box_ is always predicted; GasGroup's scans use one per
  // box kind.)
  double wrap(double d) const {
    if (box_ > 0.0) {
      if (d > half_box_) d -= box_;
      else if (d < -half_box_) d += box_;
    }
    return d;
  }
  // Squared distance from x to the gas bounding box of a node.
  double gas_box_dist2(const SearchNode& nd, const Vec3& x) const {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(wrap(nd.mid[k] - x[k])) - nd.half[k];
      if (e > 0.0) d2 += e * e;
    }
    return d2;
  }
  // search_ from nodes_ (after every build, refit, update_hmax and load).
  void index_search_nodes();
  // visit(k) for every gas particle k (curve position) in every leaf whose gas
  // box is nearer to x than sqrt(node_r2(node)); the callers apply the exact test.
  template <class NodeR2, class Visit>
  void walk_gas_leaves(const Vec3& x, NodeR2&& node_r2, Visit&& visit) const;
  // visit(first, end) for the curve range of each such leaf (gas and other particles).
  template <class NodeR2, class VisitRange>
  void walk_gas_leaves_ranges(const Vec3& x, NodeR2&& node_r2, VisitRange&& visit) const;

  // What a checkpoint holds (the build's scratch, keys_ and ext_*, is not needed).
  template <class Self, class F>
  static void each_state(Self& t, F&& f) {
    f("cube", t.cube_);
    f("box", t.box_);
    f("n_gas", t.n_gas_);
    f("nodes", t.nodes_);
    f("cell_side", t.cell_side_);
    f("quadrupoles", t.quad_);
    f("order", t.order_);
    f("rank", t.rank_);
    f("pos", t.pos_);
    f("mass", t.mass_);
    f("hsoft", t.hsoft_);
    f("h", t.h_);
  }

  domain::BoundingCube cube_;
  double box_ = 0.0, half_box_ = 0.0;
  std::size_t n_gas_ = 0;
  std::vector<Node> nodes_;
  std::vector<SearchNode> search_;          // nodes_' search fields, same indices
  std::vector<std::uint32_t> search_count_;  // nodes_[n].count
  std::vector<double> cell_side_;      // per node: the cell side at build
  std::vector<Vec3> ext_lo_, ext_hi_;  // refit scratch: bounding box of all particles per node
  std::vector<Quadrupole> quad_;
  std::vector<std::uint32_t> order_, rank_;
  std::vector<domain::PHKey> keys_;  // sorted, used during the build
  std::vector<Vec3> pos_;
  std::vector<double> px_, py_, pz_;  // pos_ as three arrays (index_search_nodes)
  std::vector<double> mass_, hsoft_, h_;
};

template <class NodeR2, class Visit>
void Tree::walk_gas_leaves(const Vec3& x, NodeR2&& node_r2, Visit&& visit) const {
  walk_gas_leaves_ranges(x, node_r2, [&](std::uint32_t first, std::uint32_t end) {
    for (std::uint32_t k = first; k < end; ++k)
      if (order_[k] < n_gas_) visit(k);
  });
}

template <class NodeR2, class VisitRange>
void Tree::walk_gas_leaves_ranges(const Vec3& x, NodeR2&& node_r2, VisitRange&& visit) const {
  const std::uint32_t nn = static_cast<std::uint32_t>(search_.size());
  std::uint32_t n = 0;
  while (n < nn) {
    const SearchNode& nd = search_[n];
    const std::uint32_t next = nd.next & ~SearchNode::kLeaf;
    if (gas_box_dist2(nd, x) >= node_r2(nd)) {
      n = next;
      continue;
    }
    if (!(nd.next & SearchNode::kLeaf)) {
      ++n;
      continue;
    }
    visit(nd.first, nd.first + search_count_[n]);
    n = next;
  }
}

template <class F>
void Tree::for_each_in_sphere(const Vec3& x, double r, F&& f) const {
  const double r2 = r * r;
  walk_gas_leaves(x, [r2](const SearchNode&) { return r2; }, [&](std::uint32_t k) {
    const Vec3 dx{wrap(pos_[k][0] - x[0]), wrap(pos_[k][1] - x[1]), wrap(pos_[k][2] - x[2])};
    const double d2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    if (d2 < r2) f(static_cast<std::size_t>(order_[k]), dx, d2);
  });
}

template <class Keep, class F>
void Tree::for_each_in_sphere_if(const Vec3& x, double r, Keep&& keep, F&& f) const {
  const double r2 = r * r;
  // (a reach of -1 fails every box test: the node is skipped)
  walk_gas_leaves(x, [&](const SearchNode& nd) { return keep(std::size_t(&nd - search_.data())) ? r2 : -1.0; },
                  [&](std::uint32_t k) {
                    const Vec3 dx{wrap(pos_[k][0] - x[0]), wrap(pos_[k][1] - x[1]), wrap(pos_[k][2] - x[2])};
                    const double d2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                    if (d2 < r2) f(static_cast<std::size_t>(order_[k]), dx, d2);
                  });
}

template <class F>
void Tree::for_each_pair_candidate(const Vec3& x, double h, F&& f) const {
  const double h2 = h * h;
  walk_gas_leaves(
      x,
      [h](const SearchNode& nd) {
        const double m = std::max(h, nd.hmax);
        return m * m;
      },
      [&](std::uint32_t k) {
        const Vec3 dx{wrap(pos_[k][0] - x[0]), wrap(pos_[k][1] - x[1]), wrap(pos_[k][2] - x[2])};
        const double d2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
        if (d2 < std::max(h2, h_[k] * h_[k])) f(static_cast<std::size_t>(order_[k]), dx, d2);
      });
}

inline void Tree::collect_gas(const Vec3& c, double r, double pad, bool scatter, GasCandidates& out) const {
  [[maybe_unused]] const double r2 = r * r;  // (the scalar loop)
#if defined(__AVX512F__) && defined(__AVX512VL__)
  // The leaf loop below, eight particles at a time, with the same operations.
  const simd::Image8 image(box_);
  const __m512d c0 = _mm512_set1_pd(c[0]), c1 = _mm512_set1_pd(c[1]), c2 = _mm512_set1_pd(c[2]);
  const __m256i vngas = _mm256_set1_epi32(static_cast<int>(n_gas_));
#endif
  walk_gas_leaves_ranges(
      c,
      [&](const SearchNode& nd) {
        const double m = scatter ? std::max(r, nd.hmax + pad) : r;
        return m * m;
      },
      [&](std::uint32_t first, std::uint32_t end) {
        out.reserve_more(end - first + 8);  // (+8: the packed stores write whole vectors)
        double *ox = out.x.data(), *oy = out.y.data(), *oz = out.z.data(), *oh = out.h.data();
        std::uint32_t* oj = out.j.data();
        std::size_t n = out.n;
#if defined(__AVX512F__) && defined(__AVX512VL__)
        for (std::uint32_t k = first; k < end; k += 8) {
          const __mmask8 live = simd::first_lanes(end - k);
          const __m512d x = _mm512_maskz_loadu_pd(live, px_.data() + k);
          const __m512d y = _mm512_maskz_loadu_pd(live, py_.data() + k);
          const __m512d z = _mm512_maskz_loadu_pd(live, pz_.data() + k);
          const __m512d h = _mm512_maskz_loadu_pd(live, h_.data() + k);
          const __m256i ord = _mm256_maskz_loadu_epi32(live, order_.data() + k);
          const __m512d d2 = simd::norm2(image(_mm512_sub_pd(x, c0)), image(_mm512_sub_pd(y, c1)),
                                         image(_mm512_sub_pd(z, c2)));
          const __mmask8 gas = _mm256_mask_cmplt_epu32_mask(live, ord, vngas);
          const __mmask8 keep = simd::within_reach(gas, d2, h, r, pad, scatter);
          simd::store_packed(ox + n, keep, x);
          simd::store_packed(oy + n, keep, y);
          simd::store_packed(oz + n, keep, z);
          simd::store_packed(oh + n, keep, h);
          simd::store_packed(oj + n, keep, ord);
          n += static_cast<std::size_t>(__builtin_popcount(keep));
        }
#else
        // Every particle is written at slot n; the slot is kept (n advances)
        // when it passes the test, so the loop has no data-dependent branch.
        for (std::uint32_t k = first; k < end; ++k) {
          const double a = wrap(px_[k] - c[0]), b = wrap(py_[k] - c[1]), d = wrap(pz_[k] - c[2]);
          const double h = h_[k];
          const double lim = scatter ? std::max(r, h + pad) : r;
          ox[n] = px_[k];
          oy[n] = py_[k];
          oz[n] = pz_[k];
          oh[n] = h;
          oj[n] = order_[k];
          const bool keep = (a * a + b * b + d * d < (scatter ? lim * lim : r2)) & (order_[k] < n_gas_);
          n += keep;
        }
#endif
        out.n = n;
      });
}

inline void Tree::filter_gas(const GasCandidates& from, const Vec3& c, double r, double pad, bool scatter,
                             GasCandidates& out) const {
  out.n = 0;
  out.reserve_more(from.n + 8);  // (+8: the packed stores write whole vectors)
  const std::size_t n = from.n;
  const double *px = from.x.data(), *py = from.y.data(), *pz = from.z.data(), *ph = from.h.data();
  const std::uint32_t* pj = from.j.data();
  double *ox = out.x.data(), *oy = out.y.data(), *oz = out.z.data(), *oh = out.h.data();
  std::uint32_t* oj = out.j.data();
  [[maybe_unused]] const double r2 = r * r;  // (the scalar loop)
  std::size_t m = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  // Eight at a time with collect_gas's operations.
  const simd::Image8 image(box_);
  const __m512d c0 = _mm512_set1_pd(c[0]), c1 = _mm512_set1_pd(c[1]), c2 = _mm512_set1_pd(c[2]);
  for (std::size_t k = 0; k < n; k += 8) {
    const __mmask8 live = simd::first_lanes(n - k);
    const __m512d x = _mm512_maskz_loadu_pd(live, px + k), y = _mm512_maskz_loadu_pd(live, py + k),
                  z = _mm512_maskz_loadu_pd(live, pz + k), h = _mm512_maskz_loadu_pd(live, ph + k);
    const __m512d d2 =
        simd::norm2(image(_mm512_sub_pd(x, c0)), image(_mm512_sub_pd(y, c1)), image(_mm512_sub_pd(z, c2)));
    const __mmask8 keep = simd::within_reach(live, d2, h, r, pad, scatter);
    simd::store_packed(ox + m, keep, x);
    simd::store_packed(oy + m, keep, y);
    simd::store_packed(oz + m, keep, z);
    simd::store_packed(oh + m, keep, h);
    simd::store_packed(oj + m, keep, _mm256_maskz_loadu_epi32(live, pj + k));
    m += static_cast<std::size_t>(__builtin_popcount(keep));
  }
#else
  for (std::size_t k = 0; k < n; ++k) {
    const double a = wrap(px[k] - c[0]), b = wrap(py[k] - c[1]), d = wrap(pz[k] - c[2]);
    const double lim = scatter ? std::max(r, ph[k] + pad) : r;
    ox[m] = px[k];
    oy[m] = py[k];
    oz[m] = pz[k];
    oh[m] = ph[k];
    oj[m] = pj[k];
    m += a * a + b * b + d * d < (scatter ? lim * lim : r2);
  }
#endif
  out.n = m;
}

}  // namespace mpsph::tree

// Every user of the tree as an SPH neighbour finder gets the grouped target
// visits (tree::visit_targets, found by argument-dependent lookup).
#include "mpsph/tree/gas_group.hpp"
