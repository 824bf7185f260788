#pragma once
// SPH density and smoothing-length iteration (physics.md §2.2).
//
// For each listed gas particle, H is iterated until the mass in the kernel
// matches DesNumNgb reference masses: N_i = (4pi/3) H^3 rho_i / m_ref,i within
// DesNumNgb +- MaxNumNgbDeviation, m_ref,i = max(m_bar, m_i). For a particle
// no heavier than the mean that is the mass form of physics.md §2.2. A
// heavier one (mass return piles ejecta onto the few hot particles near a
// starburst: 3 m_bar measured in F12-0.5) would meet N m_bar with its own
// self term, (4pi/3) H^3 m_i W(0, H) = (32/3) m_i, and end with no
// neighbour; with m_i as its reference it keeps about DesNumNgb m_i/m_bar.
// The constraint stays H_i^3 rho_i = constant between mass changes, which
// is all the grad-h equations of motion need to conserve energy.
//
// Each pass is one neighbour sweep. A bracket [L, R] is kept from the passes
// that fell short / overshot; Newton steps on N(H) are used while they stay
// inside it (or, unbracketed, while N is within half of the target),
// otherwise H grows/shrinks by 1.26 (unbracketed) or the bracket is bisected
// in H^3. Bisection halves the bracket, so the iteration
// always ends; a particle still unconverged after max_passes, one that finds
// no neighbour at all, or one whose H runs away is an mpsph::Error.
//
// Outputs per particle: Density, SmoothingLength, GradHFactor (f_i),
// VelocityDivergence, VelocityCurlMagnitude. Thermodynamic quantities are
// separate (update_thermodynamics) because at start-up the entropy is only
// known after the density.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>

#include "mpsph/core/error.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/kernel.hpp"
#include "mpsph/sph/neighbours.hpp"
#include "mpsph/sph/params.hpp"

namespace mpsph::sph {

struct DensityReport {
  std::size_t n_particles = 0;
  std::size_t total_passes = 0;   // neighbour sweeps summed over particles
  int max_passes = 0;             // largest number of sweeps one particle needed
  std::size_t n_bisected = 0;     // particles that needed at least one bisection step
  std::size_t n_at_floor = 0;     // accepted at H = min_hsml with too many neighbours
  std::size_t n_bracket_collapsed = 0;  // accepted because the bracket shrank below 1e-3 L
  // Decoupled particles that found too few coupled neighbours and counted
  // all of them instead (kDecoupledGrowthLimit below).
  std::vector<std::size_t> fallback;
};

// A decoupled particle whose H would grow beyond this factor in one call
// while its coupled neighbours still hold less than DesNumNgb particle
// masses has (almost) no coupled gas near it — a hot particle among cold gas
// only, as supernova heating makes them, or a hot particle made heavy by
// ejecta among a few hot ones (it wants DesNumNgb times its own mass): it
// counts all its neighbours this time, as in standard SPH, instead of
// searching the whole volume for coupled gas that may not exist
// (docs/model.md, "Too few coupled neighbours").
inline constexpr double kDecoupledGrowthLimit = 100.0;

namespace detail {

struct DensitySums {
  double rho = 0.0;
  double drho_dh = 0.0;
  double div = 0.0;  // sum m_j W' (r_ij . v_ij) / r
  Vec3 curl{};       // sum m_j W' (r_ij x v_ij) / r
  std::size_t n_ngb = 0;  // neighbours other than the particle itself
};

// One pass's neighbours (r < H, not excluded, j != i) with the fields of j
// the sums read, as arrays: the kernel terms are evaluated for all of them in
// one vectorised loop and summed in neighbour order afterwards, so the sums
// are those of a neighbour-by-neighbour loop, bit for bit. Kept per thread.
struct DensityPairs {
  std::vector<double> dx, dy, dz, r2, m, vx, vy, vz;
  std::vector<double> w, dwdh, fdiv, fcx, fcy, fcz;  // per-neighbour terms
  std::size_t n = 0;
  void reserve_more() {
    if (n >= dx.size()) [[unlikely]] grow();
  }
  [[gnu::noinline]] void grow() {
    const std::size_t cap = std::max<std::size_t>(2 * dx.size(), 64);
    for (auto* v : {&dx, &dy, &dz, &r2, &m, &vx, &vy, &vz, &w, &dwdh, &fdiv, &fcx, &fcy, &fcz}) v->resize(cap);
  }
};

// The terms m_j W, m_j dW/dH and, for r > 0, m_j W'/r times -(dx . dv) and
// -(dx x dv) for every neighbour of b, at support h and velocity vi.
inline void density_pair_terms(DensityPairs& b, double h, const Vec3& vi) {
  const std::size_t n = b.n;
  const double vi0 = vi[0], vi1 = vi[1], vi2 = vi[2];
  const double* __restrict bdx = b.dx.data();
  const double* __restrict bdy = b.dy.data();
  const double* __restrict bdz = b.dz.data();
  const double* __restrict br2 = b.r2.data();
  const double* __restrict bm = b.m.data();
  const double* __restrict bvx = b.vx.data();
  const double* __restrict bvy = b.vy.data();
  const double* __restrict bvz = b.vz.data();
  double* __restrict ow = b.w.data();
  double* __restrict odwdh = b.dwdh.data();
  double* __restrict odiv = b.fdiv.data();
  double* __restrict ocx = b.fcx.data();
  double* __restrict ocy = b.fcy.data();
  double* __restrict ocz = b.fcz.data();
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double r = std::sqrt(br2[k]);
    const double mj = bm[k];
    ow[k] = mj * kernel::w(r, h);
    odwdh[k] = mj * kernel::dw_dh(r, h);
    // r_ij = x_i - x_j = -dx
    const double dv0 = vi0 - bvx[k], dv1 = vi1 - bvy[k], dv2 = vi2 - bvz[k];
    const double fac = mj * kernel::dw_dr(r, h) / r;
    const double dx0 = bdx[k], dx1 = bdy[k], dx2 = bdz[k];
    odiv[k] = fac * -(dx0 * dv0 + dx1 * dv1 + dx2 * dv2);
    ocx[k] = fac * -(dx1 * dv2 - dx2 * dv1);
    ocy[k] = fac * -(dx2 * dv0 - dx0 * dv2);
    ocz[k] = fac * -(dx0 * dv1 - dx1 * dv0);
  }
}

template <class Finder, class Excl>
DensitySums density_sums(const GasState& g, const Finder& finder, std::size_t i, double h, const Excl& excl) {
  DensitySums s;
  s.rho = g.mass[i] * kernel::w(0.0, h);
  s.drho_dh = g.mass[i] * kernel::dw_dh(0.0, h);
  const double h2 = h * h;
  thread_local DensityPairs b;
  b.n = 0;
  finder.for_each_in_sphere(g.pos[i], h, [&](auto jj, const Vec3& dx, double r2) {
    const auto j = static_cast<std::size_t>(jj);
    if (j >= g.n || j == i || r2 >= h2) return;
    if constexpr (Excl::enabled) {
      if (excl(i, j)) return;
    }
    b.reserve_more();
    const std::size_t k = b.n++;
    b.dx[k] = dx[0];
    b.dy[k] = dx[1];
    b.dz[k] = dx[2];
    b.r2[k] = r2;
    b.m[k] = g.mass[j];
    b.vx[k] = g.vel[j][0];
    b.vy[k] = g.vel[j][1];
    b.vz[k] = g.vel[j][2];
  });
  density_pair_terms(b, h, g.vel[i]);
  // In neighbour order; a coincident neighbour (r = 0) has no line of
  // centres and adds to the density only.
  for (std::size_t k = 0; k < b.n; ++k) {
    s.rho += b.w[k];
    s.drho_dh += b.dwdh[k];
    if (b.r2[k] > 0.0) {
      s.div += b.fdiv[k];
      s.curl[0] += b.fcx[k];
      s.curl[1] += b.fcy[k];
      s.curl[2] += b.fcz[k];
    }
  }
  s.n_ngb = b.n;
  return s;
}

inline double grad_h_factor(double h, const DensitySums& s) {
  return 1.0 / (1.0 + h / (3.0 * s.rho) * s.drho_dh);
}

// First guess of H for particles that have none: the H that would enclose
// DesNumNgb masses at the mean density of the gas bounding box. Crude for
// concentrated distributions, but the iteration grows/shrinks by 1.26 per
// pass, which covers many decades within max_passes.
inline double bounding_box_guess(const GasState& g, double m_bar, double n_ngb) {
  Vec3 lo = g.pos[0], hi = g.pos[0];
  double mtot = 0.0;
  for (std::size_t i = 0; i < g.n; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], g.pos[i][k]);
      hi[k] = std::max(hi[k], g.pos[i][k]);
    }
    mtot += g.mass[i];
  }
  const double vol = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  if (!(vol > 0.0)) {
    const double ext = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    return ext > 0.0 ? ext : 1.0;
  }
  return std::cbrt(3.0 * n_ngb * m_bar * vol / (4.0 * std::numbers::pi * mtot));
}

[[noreturn]] inline void density_failure(const GasState& g, std::size_t i, const std::string& what, double h,
                                         const DensitySums& s, int pass) {
  std::ostringstream msg;
  msg.precision(9);
  msg << "SPH density: " << describe_gas_particle(g, i) << ": " << what << " (H = " << h
      << ", neighbours found = " << s.n_ngb << ", rho = " << s.rho << ", after " << pass << " passes)";
  throw Error(msg.str());
}

}  // namespace detail

inline double mean_gas_mass(const ParticleStore& store) {
  double m = 0.0;
  for (std::size_t i = 0; i < store.n_gas(); ++i) m += store.mass()[i];
  return store.n_gas() ? m / static_cast<double>(store.n_gas()) : 0.0;
}

template <NeighbourFinder Finder, PairExclusion Excl = NoExclusion>
DensityReport compute_density(ParticleStore& store, const Finder& finder, const Params& p,
                              std::span<const std::size_t> active, const Excl& excl = {}) {
  const GasState g = bind_gas(store);
  DensityReport rep;
  rep.n_particles = active.size();
  if (active.empty()) return rep;
  const double m_bar = p.mean_gas_mass > 0.0 ? p.mean_gas_mass : mean_gas_mass(store);
  const double n0 = p.des_num_ngb;
  // A deviation of 0 would only be met by luck in floating point: Newton then
  // creeps up on the target from one side without ever closing a bracket.
  const double dev = std::max(p.max_num_ngb_deviation, 1e-9 * n0);
  const double n_lo = n0 - dev, n_hi = n0 + dev;
  const double vol_fac = 4.0 * std::numbers::pi / 3.0;
  double guess = 0.0;  // for targets without an h yet (the first step)
  for (const std::size_t i : active) {
    if (i >= g.n) throw Error("SPH density: active index " + std::to_string(i) + " is not a gas particle");
    if (guess == 0.0 && !(g.hsml[i] > 0.0 && std::isfinite(g.hsml[i])))
      guess = detail::bounding_box_guess(g, m_bar, n0);
  }
  // Targets run on several threads: each writes its own fields; the counts
  // are atomic and the fallback list is sorted, so nothing depends on the
  // thread count.
  std::atomic<std::size_t> n_at_floor{0}, n_bracket_collapsed{0}, total_passes{0}, n_bisected{0};
  std::atomic<int> max_passes{0};
  std::vector<std::size_t> fallback;  // (decoupled runs) particles with almost no coupled neighbour
  visit_gas_targets(finder, g, active, false, /*threads=*/true, [&](const auto& near, const std::size_t k) {
    const std::size_t i = active[k];
    double h = g.hsml[i];
    if (!(h > 0.0) || !std::isfinite(h)) h = guess;
    h = std::max(h, p.min_hsml);
    const double h_start = h;
    const double m_ref = std::max(m_bar, g.mass[i]);
    double left = 0.0, right = 0.0;
    bool bisected = false;
    int pass = 0;
    detail::DensitySums s;
    for (;;) {
      ++pass;
      s = detail::density_sums(g, near, i, h, excl);
      const double n_eff = vol_fac * h * h * h * s.rho / m_ref;
      if (n_eff >= n_lo && n_eff <= n_hi) break;
      if (p.min_hsml > 0.0 && h <= p.min_hsml && n_eff > n_hi) {
        ++n_at_floor;
        break;
      }
      if (n_eff < n_lo) left = std::max(left, h);
      else right = right > 0.0 ? std::min(right, h) : h;
      const bool bracketed = left > 0.0 && right > 0.0;
      if (bracketed && right - left < 1e-3 * left) {
        ++n_bracket_collapsed;
        break;
      }
      if (pass >= p.max_passes)
        detail::density_failure(g, i, s.n_ngb == 0 ? "found no neighbours" : "smoothing length did not converge",
                                h, s, pass);
      const double f = detail::grad_h_factor(h, s);
      const bool newton_ok = std::abs(n_eff - n0) < 0.5 * n0 && std::isfinite(f) && f > 0.0;
      double h_new = newton_ok ? h * (1.0 - (n_eff - n0) * f / (3.0 * n_eff))
                               : (n_eff < n0 ? 1.26 * h : h / 1.26);
      if (newton_ok) h_new = std::clamp(h_new, h / 1.26, 1.26 * h);
      if (bracketed && !(newton_ok && h_new > left && h_new < right)) {
        h_new = std::cbrt(0.5 * (left * left * left + right * right * right));
        bisected = true;
      }
      h_new = std::max(h_new, p.min_hsml);
      if constexpr (Excl::enabled) {
        if (h_new > kDecoupledGrowthLimit * h_start && n_eff < n_lo) {
#pragma omp critical(mpsph_density_fallback)
          fallback.push_back(i);  // done again below, counting everyone
          return;
        }
      }
      if (!std::isfinite(h_new) || h_new > p.max_hsml_growth * h_start || (p.max_hsml > 0.0 && h_new > p.max_hsml))
        detail::density_failure(g, i,
                                s.n_ngb == 0 ? "found no neighbours (smoothing length runs away)"
                                             : "smoothing length runs away",
                                h_new, s, pass);
      h = h_new;
    }
    if (s.n_ngb == 0) detail::density_failure(g, i, "found no neighbours", h, s, pass);
    total_passes += static_cast<std::size_t>(pass);
    for (int m = max_passes.load(); pass > m && !max_passes.compare_exchange_weak(m, pass);) {
    }
    if (bisected) ++n_bisected;

    g.hsml[i] = h;
    g.rho[i] = s.rho;
    g.grad_h[i] = detail::grad_h_factor(h, s);
    g.div_v[i] = -s.div / s.rho;
    g.curl_v[i] = std::sqrt(s.curl[0] * s.curl[0] + s.curl[1] * s.curl[1] + s.curl[2] * s.curl[2]) / s.rho;
  });
  rep.n_at_floor = n_at_floor;
  rep.n_bracket_collapsed = n_bracket_collapsed;
  rep.total_passes = total_passes;
  rep.max_passes = max_passes;
  rep.n_bisected = n_bisected;
  std::sort(fallback.begin(), fallback.end());
  if constexpr (Excl::enabled) {
    if (!fallback.empty()) {
      // (a second call, so that the decoupled loop's code is that of the standard one)
      const DensityReport again = compute_density(store, finder, p, std::span<const std::size_t>(fallback));
      rep.fallback = std::move(fallback);
      rep.total_passes += again.total_passes;
      rep.max_passes = std::max(rep.max_passes, again.max_passes);
    }
  }
  return rep;
}

}  // namespace mpsph::sph
