#pragma once
// Multiphase decoupling of SPH neighbours (Scannapieco et al. 2006 §2.1.1,
// physics.md §4): gas particle i ignores neighbour j when
//   A_i > alpha A_j        (eq. 2: j is much colder, in entropy)
//   and mu_ij < c_ij       (eq. 3: the pair is not inside a shock),
// with mu_ij = w_ij = v_ij . r_ij / |r_ij| for approaching pairs (else 0) and
// c_ij = (c_i + c_j) / 2. Since w_ij <= 0, the literal eq. 3 is always true;
// the paper's stated purpose (keep particles coupled across shocks) needs
// the approach speed |w_ij| compared with c_ij, which is the default
// (ShockTest::Abs); ShockTest::Literal keeps the text's form.
//
// EntropyDecoupling plugs into the loops' PairExclusion hook: density-type
// sums are one-sided (hot ignores cold, cold still counts hot), force-type
// sums drop the pair for both partners. It reads the columns the loops use
// at the same time: Entropy (predicted), PredictedVelocity (or Velocities)
// and SoundSpeed (with `on_read`, as computed on first read: thermo.hpp), and
// the positions with the periodic minimum image.

#include <cmath>
#include <cstddef>
#include <string>

#include "mpsph/core/particles.hpp"
#include "mpsph/sph/gas_state.hpp"
#include "mpsph/sph/thermo.hpp"

namespace mpsph::sph {

enum class ShockTest { Abs, Literal };

// "abs" or "literal" (the DecouplingShockTest parameter); throws mpsph::Error otherwise.
ShockTest parse_shock_test(const std::string& name);

struct DecouplingParams {
  bool on = false;                           // DecouplingOn
  double alpha = 50.0;                       // DecouplingAlpha
  ShockTest shock_test = ShockTest::Abs;     // DecouplingShockTest
};

class EntropyDecoupling {
 public:
  static constexpr bool enabled = true;

  // g must stay bound (no resize/reorder of the store) while this is used.
  // box_size > 0: periodic cube, separations by the minimum image.
  EntropyDecoupling(const GasState& g, double alpha, ShockTest test = ShockTest::Abs, double box_size = 0.0,
                    const ThermoOnRead* on_read = nullptr)
      : pos_(g.pos), vel_(g.vel), entropy_(g.entropy), sound_(g.sound), on_read_(on_read), alpha_(alpha),
        test_(test), box_(box_size) {}

  // True when i ignores j.
  bool operator()(std::size_t i, std::size_t j) const {
    // Written so that alpha = inf (or A_j = 0 with alpha = inf) never excludes.
    if (!(entropy_[i] > alpha_ * entropy_[j])) return false;
    if (test_ == ShockTest::Literal) return true;
    return approach_speed(i, j) < mean_sound_speed(i, j);
  }

  // |w_ij|: approach speed along the line of centres, 0 for receding pairs
  // and coincident particles. Symmetric in (i, j).
  double approach_speed(std::size_t i, std::size_t j) const noexcept {
    double dx[3], dv[3];
    double r2 = 0.0, vdotr = 0.0;
    for (int k = 0; k < 3; ++k) {
      dx[k] = pos_[i][k] - pos_[j][k];
      if (box_ > 0.0) {
        if (dx[k] > 0.5 * box_) dx[k] -= box_;
        else if (dx[k] < -0.5 * box_) dx[k] += box_;
      }
      dv[k] = vel_[i][k] - vel_[j][k];
      r2 += dx[k] * dx[k];
      vdotr += dx[k] * dv[k];
    }
    if (!(r2 > 0.0) || vdotr >= 0.0) return 0.0;
    return -vdotr / std::sqrt(r2);
  }

  double mean_sound_speed(std::size_t i, std::size_t j) const {
    if (on_read_) return 0.5 * ((*on_read_)(i).sound + (*on_read_)(j).sound);
    return 0.5 * (sound_[i] + sound_[j]);
  }
  double alpha() const noexcept { return alpha_; }
  ShockTest shock_test() const noexcept { return test_; }

 private:
  const Vec3* pos_;
  const Vec3* vel_;
  const double* entropy_;
  const double* sound_;
  const ThermoOnRead* on_read_;
  double alpha_;
  ShockTest test_;
  double box_;
};

// Binds the store's gas columns (adding missing ones) and builds the predicate.
EntropyDecoupling make_decoupling(ParticleStore& store, const DecouplingParams& p, double box_size,
                                  const ThermoOnRead* on_read = nullptr);

}  // namespace mpsph::sph
