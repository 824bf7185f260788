#include "mpsph/core/units.hpp"

#include "mpsph/core/constants.hpp"

namespace mpsph {

double Units::G() const {
  const double t = time_s();
  return constants::G_cgs * mass_g * t * t / (length_cm * length_cm * length_cm);
}

double Units::u_from_temperature(double T, double mu) const {
  return constants::boltzmann_cgs * T /
         (constants::gamma_minus_1 * mu * constants::proton_mass_g) / specific_energy_cgs();
}

double Units::temperature_from_u(double u, double mu) const {
  return u * specific_energy_cgs() * constants::gamma_minus_1 * mu * constants::proton_mass_g /
         constants::boltzmann_cgs;
}

double Units::gas_u(double T) const {
  return u_from_temperature(T, T >= constants::ionisation_temperature ? constants::mu_ionised : constants::mu_neutral);
}

double Units::gas_temperature(double u) const {
  const double t_ionised = temperature_from_u(u, constants::mu_ionised);
  if (t_ionised >= constants::ionisation_temperature) return t_ionised;
  const double t_neutral = temperature_from_u(u, constants::mu_neutral);
  return t_neutral < constants::ionisation_temperature ? t_neutral : constants::ionisation_temperature;
}

}  // namespace mpsph
