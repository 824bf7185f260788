"""Analysis definitions of physics.md section 9 (S06 hot/cold split, disc frame, profiles,
Table 1 baryon and metal fractions).

All functions work on plain numpy arrays in code units (h-scaled, as stored in
snapshots) unless a docstring says otherwise.
"""

from .baryons import MetalBudget, centre_of_mass_velocity, metal_budget, unbound_mask
from .entropy import (a_crit, density_to_internal, entropy_from_u, hot_cold_split,
                      mu_for_temperature, temperature_from_u, u_from_temperature)
from .frame import (angular_momentum_axis, disc_frame, rotation_to_z, shrinking_sphere_centre)
from .phase import phase_diagram
from .profiles import annulus_areas, cylindrical_radius, hot_fraction_profile, surface_density_profile

__all__ = [
    "MetalBudget", "centre_of_mass_velocity", "metal_budget", "unbound_mask",
    "a_crit", "density_to_internal", "entropy_from_u", "hot_cold_split", "mu_for_temperature",
    "temperature_from_u", "u_from_temperature", "angular_momentum_axis", "disc_frame", "rotation_to_z",
    "shrinking_sphere_centre", "phase_diagram", "annulus_areas", "cylindrical_radius",
    "hot_fraction_profile", "surface_density_profile",
]
