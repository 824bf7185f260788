#pragma once
// The internal unit system (GADGET convention: h-scaled units set by three
// parameters) and conversions at the I/O boundary and for cgs formulas.

namespace mpsph {

struct Units {
  double length_cm = 3.085678e21;  // 1 kpc (read as kpc/h)
  double mass_g = 1.989e43;        // 1e10 Msun (read as 1e10 Msun/h)
  double velocity_cm_s = 1e5;      // 1 km/s
  double hubble = 1.0;             // h of the h-scaled units (HubbleParam)

  double time_s() const { return length_cm / velocity_cm_s; }
  double density_cgs() const { return mass_g / (length_cm * length_cm * length_cm); }
  double energy_cgs() const { return mass_g * velocity_cm_s * velocity_cm_s; }
  double specific_energy_cgs() const { return velocity_cm_s * velocity_cm_s; }
  double pressure_cgs() const { return mass_g / (length_cm * time_s() * time_s()); }

  // Newton's constant in internal units.
  double G() const;

  // Physical cgs values of internal quantities (h folded in, GADGET convention).
  double density_to_cgs(double rho) const { return rho * density_cgs() * hubble * hubble; }
  double time_to_s(double t) const { return t * time_s() / hubble; }
  double mass_to_g(double m) const { return m * mass_g / hubble; }
  double energy_from_erg(double e_erg) const { return e_erg * hubble / energy_cgs(); }

  // Temperature <-> specific internal energy (internal units) for a mean
  // molecular weight mu.
  double u_from_temperature(double T, double mu) const;
  double temperature_from_u(double u, double mu) const;

  // The one T <-> u convention of mpsph (physics.md §1, docs/cooling.md):
  // primordial gas fully ionised (mu_ionised) at T >= 1e4 K and neutral
  // (mu_neutral) below. u between u_neutral(1e4 K) and u_ionised(1e4 K) is
  // the ionisation plateau and reads as 1e4 K. Used by InitGasTemp, the
  // cooling floor and rates, the snapshots' Temperature and every
  // temperature threshold (star formation, feedback phases, A_crit).
  double gas_u(double T) const;
  double gas_temperature(double u) const;
};

}  // namespace mpsph
