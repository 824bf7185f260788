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
// BalsaraFactor of all gas (inactive ones as last computed / predicted),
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
}  // namespace detail

template <NeighbourFinder Finder, PairExclusion Excl = NoExclusion>
ForceReport compute_forces(ParticleStore& store, const Finder& finder, const Params& p,
                           std::span<const std::size_t> active, StepLengths dt_gas,
                           const Excl& excl = {}, PairLists* pairs_out = nullptr) {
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
    const double hi = g.hsml[i], rhoi = g.rho[i], ci = g.sound[i], mi = g.mass[i];
    const double termi = detail::pressure_term(g.grad_h[i], g.pressure[i], rhoi);
    const double fbi = g.balsara[i];
    const Vec3& vi = g.vel[i];
    Vec3 acc{0.0, 0.0, 0.0};
    double dadt_sum = 0.0, vsig_max = 0.0, unbalanced_sum = 0.0;
    std::size_t pairs = 0, limited = 0;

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
      if (r2 <= 0.0) return;  // coincident particles have no line of centres
      const double r = std::sqrt(r2);
      const double dwi = kernel::dw_dr(r, hi);
      const double dwj = kernel::dw_dr(r, hj);
      const double dw_mean = 0.5 * (dwi + dwj);
      // r_ij = -dx, v_ij = v_i - v_j
      const Vec3 dv{vi[0] - g.vel[j][0], vi[1] - g.vel[j][1], vi[2] - g.vel[j][2]};
      const double vdotr = -(dx[0] * dv[0] + dx[1] * dv[1] + dx[2] * dv[2]);
      const double w = vdotr < 0.0 ? vdotr / r : 0.0;
      const double vsig = ci + g.sound[j] - 3.0 * w;
      vsig_max = std::max(vsig_max, vsig);
      double visc = 0.0;
      if (w < 0.0) {
        const double rho_mean = 0.5 * (rhoi + g.rho[j]);
        visc = -0.5 * p.art_visc * vsig * w / rho_mean * 0.5 * (fbi + g.balsara[j]);
        if (limiter) {
          const double dt = std::max(dt_gas[i], dt_gas[j]);
          const double dws = dwi + dwj;
          if (dt > 0.0 && dws < 0.0) {
            const double cap = vdotr / ((mi + g.mass[j]) * dws * r * dt);
            if (cap < visc) {
              visc = cap;
              ++limited;
            }
          }
        }
      }
      const double termj = detail::pressure_term(g.grad_h[j], g.pressure[j], g.rho[j]);
      const double fac = g.mass[j] * ((termi * dwi + termj * dwj) + visc * dw_mean) / r;
      // a_i = -sum m_j [...] grad_i W, grad_i W = W' r_ij / r = -W' dx / r
      acc[0] += fac * dx[0];
      acc[1] += fac * dx[1];
      acc[2] += fac * dx[2];
      dadt_sum += g.mass[j] * visc * dw_mean * vdotr / r;
      ++pairs;
    });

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
