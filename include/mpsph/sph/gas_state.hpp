#pragma once
// Raw-pointer view of the gas columns used by the SPH loops. The columns live
// in the ParticleStore (Family::Gas, index i in [0, n_gas())); bind_gas adds
// the ones that do not exist yet. Pointers are valid until the store is
// resized or reordered, so bind again after any such operation.

#include <cstddef>
#include <cstdint>
#include <string>

#include "mpsph/core/particles.hpp"

namespace mpsph::sph {

// Column names. The first four are snapshot datasets (snapshot-format.md §8.2).
namespace field {
inline constexpr const char* density = "Density";
inline constexpr const char* hsml = "SmoothingLength";  // support radius H
inline constexpr const char* entropy = "Entropy";       // A = P / rho^gamma
inline constexpr const char* internal_energy = "InternalEnergy";
inline constexpr const char* pressure = "Pressure";
inline constexpr const char* sound_speed = "SoundSpeed";
inline constexpr const char* grad_h = "GradHFactor";  // f_i of physics.md §2.2
inline constexpr const char* div_v = "VelocityDivergence";
inline constexpr const char* curl_v = "VelocityCurlMagnitude";
inline constexpr const char* balsara = "BalsaraFactor";
inline constexpr const char* hydro_acc = "HydroAcceleration";
inline constexpr const char* entropy_rate = "EntropyRate";  // dA/dt
// A at the midpoint of the particle's step: what the kicks advance and the
// drift predicts A from (added by the integrator, sim/).
inline constexpr const char* entropy_mid = "EntropyMidStep";
inline constexpr const char* max_vsig = "MaxSignalVelocity";
// The epoch in which Pressure, SoundSpeed, InternalEnergy and BalsaraFactor
// were last computed (sph::ThermoOnRead); 0: never.
inline constexpr const char* thermo_epoch = "ThermoEpoch";
// If this Gas-family Vec3 column exists, the loops use it as the velocity
// (the integrator's predicted velocity at the current time); else Velocities.
inline constexpr const char* predicted_velocity = "PredictedVelocity";
}  // namespace field

struct GasState {
  std::size_t n = 0;  // number of gas particles
  const Vec3* pos = nullptr;
  const Vec3* vel = nullptr;
  const double* mass = nullptr;
  const std::uint64_t* id = nullptr;
  double* rho = nullptr;
  double* hsml = nullptr;
  double* entropy = nullptr;
  double* u = nullptr;
  double* pressure = nullptr;
  double* sound = nullptr;
  double* grad_h = nullptr;
  double* div_v = nullptr;
  double* curl_v = nullptr;
  double* balsara = nullptr;
  Vec3* acc = nullptr;
  double* dadt = nullptr;
  double* vsig_max = nullptr;
};

// Adds the SPH gas columns if missing and returns pointers to them.
GasState bind_gas(ParticleStore& store);

// "gas particle ID 17 (index 3) at (x, y, z)", for error messages.
std::string describe_gas_particle(const GasState& g, std::size_t i);

}  // namespace mpsph::sph
