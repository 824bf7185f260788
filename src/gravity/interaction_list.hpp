#pragma once
// What one group walk accepted, kept as structures of arrays so that every
// member of the group sums it in one vectorisable loop per kind of source:
// monopoles (nodes and single particles, each with its spline support) and
// quadrupole nodes. The lists are reused from group to group: after the
// first few groups they allocate nothing. The sums are `omp simd`
// reductions (-fopenmp-simd): the order of additions is fixed by the build,
// not by the data or the thread count, so results stay reproducible.

#include <cstddef>
#include <vector>

#include "mpsph/core/particles.hpp"
#include "mpsph/gravity/softening.hpp"
#include "mpsph/tree/tree.hpp"

namespace mpsph::gravity::detail {

// Point masses: accepted nodes (at their centre of mass) or the particles of
// opened leaves, with the inverse of their spline support; a pair's support
// is max(h_target, h_source).
struct MonopoleList {
  std::vector<double> x, y, z, m, hinv;

  std::size_t size() const { return x.size(); }
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    m.clear();
    hinv.clear();
  }
  void push(const Vec3& p, double mass, double hsoft) {
    x.push_back(p[0]);
    y.push_back(p[1]);
    z.push_back(p[2]);
    m.push_back(mass);
    hinv.push_back(1.0 / hsoft);
  }

  // Adds the acceleration (per unit G) at t of the entries [b, e), and with
  // `Pot` their potential.
  template <bool Pot>
  void sum(std::size_t b, std::size_t e, const Vec3& t, double hinv_t, double& ax, double& ay, double& az,
           double& pot) const {
    const double* px = x.data();
    const double* py = y.data();
    const double* pz = z.data();
    const double* pm = m.data();
    const double* phinv = hinv.data();
    double sx = 0.0, sy = 0.0, sz = 0.0, sp = 0.0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
    for (std::size_t k = b; k < e; ++k) {
      const double dx = px[k] - t[0], dy = py[k] - t[1], dz = pz[k] - t[2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double hinv_k = phinv[k] < hinv_t ? phinv[k] : hinv_t;
      const double g = pm[k] * spline_force_factor_hinv(r2, hinv_k);
      sx += g * dx;
      sy += g * dy;
      sz += g * dz;
      if constexpr (Pot) sp += pm[k] * spline_potential_hinv(r2, hinv_k);
    }
    ax += sx;
    ay += sy;
    az += sz;
    pot += sp;
  }
};

// Accepted nodes outside every member's softening: monopole plus traceless
// quadrupole about the centre of mass (exact 1/r expansion).
struct QuadrupoleList {
  std::vector<double> x, y, z, m, qxx, qyy, qzz, qxy, qxz, qyz;

  std::size_t size() const { return x.size(); }
  void clear() {
    for (auto* v : {&x, &y, &z, &m, &qxx, &qyy, &qzz, &qxy, &qxz, &qyz}) v->clear();
  }
  void push(const Vec3& c, double mass, const tree::Quadrupole& q) {
    x.push_back(c[0]);
    y.push_back(c[1]);
    z.push_back(c[2]);
    m.push_back(mass);
    qxx.push_back(q[0]);
    qyy.push_back(q[1]);
    qzz.push_back(q[2]);
    qxy.push_back(q[3]);
    qxz.push_back(q[4]);
    qyz.push_back(q[5]);
  }

  template <bool Pot>
  void sum(const Vec3& t, double& ax, double& ay, double& az, double& pot) const {
    const std::size_t n = size();
    double sx = 0.0, sy = 0.0, sz = 0.0, sp = 0.0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
    for (std::size_t k = 0; k < n; ++k) {
      const double dx = x[k] - t[0], dy = y[k] - t[1], dz = z[k] - t[2];
      const double rinv2 = 1.0 / (dx * dx + dy * dy + dz * dz), rinv = std::sqrt(rinv2);
      const double r3 = rinv * rinv2, r5 = r3 * rinv2, r7 = r5 * rinv2;
      const double qdx = qxx[k] * dx + qxy[k] * dy + qxz[k] * dz;
      const double qdy = qxy[k] * dx + qyy[k] * dy + qyz[k] * dz;
      const double qdz = qxz[k] * dx + qyz[k] * dy + qzz[k] * dz;
      const double dqd = dx * qdx + dy * qdy + dz * qdz;
      const double mr3 = m[k] * r3, s = 2.5 * dqd * r7;
      sx += mr3 * dx - qdx * r5 + s * dx;
      sy += mr3 * dy - qdy * r5 + s * dy;
      sz += mr3 * dz - qdz * r5 + s * dz;
      if constexpr (Pot) sp += -m[k] * rinv - 0.5 * dqd * r5;
    }
    ax += sx;
    ay += sy;
    az += sz;
    pot += sp;
  }
};

}  // namespace mpsph::gravity::detail
