#pragma once
// Hydrodynamical accelerations and entropy generation (physics.md §2.4–2.6):
// entropy-conserving equation of motion with grad-h terms, GADGET-2 signal
// velocity viscosity with Balsara switch and viscosity limiter.
//
// For each active gas particle i, every gas j with r_ij < max(H_i, H_j)
// contributes (active or not), so with all particles active each pair enters
// twice with exactly antisymmetric terms: every per-pair quantity is computed
// from expressions symmetric in (i, j), and momentum is conserved to round-off.
//
// Inputs: Density, SmoothingLength, GradHFactor, Pressure, SoundSpeed,
// BalsaraFactor of all gas (inactive ones as last computed / predicted; with
// `on_read`, the last three as computed on first read, thermo.hpp),
// and, for the viscosity limiter, each gas particle's current step length
// dt_gas[j] (step_lengths.hpp; empty: no limiter).
// Outputs for active particles: HydroAcceleration, EntropyRate (dA/dt),
// MaxSignalVelocity; with `pairs_out`, each target's neighbours for the
// limiter (pair_lists.hpp).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/kernel.hpp"
#include "mpsph/sph/neighbours.hpp"
#include "mpsph/sph/pair_lists.hpp"
#include "mpsph/sph/params.hpp"
#include "mpsph/sph/step_lengths.hpp"
#include "mpsph/sph/thermo.hpp"

namespace mpsph::sph {

struct ForceReport {
  std::size_t n_particles = 0;
  std::size_t n_pairs = 0;          // interacting (i, j) pairs summed over active i
  std::size_t n_limited = 0;        // pairs where the viscosity limiter bit
  // With one-sided decoupling, particle i's density counts neighbours j that
  // the symmetric force exclusion drops: the thermal energy i gains from
  // their approach, m_i P_i/(rho_i^2 Omega_i) m_j v_ij.grad_i W_ij(h_i), has
  // no matching work on the velocities. Summed over active i, times the
  // step dt_gas[i]: the energy the decoupled equations do not conserve this
  // step (0 without decoupling or without step lengths).
  double unbalanced_energy = 0.0;
};

namespace detail {
inline double pressure_term(double f, double p, double rho) { return f * p / (rho * rho); }

// One target's interacting neighbours (r > 0, not excluded) with the fields
// of j the pair terms read, as arrays: the terms are then evaluated for all
// pairs in one vectorised loop and summed in neighbour order afterwards, so
// the sums are those of a pair-by-pair loop, bit for bit. Kept per thread.
struct ForcePairs {
  std::vector<double> dx, dy, dz, r2, h, rho, c, fb, f, p, m, vx, vy, vz, dt;  // f: GradHFactor, p: pressure
  std::vector<std::uint32_t> j;  // the neighbours' indices
  // The loop's results per pair.
  std::vector<double> fac, dadt, vsig, limited;  // limited: 1 where the viscosity limiter bit
  std::size_t n = 0;
  void reserve_more() {
    if (n >= dx.size()) [[unlikely]] grow();
  }
  [[gnu::noinline]] void grow() {
    const std::size_t cap = std::max<std::size_t>(2 * dx.size(), 64);
    for (auto* v : {&dx, &dy, &dz, &r2, &h, &rho, &c, &fb, &f, &p, &m, &vx, &vy, &vz, &dt, &fac, &dadt, &vsig, &limited})
      v->resize(cap);
    j.resize(cap);
  }
};

// The per-pair terms of target i (h, rho, c, m, pressure term, Balsara
// factor, velocity, step) against every pair of b: the expressions of the
// pair-by-pair form with each branch a select, vectorised over the pairs.
template <bool kLimiter>
void force_pair_terms(ForcePairs& b, double hi, double rhoi, double ci, double mi, double termi, double fbi,
                      const Vec3& vi, double art_visc, double dti) {
  const std::size_t np = b.n;
  const double vi0 = vi[0], vi1 = vi[1], vi2 = vi[2];
  const double* __restrict bdx = b.dx.data();
  const double* __restrict bdy = b.dy.data();
  const double* __restrict bdz = b.dz.data();
  const double* __restrict br2 = b.r2.data();
  const double* __restrict bh = b.h.data();
  const double* __restrict brho = b.rho.data();
  const double* __restrict bc = b.c.data();
  const double* __restrict bfb = b.fb.data();
  const double* __restrict bf = b.f.data();
  const double* __restrict bp = b.p.data();
  const double* __restrict bm = b.m.data();
  const double* __restrict bvx = b.vx.data();
  const double* __restrict bvy = b.vy.data();
  const double* __restrict bvz = b.vz.data();
  const double* __restrict bdt = b.dt.data();
  double* __restrict bfac = b.fac.data();
  double* __restrict bdadt = b.dadt.data();
  double* __restrict bvsig = b.vsig.data();
  double* __restrict blim = b.limited.data();
#pragma omp simd
  for (std::size_t m = 0; m < np; ++m) {
    const double r = std::sqrt(br2[m]);
    const double dwi = kernel::dw_dr(r, hi);
    const double dwj = kernel::dw_dr(r, bh[m]);
    const double dw_mean = 0.5 * (dwi + dwj);
    // r_ij = -dx, v_ij = v_i - v_j
    const double dv0 = vi0 - bvx[m], dv1 = vi1 - bvy[m], dv2 = vi2 - bvz[m];
    const double vdotr = -(bdx[m] * dv0 + bdy[m] * dv1 + bdz[m] * dv2);
    const double w = vdotr < 0.0 ? vdotr / r : 0.0;
    const double vsig = ci + bc[m] - 3.0 * w;
    const double rho_mean = 0.5 * (rhoi + brho[m]);
    double visc = w < 0.0 ? -0.5 * art_visc * vsig * w / rho_mean * 0.5 * (fbi + bfb[m]) : 0.0;
    double lim = 0.0;
    if constexpr (kLimiter) {
      const double dt = std::max(dti, bdt[m]);
      const double dws = dwi + dwj;
      const double cap = vdotr / ((mi + bm[m]) * dws * r * dt);
      const bool bites = w < 0.0 && dt > 0.0 && dws < 0.0 && cap < visc;
      visc = bites ? cap : visc;
      lim = bites ? 1.0 : 0.0;
    }
    const double termj = pressure_term(bf[m], bp[m], brho[m]);
    bfac[m] = bm[m] * ((termi * dwi + termj * dwj) + visc * dw_mean) / r;
    bdadt[m] = bm[m] * visc * dw_mean * vdotr / r;
    bvsig[m] = vsig;
    blim[m] = lim;
  }
}
}  // namespace detail

template <NeighbourFinder Finder, PairExclusion Excl = NoExclusion>
ForceReport compute_forces(ParticleStore& store, const Finder& finder, const Params& p,
                           std::span<const std::size_t> active, StepLengths dt_gas,
                           const Excl& excl = {}, PairLists* pairs_out = nullptr,
                           const ThermoOnRead* on_read = nullptr) {
  const GasState g = bind_gas(store);
  const bool limiter = p.viscosity_limiter && !dt_gas.empty();
  if (!dt_gas.empty() && dt_gas.size() != g.n)
    throw Error("SPH forces: step-length array has " + std::to_string(dt_gas.size()) + " entries for " +
                std::to_string(g.n) + " gas particles");
  ForceReport rep;
  rep.n_particles = active.size();

  for (const std::size_t i : active)
    if (i >= g.n) throw Error("SPH forces: active index " + std::to_string(i) + " is not a gas particle");
  // Targets run on several threads: counts are atomic, and the unbalanced
  // energy is kept per target and summed in target order.
  std::atomic<std::size_t> n_pairs{0}, n_limited{0};
  std::vector<double> unbalanced(Excl::enabled && !dt_gas.empty() ? active.size() : 0);
  if (pairs_out) pairs_out->prepare(active);
  visit_gas_targets(finder, g, active, true, /*threads=*/true, [&](const auto& near, const std::size_t k) {
    const std::size_t i = active[k];
    if (on_read) on_read->ensure(i);
    const double hi = g.hsml[i], rhoi = g.rho[i], ci = g.sound[i], mi = g.mass[i];
    const double termi = detail::pressure_term(g.grad_h[i], g.pressure[i], rhoi);
    const double fbi = g.balsara[i];
    const Vec3& vi = g.vel[i];
    Vec3 acc{0.0, 0.0, 0.0};
    double dadt_sum = 0.0, vsig_max = 0.0, unbalanced_sum = 0.0;
    std::size_t pairs = 0, limited = 0;

    thread_local detail::ForcePairs b;
    b.n = 0;
    near.for_each_pair_candidate(g.pos[i], hi, [&](auto jj, const Vec3& dx, double r2) {
      const auto j = static_cast<std::size_t>(jj);
      if (j >= g.n || j == i) return;
      const double hj = g.hsml[j];
      const double hmax = std::max(hi, hj);
      if (r2 >= hmax * hmax) return;
      if constexpr (Excl::enabled) {
        const bool i_ignores_j = excl(i, j);
        if (i_ignores_j || excl(j, i)) {
          if (!i_ignores_j && r2 < hi * hi && r2 > 0.0) {  // j is in i's density, not in its force
            const double r = std::sqrt(r2);
            const Vec3 dv{vi[0] - g.vel[j][0], vi[1] - g.vel[j][1], vi[2] - g.vel[j][2]};
            unbalanced_sum -= g.mass[j] * kernel::dw_dr(r, hi) * (dx[0] * dv[0] + dx[1] * dv[1] + dx[2] * dv[2]) / r;
          }
          return;
        }
      }
      if (pairs_out) pairs_out->of(k).push_back(static_cast<std::uint32_t>(j));  // (the limiter's neighbours)
      if (r2 <= 0.0) {  // coincident particles have no line of centres
        if (on_read) on_read->ensure(j);  // (the limiter lists it)
        return;
      }
      b.reserve_more();
      const std::size_t m = b.n++;
      b.j[m] = static_cast<std::uint32_t>(j);
      b.dx[m] = dx[0];
      b.dy[m] = dx[1];
      b.dz[m] = dx[2];
      b.r2[m] = r2;
      b.h[m] = hj;
      b.rho[m] = g.rho[j];
      b.f[m] = g.grad_h[j];
      b.m[m] = g.mass[j];
      b.vx[m] = g.vel[j][0];
      b.vy[m] = g.vel[j][1];
      b.vz[m] = g.vel[j][2];
      b.dt[m] = limiter ? dt_gas[j] : 0.0;
    });

    // The fields that may be computed on first read, after one check per
    // neighbour (every particle the limiter lists, and may wake, is then up
    // to date).
    if (on_read) on_read->ensure(b.j.data(), b.n);
    for (std::size_t m = 0; m < b.n; ++m) {
      const std::uint32_t j = b.j[m];
      b.c[m] = g.sound[j];
      b.fb[m] = g.balsara[j];
      b.p[m] = g.pressure[j];
    }
    if (limiter) detail::force_pair_terms<true>(b, hi, rhoi, ci, mi, termi, fbi, vi, p.art_visc, dt_gas[i]);
    else detail::force_pair_terms<false>(b, hi, rhoi, ci, mi, termi, fbi, vi, p.art_visc, 0.0);
    const std::size_t np = b.n;
    const double *bdx = b.dx.data(), *bdy = b.dy.data(), *bdz = b.dz.data();
    const double *bfac = b.fac.data(), *bdadt = b.dadt.data(), *bvsig = b.vsig.data(), *blim = b.limited.data();
    // a_i = -sum m_j [...] grad_i W, grad_i W = W' r_ij / r = -W' dx / r;
    // summed in neighbour order.
    for (std::size_t m = 0; m < np; ++m) {
      acc[0] += bfac[m] * bdx[m];
      acc[1] += bfac[m] * bdy[m];
      acc[2] += bfac[m] * bdz[m];
      dadt_sum += bdadt[m];
      vsig_max = std::max(vsig_max, bvsig[m]);
      limited += blim[m] != 0.0;
    }
    pairs = np;

    g.acc[i] = acc;
    g.dadt[i] = 0.5 * (p.gamma - 1.0) / std::pow(rhoi, p.gamma - 1.0) * dadt_sum;
    // A particle with no (coupled) pair still carries its own sound: the
    // Courant step never exceeds H / c_i. With any pair, c_i + c_j > c_i, so
    // this bound never binds there (standard SPH is unchanged).
    g.vsig_max[i] = std::max(vsig_max, ci);
    n_pairs += pairs;
    n_limited += limited;
    if (!unbalanced.empty()) unbalanced[k] = mi * termi * unbalanced_sum * dt_gas[i];
  });
  rep.n_pairs = n_pairs;
  rep.n_limited = n_limited;
  for (const double e : unbalanced) rep.unbalanced_energy += e;
  return rep;
}

}  // namespace mpsph::sph
