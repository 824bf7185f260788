"""Where the baryons and metals are: the S06 Table 1 fractions (physics.md §9).

Plain numpy on arrays in code units. The snapshot-level bookkeeping (which
particle types count, missing datasets) lives in :mod:`mpsph.table1`; here
only the definitions, so that tests can check them on hand-made numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def centre_of_mass_velocity(velocities, masses) -> np.ndarray:
    """Mass-weighted mean velocity of the given particles (all types together).

    The unbound criterion is frame dependent; S06 does not state its frame, and
    the system's own rest frame (physics.md §9) is the one in which an isolated
    collapse's total momentum vanishes.
    """
    v = np.concatenate([np.asarray(x, dtype=np.float64).reshape(-1, 3) for x in velocities])
    m = np.concatenate([np.asarray(x, dtype=np.float64).ravel() for x in masses])
    total = m.sum()
    if total <= 0:
        raise ValueError("centre_of_mass_velocity: no mass")
    return (m[:, None] * v).sum(axis=0) / total


def unbound_mask(velocity, potential, v_frame) -> np.ndarray:
    """True where ½|v - v_frame|² + Φ > 0 (S06 §3.1; thermal energy not counted).

    ``potential`` is the snapshot's per-unit-mass Potential (zero at infinity
    in an isolated run); a particle with exactly zero energy counts as bound.
    """
    w = np.asarray(velocity, dtype=np.float64) - np.asarray(v_frame, dtype=np.float64)
    return 0.5 * np.sum(w * w, axis=1) + np.asarray(potential, dtype=np.float64) > 0.0


@dataclass(frozen=True)
class MetalBudget:
    """Metal masses (code units): gas with A >= A_crit, all gas, stars."""

    hot_gas: float
    gas: float
    stars: float

    @property
    def total(self) -> float:
        return self.gas + self.stars

    @property
    def hot_fraction(self) -> float | None:
        """f_met^hot; None when there are no metals at all (0/0, printed n/a)."""
        return self.hot_gas / self.total if self.total > 0 else None

    @property
    def star_fraction(self) -> float | None:
        """f_met^stars; None when there are no metals at all."""
        return self.stars / self.total if self.total > 0 else None


def metal_budget(gas_mass, gas_metallicity, gas_hot, star_mass, star_metallicity) -> MetalBudget:
    """Metal mass Z m in hot gas, in all gas and in stars.

    ``gas_hot`` is the A >= A_crit mask. The denominator of both S06 fractions
    is the metal mass in gas + stars at the same time (S06 Fig 9 normalises to
    the final total; Table 1 is that final time).
    """
    mg = np.asarray(gas_mass, dtype=np.float64) * np.asarray(gas_metallicity, dtype=np.float64)
    ms = np.asarray(star_mass, dtype=np.float64) * np.asarray(star_metallicity, dtype=np.float64)
    hot = np.asarray(gas_hot, dtype=bool)
    return MetalBudget(hot_gas=float(mg[hot].sum()), gas=float(mg.sum()), stars=float(ms.sum()))
