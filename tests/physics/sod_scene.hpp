#pragma once
// Sod shock tube in 3-D (periodic box of side 2, interfaces at x = 0 and 1),
// shared by sod_quick.cpp and sod_slow.cpp. The exact Riemann solution and
// the L1 errors of density, velocity and pressure in the window
// 0.6 < x < 1.5 around the x = 1 interface (per-particle means, the metric
// of scripts/hydro_check.py), measured after a run through the global-step
// driver (sph_driver.hpp) or through the full Simulation with the keys of
// params/tests/sod.param.

#include <cmath>
#include <cstdio>
#include <string>

#include "gravity_scene.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "sph_driver.hpp"

namespace mpsph::sod_scene {

// Exact Sod solution (Toro 2009 ch. 4), same algorithm as scripts/mpsph/riemann.py,
// restricted to the Sod states (shock to the right, rarefaction to the left, both at rest).
struct SodExact {
  double g = 5.0 / 3.0, rl = 1.0, pl = 1.0, rr = 0.125, pr = 0.1;
  double p_star = 0, u_star = 0;
  SodExact() {
    const double al = std::sqrt(g * pl / rl), ar = std::sqrt(g * pr / rr);
    auto f = [&](double p, double r0, double p0, double a0, double& df) {
      if (p > p0) {
        const double A = 2 / ((g + 1) * r0), B = (g - 1) / (g + 1) * p0, q = std::sqrt(A / (p + B));
        df = q * (1 - 0.5 * (p - p0) / (p + B));
        return (p - p0) * q;
      }
      df = std::pow(p / p0, -(g + 1) / (2 * g)) / (r0 * a0);
      return 2 * a0 / (g - 1) * (std::pow(p / p0, (g - 1) / (2 * g)) - 1);
    };
    double p = 0.5 * (pl + pr);
    for (int it = 0; it < 100; ++it) {
      double dl, dr;
      const double fl = f(p, rl, pl, al, dl), fr = f(p, rr, pr, ar, dr);
      const double pn = p - (fl + fr) / (dl + dr);
      if (std::abs(pn - p) < 1e-14 * p) break;
      p = pn;
    }
    double d;
    p_star = p;
    u_star = 0.5 * (f(p, rr, pr, ar, d) - f(p, rl, pl, al, d));
  }
  struct State {
    double rho, u, p;
  };
  State at(double s) const {  // s = (x - x0) / t
    const double al = std::sqrt(g * pl / rl), ar = std::sqrt(g * pr / rr);
    if (s <= u_star) {
      if (s <= -al) return {rl, 0.0, pl};
      const double a_star = al * std::pow(p_star / pl, (g - 1) / (2 * g));
      if (s >= u_star - a_star) return {rl * std::pow(p_star / pl, 1 / g), u_star, p_star};
      // Inside the fan (Toro eq. 4.56, u_L = 0).
      const double c = 2 / (g + 1) * (al - 0.5 * (g - 1) * s);
      return {rl * std::pow(c / al, 2 / (g - 1)), 2 / (g + 1) * (al + s), pl * std::pow(c / al, 2 * g / (g - 1))};
    }
    const double shock = ar * std::sqrt((g + 1) / (2 * g) * p_star / pr + (g - 1) / (2 * g));
    if (s >= shock) return {rr, 0.0, pr};
    const double gm = (g - 1) / (g + 1);
    return {rr * (p_star / pr + gm) / (gm * p_star / pr + 1), u_star, p_star};
  }
  double density(double s) const { return at(s).rho; }
};

struct SodErrors {
  double rho = 0, v = 0, p = 0;  // per-particle mean |q - q_exact| of rho, v_x and P = (gamma - 1) rho u
};

// Waves from the x = 0 (= 2) interface stay outside 0.6 < x < 1.5 until t = 0.2.
inline SodErrors l1_errors(const ParticleStore& s, double t) {
  const SodExact exact;
  const auto& pos = s.pos();
  const auto& vel = s.vel();
  const auto& rho = s.get<double>(sph::field::density);
  const auto& u = s.get<double>(sph::field::internal_energy);
  SodErrors e;
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.n_gas(); ++i) {
    const double x = pos[i][0];
    if (x < 0.6 || x > 1.5) continue;
    const auto ex = exact.at((x - 1.0) / t);
    e.rho += std::abs(rho[i] - ex.rho);
    e.v += std::abs(vel[i][0] - ex.u);
    e.p += std::abs((exact.g - 1) * rho[i] * u[i] - ex.p);
    ++count;
  }
  const double n = static_cast<double>(count);
  return {e.rho / n, e.v / n, e.p / n};
}

// Bounds on the BCC lattice through the Simulation, derived in sod_quick.cpp
// (16 cells) and sod_slow.cpp (32 cells) and docs/validation.md.
inline constexpr SodErrors kBound16{0.025, 0.048, 0.029};
inline constexpr SodErrors kBound32{0.013, 0.029, 0.014};
inline bool within(const SodErrors& e, const SodErrors& bound) {
  return e.rho <= bound.rho && e.v <= bound.v && e.p <= bound.p;
}

struct SodResult {
  std::size_t n = 0;
  SodErrors l1;
  double wall = 0;
  long steps = 0;
};

inline const char* lattice_name(ics::LatticeKind k) { return k == ics::LatticeKind::bcc ? "bcc" : "cubic"; }

inline void record(const std::string& scene, const SodResult& r) {
  sph::scene::write_error_row(scene, r.n, "L1_density_t0.2", r.l1.rho, r.wall, r.steps);
  sph::scene::write_error_row(scene, r.n, "L1_velocity_t0.2", r.l1.v, r.wall, r.steps);
  sph::scene::write_error_row(scene, r.n, "L1_pressure_t0.2", r.l1.p, r.wall, r.steps);
}

// The global-step driver (sph_driver.hpp), default sph::Params.
inline SodResult run_driver(std::size_t cells_left, ics::LatticeKind kind) {
  ics::SodOptions opt;
  opt.cells_left = cells_left;
  opt.kind = kind;
  const auto ic = ics::make_sod(opt);
  sph::scene::HydroRun run(ic, sph::Params{});
  const double t_end = 0.2;
  run.run_to(t_end);
  SodResult r{run.store().n_gas(), l1_errors(run.store(), t_end), run.wall_seconds(), run.steps()};
  record(kind == ics::LatticeKind::bcc ? "sod_bcc" : "sod", r);
  std::printf("Sod driver %s cells_left %zu (N=%zu): L1 rho %.4g, v %.4g, P %.4g, %ld steps, %.1f s\n",
              lattice_name(kind), cells_left, r.n, r.l1.rho, r.l1.v, r.l1.p, r.steps, r.wall);
  return r;
}

// The Simulation with the keys of params/tests/sod.param (gravity off,
// individual steps, limiter on, snapshot round trip), read back from the
// t = 0.2 snapshot, as `mpsph run params/tests/sod.param` + hydro_check.py.
// `overrides`: "Key value" lines replacing those keys (sod_slow.cpp's
// sensitivity runs), `tag` names their output folder.
inline SodResult run_simulation(std::size_t cells_left, ics::LatticeKind kind, const std::string& overrides = "",
                                const std::string& tag = "") {
  ics::SodOptions opt;
  opt.cells_left = cells_left;
  opt.kind = kind;
  const auto ic = ics::make_sod(opt);
  ParticleStore s;
  ics::to_store(ic, s);
  io::SnapshotInfo info;
  info.box_size = ic.box_size;
  const std::string name = std::string("sod_") + lattice_name(kind) + "_" + std::to_string(cells_left) + tag;
  const scene::SceneResult res = scene::run_scene(
      name, s,
      scene::override_keys(
          "GravityOn 0\nBoxSize 2\nTimeBegin 0\nTimeMax 0.2\nTimeBetSnapshot 0.2\nTimeBetStatistics 0.05\n"
          "SofteningComovingClass0 0.01\nCourantFac 0.15\nMaxSizeTimestep 0.01\nDesNumNgb 32\n"
          "MaxNumNgbDeviation 2\nArtBulkViscConst 0.8\nTimestepLimiter 1\n",
          overrides),
      info);
  ParticleStore end;
  scene::read_last_snapshot(res.out, end);
  if (end.n_gas() != s.n_gas()) throw Error("sod: the last snapshot lost particles");
  SodResult r{end.n_gas(), l1_errors(end, 0.2), res.wall_seconds, static_cast<long>(res.steps)};
  if (overrides.empty()) record(kind == ics::LatticeKind::bcc ? "sod_bcc_simulation" : "sod_simulation", r);
  std::printf("Sod Simulation %s cells_left %zu (N=%zu)%s%s: L1 rho %.4g, v %.4g, P %.4g, %ld steps, %.1f s\n",
              lattice_name(kind), cells_left, r.n, overrides.empty() ? "" : ", with ",
              overrides.empty() ? "" : overrides.c_str(), r.l1.rho, r.l1.v, r.l1.p, r.steps, r.wall);
  return r;
}

}  // namespace mpsph::sod_scene
