#include <cmath>
#include <string>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/gravity/gravity.hpp"
#include "mpsph/gravity/softening.hpp"

namespace mpsph::gravity {

void direct_gravity(std::span<const Vec3> pos, std::span<const double> mass, std::span<const double> hsoft,
                    std::span<const std::size_t> active, double G, std::span<Vec3> acc, std::span<double> potential) {
  const std::size_t n = pos.size();
  if (mass.size() != n || hsoft.size() != n || acc.size() != n || (!potential.empty() && potential.size() != n))
    throw Error("direct_gravity: masses, softenings and outputs must have one entry per particle");
  // Sources in SoA layout so the inner loop vectorises.
  std::vector<double> xs(n), ys(n), zs(n), ms(n), hs(n);
  for (std::size_t j = 0; j < n; ++j) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(pos[j][a]))
        throw Error("direct_gravity: particle " + std::to_string(j) + " has a non-finite position");
    if (!(hsoft[j] > 0.0) || !std::isfinite(hsoft[j]))
      throw Error("direct_gravity: particle " + std::to_string(j) + " has invalid softening " + std::to_string(hsoft[j]));
    if (!(mass[j] >= 0.0) || !std::isfinite(mass[j]))
      throw Error("direct_gravity: particle " + std::to_string(j) + " has invalid mass " + std::to_string(mass[j]));
    xs[j] = pos[j][0];
    ys[j] = pos[j][1];
    zs[j] = pos[j][2];
    ms[j] = mass[j];
    hs[j] = hsoft[j];
  }
  for (const std::size_t i : active) {
    if (i >= n) throw Error("direct_gravity: active index " + std::to_string(i) + " out of range");
    const double xi = xs[i], yi = ys[i], zi = zs[i], hi = hs[i];
    double ax = 0.0, ay = 0.0, az = 0.0;
    // The self term has d = 0 and contributes no force.
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = xs[j] - xi, dy = ys[j] - yi, dz = zs[j] - zi;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double g = ms[j] * spline_force_factor(r2, std::max(hi, hs[j]));
      ax += g * dx;
      ay += g * dy;
      az += g * dz;
    }
    acc[i] = {G * ax, G * ay, G * az};
    if (!potential.empty()) {
      double p = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = xs[j] - xi, dy = ys[j] - yi, dz = zs[j] - zi;
        p += ms[j] * spline_potential(dx * dx + dy * dy + dz * dz, std::max(hi, hs[j]));
      }
      // Remove the self-energy m_i phi(0; h_i) = -m_i / eps_i = -kSplinePerPlummer m_i / h_i.
      potential[i] = G * (p + kSplinePerPlummer * ms[i] / hi);
    }
  }
}

}  // namespace mpsph::gravity
