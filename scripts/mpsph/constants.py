"""Physical constants in cgs, GADGET-2 values (mirror of include/mpsph/core/constants.hpp)."""

G_CGS = 6.672e-8
PROTON_MASS_G = 1.6726e-24
BOLTZMANN_CGS = 1.3806e-16
SOLAR_MASS_G = 1.989e33
SECONDS_PER_YEAR = 3.155e7
KPC_CM = 3.085678e21
MPC_CM = 3.085678e24

GAMMA = 5.0 / 3.0
HYDROGEN_MASS_FRACTION = 0.76
MU_NEUTRAL = 4.0 / (1.0 + 3.0 * HYDROGEN_MASS_FRACTION)
MU_IONISED = 4.0 / (3.0 + 5.0 * HYDROGEN_MASS_FRACTION)
# The T <-> u convention switches from MU_NEUTRAL to MU_IONISED here (physics.md §1).
IONISATION_TEMPERATURE_K = 1.0e4

# Julian year as used by the snapshot spec for the StarFormationRate conversion
# factor (section 8.2: 1.989e33 / 3.15576e7); readers only compare it to 0.1 %.
SECONDS_PER_JULIAN_YEAR = 3.15576e7

# S06 star-formation thresholds (physical), physics.md section 0.
T_STAR_K = 4.0e4
RHO_STAR_CGS = 7.0e-26

# Solar metallicity (metal mass fraction) of the SD93 cooling tables' [Fe/H] = log10(Z / Z☉) axis
# (cooling.hpp solar_metallicity, physics.md §5); S06 Fig. 9 plots mean Z in these units.
SOLAR_METALLICITY = 0.02
