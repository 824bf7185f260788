#pragma once
// Every physical constant the code uses, in cgs. Values follow GADGET-2
// (allvars.h) so that results can be compared with it number for number;
// see docs/model.md for the sources.

namespace mpsph::constants {

inline constexpr double G_cgs = 6.672e-8;             // cm^3 g^-1 s^-2 (GADGET-2 value)
inline constexpr double proton_mass_g = 1.6726e-24;   // g
inline constexpr double boltzmann_cgs = 1.3806e-16;   // erg K^-1
inline constexpr double solar_mass_g = 1.989e33;      // g
inline constexpr double seconds_per_year = 3.155e7;   // s
inline constexpr double seconds_per_gyr = 3.155e16;   // s
inline constexpr double kpc_cm = 3.085678e21;         // cm
inline constexpr double mpc_cm = 3.085678e24;         // cm
inline constexpr double supernova_energy_erg = 1e51;  // erg per event

inline constexpr double gamma = 5.0 / 3.0;            // adiabatic index of the gas
inline constexpr double gamma_minus_1 = gamma - 1.0;
inline constexpr double hydrogen_mass_fraction = 0.76; // primordial X_H
inline constexpr double helium_mass_fraction = 1.0 - hydrogen_mass_fraction;

// Mean molecular weights of primordial gas (GADGET-2 conventions).
inline constexpr double mu_neutral = 4.0 / (1.0 + 3.0 * hydrogen_mass_fraction);
inline constexpr double mu_ionised = 4.0 / (3.0 + 5.0 * hydrogen_mass_fraction);
// Where the T <-> u convention switches from mu_neutral to mu_ionised, and
// the radiative cooling floor (S06 §2.2.2: no cooling below 10^4 K).
inline constexpr double ionisation_temperature = 1e4;

inline constexpr double pi = 3.14159265358979323846;

}  // namespace mpsph::constants
