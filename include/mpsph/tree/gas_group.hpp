#pragma once
// Neighbour search for a group of nearby SPH targets: the gas that any
// target of the group can reach is collected once, and each target's query
// then scans that short, contiguous list instead of walking the tree again.
// Two levels share the walks: a block of nearby groups has one tree walk
// (a GasRegion), from which each group selects its own list in one
// vectorised pass; each target's scan is vectorised too.
//
// A GasGroup answers every query exactly as the tree does: a query the
// gathered region covers is served from the list, any other one (a target
// whose h grew past the gathered radius) from the tree. Candidates are kept
// in the tree's walk order and their positions are the tree's copies, so the
// neighbours, their order and every dx are bit-identical to a tree query.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "mpsph/core/threads.hpp"
#include "mpsph/tree/tree.hpp"

namespace mpsph::tree {

// |a - b| with the tree's minimum image.
inline double image_distance(const Tree& tree, const Vec3& a, const Vec3& b) {
  const double d0 = tree.minimum_image(a[0] - b[0]);
  const double d1 = tree.minimum_image(a[1] - b[1]);
  const double d2 = tree.minimum_image(a[2] - b[2]);
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

// The gas around a block of nearby groups, collected by one tree walk: each
// group of the block then selects its own candidates from this list
// (Tree::filter_gas), a vectorised pass, instead of walking the tree again.
class GasRegion {
 public:
  // collect_gas(centre, radius, pad, scatter).
  void gather(const Tree& tree, const Vec3& centre, double radius, double pad, bool scatter) {
    c_.n = 0;
    tree.collect_gas(centre, radius, pad, scatter, c_);
    centre_ = centre;
    radius_ = radius;
    pad_ = pad;
    scatter_ = scatter;
  }
  // Whether the list holds every particle of collect_gas(c, r, pad, scatter)
  // (Tree::filter_gas), with room for the rounding of the distance.
  bool covers(const Tree& tree, const Vec3& c, double r, double pad, bool scatter) const {
    if (radius_ < 0.0 || (scatter && !scatter_)) return false;
    const double d = image_distance(tree, c, centre_) * (1.0 + 1e-12);
    if (d + r > radius_ * (1.0 - 1e-12)) return false;
    return !scatter || d + pad <= pad_ * (1.0 - 1e-12);
  }
  const GasCandidates& candidates() const { return c_; }

 private:
  GasCandidates c_;
  Vec3 centre_{};
  double radius_ = -1.0, pad_ = 0.0;
  bool scatter_ = false;
};

class GasGroup {
 public:
  explicit GasGroup(const Tree& tree) : tree_(&tree) {}

  // Gathers are selected from `region` when it covers them (nullptr: always
  // from the tree). The region must outlive the gathers.
  void use_region(const GasRegion* region) { region_ = region; }

  // For gather queries (x, h) of targets within `extent` of `centre` with
  // h <= h_reach.
  void gather_spheres(const Vec3& centre, double extent, double h_reach) {
    gather(centre, extent + h_reach, extent, false);
  }
  // For pair queries (|dx| < max(h, h_j)) of targets within `extent` of
  // `centre` with h <= h_reach.
  void gather_pairs(const Vec3& centre, double extent, double h_reach) {
    gather(centre, extent + h_reach, extent, true);
  }
  // Back to a pass-through: every query goes to the tree.
  void clear() {
    c_.n = 0;
    radius_ = -1.0;
    from_region_ = false;
  }
  std::size_t size() const { return c_.n; }
  // Whether the last gather was selected from the region (tests, benchmarks).
  bool from_region() const { return from_region_; }

  template <class F>
  void for_each_in_sphere(const Vec3& x, double r, F&& f) const {
    if (!covers(x, r, false)) return tree_->for_each_in_sphere(x, r, f);
    scan<false>(x, r * r, f);
  }

  template <class F>
  void for_each_pair_candidate(const Vec3& x, double h, F&& f) const {
    if (!covers(x, h, true)) return tree_->for_each_pair_candidate(x, h, f);
    scan<true>(x, h * h, f);
  }

 private:
  // Rounding slack on the covering tests: the distances are computed, not exact.
  static constexpr double kSlack = 1e-9;

  void gather(const Vec3& centre, double radius, double pad, bool scatter) {
    c_.n = 0;
    centre_ = centre;
    scatter_ = scatter;
    const double r = radius * (1.0 + 2.0 * kSlack);
    const double p = pad * (1.0 + 2.0 * kSlack) + kSlack * radius;
    from_region_ = region_ && region_->covers(*tree_, centre, r, p, scatter);
    if (from_region_)
      tree_->filter_gas(region_->candidates(), centre, r, p, scatter, c_);
    else
      tree_->collect_gas(centre, r, p, scatter, c_);
    radius_ = radius;
    pad_ = pad;
    // Room for every candidate, and 8 more for the scan's whole-vector stores.
    const std::size_t room = c_.n + 8;
    if (dx_.size() < room)
      for (auto* v : {&dx_, &dy_, &dz_, &d2_}) v->resize(c_.j.size() + 8);
    if (hit_.size() < room) hit_.resize(c_.j.size() + 8);
  }

  // f(j, dx, r2) for the candidates with r2 < lim2 (pairs: < max(lim2, h_j^2)),
  // in list order: offsets and distances for all candidates in one
  // vectorisable loop, the hits compacted without branches, then the calls.
  template <bool kPairs, class F>
  void scan(const Vec3& x, double lim2, F&& f) const {
    if (tree_->box_size() > 0.0) scan<kPairs, true>(x, lim2, f);
    else scan<kPairs, false>(x, lim2, f);
  }
  template <bool kPairs, bool kPeriodic, class F>
  void scan(const Vec3& x, double lim2, F&& f) const {
    const std::size_t n = c_.n;
    const double box = tree_->box_size();
    const double x0 = x[0], x1 = x[1], x2 = x[2];
    const double *px = c_.x.data(), *py = c_.y.data(), *pz = c_.z.data(), *ph = c_.h.data();
    const std::uint32_t* pj = c_.j.data();
    double *ox = dx_.data(), *oy = dy_.data(), *oz = dz_.data(), *od = d2_.data();
    std::uint32_t* oj = hit_.data();
    std::size_t nh = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    // Eight candidates at a time; the hits' offsets, distances and indices
    // are packed in list order. The same operations as the scalar loop below
    // (simd::Image8, simd::norm2), so both give the same bits.
    const simd::Image8 image(kPeriodic ? box : 0.0);
    const __m512d vx0 = _mm512_set1_pd(x0), vx1 = _mm512_set1_pd(x1), vx2 = _mm512_set1_pd(x2);
    const __m512d vlim2 = _mm512_set1_pd(lim2);
    for (std::size_t k = 0; k < n; k += 8) {
      const __mmask8 live = simd::first_lanes(n - k);
      const __m512d a = image(_mm512_sub_pd(_mm512_maskz_loadu_pd(live, px + k), vx0));
      const __m512d b = image(_mm512_sub_pd(_mm512_maskz_loadu_pd(live, py + k), vx1));
      const __m512d c = image(_mm512_sub_pd(_mm512_maskz_loadu_pd(live, pz + k), vx2));
      const __m512d d2 = simd::norm2(a, b, c);
      __m512d lim = vlim2;
      if constexpr (kPairs) {  // std::max(lim2, h_j^2)
        const __m512d hj = _mm512_maskz_loadu_pd(live, ph + k), hj2 = _mm512_mul_pd(hj, hj);
        lim = _mm512_mask_mov_pd(vlim2, _mm512_cmp_pd_mask(vlim2, hj2, _CMP_LT_OQ), hj2);
      }
      const __mmask8 m = _mm512_mask_cmp_pd_mask(live, d2, lim, _CMP_LT_OQ);
      simd::store_packed(ox + nh, m, a);
      simd::store_packed(oy + nh, m, b);
      simd::store_packed(oz + nh, m, c);
      simd::store_packed(od + nh, m, d2);
      simd::store_packed(oj + nh, m, _mm256_maskz_loadu_epi32(live, pj + k));
      nh += static_cast<std::size_t>(__builtin_popcount(m));
    }
#else
    // The tree's minimum image (Tree::wrap) as selects. Every candidate is
    // written at slot nh, which is kept when it is a hit: no branch.
    const double half = 0.5 * box;
    const auto image = [box, half](double d) {
      if constexpr (kPeriodic) {
        d = d > half ? d - box : d;
        return d < -half ? d + box : d;
      } else {
        return d;
      }
    };
    for (std::size_t k = 0; k < n; ++k) {
      const double a = image(px[k] - x0), b = image(py[k] - x1), c = image(pz[k] - x2);
      const double d2 = a * a + b * b + c * c;
      ox[nh] = a;
      oy[nh] = b;
      oz[nh] = c;
      od[nh] = d2;
      oj[nh] = pj[k];
      nh += kPairs ? d2 < std::max(lim2, ph[k] * ph[k]) : d2 < lim2;
    }
#endif
    for (std::size_t m = 0; m < nh; ++m) f(static_cast<std::size_t>(oj[m]), Vec3{ox[m], oy[m], oz[m]}, od[m]);
  }
  // A query centred at x with radius h is served from the list when the list
  // holds every particle it can find: |x - c| + h <= radius (gather), and for
  // pairs also |x - c| <= pad, so that a j reaching x with its own h_j lies
  // within h_j + pad of the centre.
  bool covers(const Vec3& x, double h, bool pairs) const {
    if (radius_ < 0.0 || (pairs && !scatter_)) return false;
    const double d = image_distance(*tree_, x, centre_);
    if (pairs && d > pad_) return false;
    return d + h <= radius_;
  }

  const Tree* tree_;
  const GasRegion* region_ = nullptr;
  GasCandidates c_;
  mutable std::vector<double> dx_, dy_, dz_, d2_;  // scan scratch
  mutable std::vector<std::uint32_t> hit_;  // the hits' store indices
  Vec3 centre_{};
  double radius_ = -1.0, pad_ = 0.0;
  bool scatter_ = false, from_region_ = false;
};

// Groups of targets: runs of targets consecutive along the tree's
// Peano-Hilbert curve (tree.rank(); the store is put in curve order only at
// synchronisation points, and in a collapse it is far from that order in
// between) whose h differ by at most kGroupHRatio and whose bounding box has a
// half-diagonal of at most kGroupExtent * (smallest h in the run), up to
// kGroupSize targets: a run mixing small and large h would make every small-h
// target scan the large-h targets' reach (docs/performance.md). Each run
// shares one GasGroup gathered for h up to kGroupReach * (largest h): the
// density's h iteration may grow h a little; a query beyond goes to the tree.
inline constexpr std::size_t kGroupSize = 32;
inline constexpr double kGroupExtent = 0.7;
inline constexpr double kGroupHRatio = 1.3;
inline constexpr double kGroupReach = 1.1;

// The runs of `targets` (above): `seq` lists the positions k of targets in
// curve order, and each run is the range [begin, end) of seq; a run of one is
// a target with no valid h yet or alone, which queries the tree itself.
struct TargetRun {
  std::size_t begin, end;
  Vec3 centre;
  double extent, hmax;
};
struct TargetRuns {
  std::vector<std::uint32_t> seq;
  std::vector<TargetRun> runs;
};

// Points taken in one at a time while their support radii stay alike and
// their bounding box (offsets from the first point, minimum image) stays
// small against the smallest radius: the shape rule of runs and blocks.
struct Cluster {
  Vec3 x0, lo{0.0, 0.0, 0.0}, hi{0.0, 0.0, 0.0};
  double hmax, hmin;
  Cluster(const Vec3& x, double h) : x0(x), hmax(h), hmin(h) {}
  // Takes in x with radius h, unless the radii would then differ by more
  // than `ratio` or the box's half-diagonal exceed `extent` times the
  // smallest radius (then nothing changes).
  bool admit(const Tree& tree, const Vec3& x, double h, double ratio, double extent) {
    Vec3 nlo = lo, nhi = hi;
    for (int k = 0; k < 3; ++k) {
      const double d = tree.minimum_image(x[k] - x0[k]);
      nlo[k] = std::min(nlo[k], d);
      nhi[k] = std::max(nhi[k], d);
    }
    const double hM = std::max(hmax, h), hm = std::min(hmin, h);
    if (hM > ratio * hm) return false;
    const double ex = nhi[0] - nlo[0], ey = nhi[1] - nlo[1], ez = nhi[2] - nlo[2];
    if (0.25 * (ex * ex + ey * ey + ez * ez) > extent * extent * hm * hm) return false;
    lo = nlo;
    hi = nhi;
    hmax = hM;
    hmin = hm;
    return true;
  }
  Vec3 centre() const {
    return {x0[0] + 0.5 * (lo[0] + hi[0]), x0[1] + 0.5 * (lo[1] + hi[1]), x0[2] + 0.5 * (lo[2] + hi[2])};
  }
};

// Positions k of targets sorted by their place on the tree's curve (targets
// the tree does not know keep their relative order, after the others).
inline std::vector<std::uint32_t> curve_sequence(const Tree& tree, std::span<const std::size_t> targets) {
  std::vector<std::uint32_t> seq(targets.size());
  for (std::size_t k = 0; k < seq.size(); ++k) seq[k] = static_cast<std::uint32_t>(k);
  const auto& rank = tree.rank();
  const auto place = [&](std::uint32_t k) -> std::uint64_t {
    const std::size_t i = targets[k];
    return i < rank.size() ? rank[i] : std::uint64_t(rank.size()) + k;
  };
  bool sorted = true;
  for (std::size_t k = 1; k < seq.size() && sorted; ++k) sorted = place(seq[k - 1]) < place(seq[k]);
  if (!sorted) std::sort(seq.begin(), seq.end(), [&](auto a, auto b) { return place(a) < place(b); });
  return seq;
}

inline TargetRuns target_runs(const Tree& tree, std::span<const Vec3> pos, std::span<const double> h,
                              std::span<const std::size_t> targets) {
  TargetRuns out{curve_sequence(tree, targets), {}};
  const std::vector<std::uint32_t>& seq = out.seq;
  std::vector<TargetRun>& runs = out.runs;
  const auto valid = [&](std::size_t i) { return h[i] > 0.0 && std::isfinite(h[i]); };
  const auto target = [&](std::size_t m) { return targets[seq[m]]; };
  std::size_t a = 0;
  while (a < seq.size()) {
    const std::size_t ia = target(a);
    if (!valid(ia)) {
      runs.push_back({a, a + 1, {}, 0.0, 0.0});
      ++a;
      continue;
    }
    // Grow the run while its h stay alike and its box small against its smallest h.
    Cluster cl(pos[ia], h[ia]);
    std::size_t b = a + 1;
    for (; b < seq.size() && b - a < kGroupSize; ++b) {
      const std::size_t ib = target(b);
      if (!valid(ib) || !cl.admit(tree, pos[ib], h[ib], kGroupHRatio, kGroupExtent)) break;
    }
    if (b - a == 1) {
      runs.push_back({a, a + 1, {}, 0.0, 0.0});
      ++a;
      continue;
    }
    const Vec3 centre = cl.centre();
    double extent = 0.0;
    for (std::size_t m = a; m < b; ++m) extent = std::max(extent, image_distance(tree, pos[target(m)], centre));
    runs.push_back({a, b, centre, extent, cl.hmax});
    a = b;
  }
  return out;
}

// Blocks of consecutive runs whose groups take their candidates from one
// region (GasRegion): up to kBlockRuns runs whose centres lie within a box of
// half-diagonal kBlockExtent * (smallest run hmax) and whose hmax differ by at
// most kBlockHRatio. The region's radius and pad cover every group of the
// block, so its one tree walk replaces theirs (docs/performance.md).
inline constexpr std::size_t kBlockRuns = 16;
inline constexpr double kBlockExtent = 1.0;
inline constexpr double kBlockHRatio = 1.5;

struct RunBlock {
  std::size_t begin, end;  // range of runs
  Vec3 centre;
  double radius, pad;      // radius < 0: no region (a block of one group)
};

inline std::vector<RunBlock> run_blocks(const Tree& tree, const std::vector<TargetRun>& runs, bool pairs) {
  const auto grouped = [&](std::size_t r) { return runs[r].end - runs[r].begin > 1; };
  std::vector<RunBlock> blocks;
  std::size_t a = 0;
  while (a < runs.size()) {
    std::size_t b = a;
    std::size_t n_grouped = 0;
    Cluster cl({}, 0.0);
    for (; b < runs.size() && b - a < kBlockRuns; ++b) {
      if (!grouped(b)) continue;  // a lone target walks the tree; it does not shape the block
      const TargetRun& run = runs[b];
      if (n_grouped == 0) cl = Cluster(run.centre, run.hmax);
      else if (!cl.admit(tree, run.centre, run.hmax, kBlockHRatio, kBlockExtent)) break;
      ++n_grouped;
    }
    RunBlock blk{a, b, {}, -1.0, 0.0};
    if (n_grouped > 1) {
      blk.centre = cl.centre();
      double radius = 0.0, pad = 0.0;
      for (std::size_t r = a; r < b; ++r) {
        if (!grouped(r)) continue;
        const TargetRun& run = runs[r];
        const double d = image_distance(tree, run.centre, blk.centre);
        radius = std::max(radius, d + run.extent + (pairs ? 1.0 : kGroupReach) * run.hmax);
        pad = std::max(pad, d + run.extent);
      }
      // Margins well above the groups' own rounding slack (GasGroup::gather).
      blk.radius = radius * (1.0 + 1e-6);
      blk.pad = pad * (1.0 + 1e-6) + 1e-6 * blk.radius;
    }
    blocks.push_back(blk);
    a = b;
  }
  return blocks;
}

// body(finder, k) for every target i = targets[k], where finder answers i's queries
// exactly as `tree` would (gather spheres, or with `pairs` pair queries);
// targets with no valid h yet, or alone in their run, use the tree itself.
// With `threads`, the blocks of runs are shared between the threads
// (core/threads.hpp): body must then write only what belongs to target k.
// on_block(ks): before the bodies of each block, on the thread that runs
// them, with the block's k in the order its bodies run.
template <class Body, class OnBlock>
void visit_target_blocks(const Tree& tree, std::span<const Vec3> pos, std::span<const double> h,
                         std::span<const std::size_t> targets, bool pairs, bool threads, OnBlock&& on_block,
                         Body&& body) {
  const TargetRuns tr = target_runs(tree, pos, h, targets);
  const std::vector<TargetRun>& runs = tr.runs;
  const std::vector<RunBlock> blocks = run_blocks(tree, runs, pairs);
  struct Scratch {
    GasRegion region;
    GasGroup group;
  };
  const auto visit = [&](Scratch& s, std::size_t bi) {
    const RunBlock& blk = blocks[bi];
    if (blk.radius > 0.0) {
      s.region.gather(tree, blk.centre, blk.radius, blk.pad, pairs);
      s.group.use_region(&s.region);
    } else {
      s.group.use_region(nullptr);
    }
    const std::size_t first = runs[blk.begin].begin;
    on_block(std::span<const std::uint32_t>(tr.seq.data() + first, runs[blk.end - 1].end - first));
    for (std::size_t r = blk.begin; r < blk.end; ++r) {
      const TargetRun& run = runs[r];
      if (run.end - run.begin == 1) {
        body(tree, std::size_t(tr.seq[run.begin]));
        continue;
      }
      if (pairs) s.group.gather_pairs(run.centre, run.extent, run.hmax);
      else s.group.gather_spheres(run.centre, run.extent, kGroupReach * run.hmax);
      for (std::size_t m = run.begin; m < run.end; ++m) body(s.group, std::size_t(tr.seq[m]));
    }
  };
  const auto make = [&] { return Scratch{GasRegion{}, GasGroup(tree)}; };
  if (threads) {
    parallel_for(blocks.size(), make, visit);
    return;
  }
  Scratch s = make();
  for (std::size_t b = 0; b < blocks.size(); ++b) visit(s, b);
}

template <class Body>
void visit_targets(const Tree& tree, std::span<const Vec3> pos, std::span<const double> h,
                   std::span<const std::size_t> targets, bool pairs, bool threads, Body&& body) {
  visit_target_blocks(tree, pos, h, targets, pairs, threads, [](std::span<const std::uint32_t>) {}, body);
}

}  // namespace mpsph::tree
