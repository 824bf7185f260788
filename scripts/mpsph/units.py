"""Internal unit system (GADGET convention, h-scaled), snapshot-format.md section 6."""

from __future__ import annotations

from dataclasses import dataclass

from . import constants as c


@dataclass(frozen=True)
class Units:
    """Code units: U_L, U_M, U_V in cgs; derived units follow section 6.

    In every run the physical value of a length is ``x * length_cm / h``, of a
    mass ``m * mass_g / h`` (h-exponents of section 8); velocities and specific
    energies carry no h.
    """

    length_cm: float = c.KPC_CM
    mass_g: float = 1.989e43
    velocity_cm_s: float = 1.0e5

    @property
    def time_s(self) -> float:
        return self.length_cm / self.velocity_cm_s

    def time_in_gyr(self, t):
        """Code time of a non-comoving run in h^-1 Gyr (Julian years).

        The code time unit is h^-1 U_L/U_V (physics.md §1: t_phys = t U_t / h),
        so t U_t is already in h^-1 seconds: 0.97779 h^-1 Gyr per code unit
        with the default units. S06 quotes its times in h^-1 Gyr.
        """
        return t * self.time_s / (1e9 * c.SECONDS_PER_JULIAN_YEAR)

    @property
    def density_cgs(self) -> float:
        return self.mass_g / self.length_cm**3

    @property
    def energy_cgs(self) -> float:
        return self.mass_g * self.velocity_cm_s**2

    @property
    def pressure_cgs(self) -> float:
        return self.mass_g / (self.length_cm * self.time_s**2)

    @property
    def specific_energy_cgs(self) -> float:
        return self.velocity_cm_s**2

    def units_group(self) -> dict[str, float]:
        """The exact content of the ``/Units`` group."""
        return {
            "UnitLength_in_cm": self.length_cm,
            "UnitMass_in_g": self.mass_g,
            "UnitVelocity_in_cm_per_s": self.velocity_cm_s,
            "UnitTime_in_s": self.time_s,
            "UnitDensity_in_cgs": self.density_cgs,
            "UnitEnergy_in_cgs": self.energy_cgs,
            "UnitPressure_in_cgs": self.pressure_cgs,
        }

    @classmethod
    def from_attrs(cls, attrs) -> "Units":
        return cls(
            length_cm=float(attrs["UnitLength_in_cm"]),
            mass_g=float(attrs["UnitMass_in_g"]),
            velocity_cm_s=float(attrs["UnitVelocity_in_cm_per_s"]),
        )


GADGET_UNITS = Units()
