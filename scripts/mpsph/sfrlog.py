"""A run's star-formation log ``sfr.txt``: reading it by column name, the
stellar mass formed by a given time, and the SFR-history plot (S06 Figs 5, 7).

The star-formation module writes one header line naming the columns, first
``time sfr_internal sfr_msun_per_yr stellar_mass_formed stars_spawned``, then
one row per output. Columns are looked up by name and unknown ones ignored,
so that the module can append columns without breaking this reader.

Units assumed: ``time`` in code units (h^-1 U_L/U_V), ``sfr_msun_per_yr`` in
physical Msun/yr (the code's conversion, which uses the GADGET-2 year
3.155e7 s), ``stellar_mass_formed`` cumulative in code mass units
(10^10 h^-1 Msun with the default units).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import constants as c
from .units import GADGET_UNITS, Units

REQUIRED = ("time", "sfr_msun_per_yr")


def read_sfr(path) -> dict[str, np.ndarray]:
    """All columns of an sfr.txt by header name (a leading ``#`` is allowed)."""
    return read_named_columns(path, REQUIRED)


def read_named_columns(path, required=()) -> dict[str, np.ndarray]:
    """All columns of a log whose first line names them (sfr.txt, feedback.txt), by name.

    Further ``#`` lines (the units line) are skipped; a missing required column,
    a repeated name or rows of another width are a ValueError.
    """
    path = Path(path)
    with path.open() as f:
        header = f.readline()
    names = header.lstrip("#").split()
    missing = [n for n in required if n not in names]
    if missing:
        raise ValueError(f"{path}: header {names} lacks the column(s) {missing}")
    if len(set(names)) != len(names):
        raise ValueError(f"{path}: repeated column names in the header {names}")
    data = np.loadtxt(path, skiprows=1, comments="#", ndmin=2)
    if data.size and data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} values per row but {len(names)} column names")
    if not data.size:
        data = np.zeros((0, len(names)))
    return {n: data[:, k] for k, n in enumerate(names)}


def _clip_to(time, values, t_end):
    """The samples up to t_end, with a linearly interpolated point at t_end."""
    time = np.asarray(time, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    keep = time <= t_end
    t, v = time[keep], values[keep]
    if keep.sum() < len(time) and len(t):  # t_end falls between two rows
        t = np.append(t, t_end)
        v = np.append(v, np.interp(t_end, time, values))
    return t, v


def integrated_mass_msun(time, sfr_msun_per_yr, t_end, *, hubble: float,
                         units: Units = GADGET_UNITS) -> float:
    """∫ SFR dt from the first row to code time t_end (trapezoid), in physical Msun.

    dt in years is Δt_code U_t / h / yr with the year the code converts SFRs
    with, so the result equals ∫ sfr_internal dt_code × U_M / (h Msun).
    """
    t, s = _clip_to(time, sfr_msun_per_yr, t_end)
    if len(t) < 2:
        return 0.0
    years = t * units.time_s / hubble / c.SECONDS_PER_YEAR
    return float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(years)))


def value_at(time, values, t):
    """A cumulative column at code time t (linear interpolation; None before the first row)."""
    time = np.asarray(time, dtype=np.float64)
    if not len(time) or t < time[0]:
        return None
    return float(np.interp(t, time, np.asarray(values, dtype=np.float64)))


@dataclass
class SfrSummary:
    """What Table 1 prints from a run's sfr.txt, at code time ``t_code``."""

    t_code: float
    covered: bool                      # the log reaches t_code
    integral_msun: float               # ∫ SFR dt (physical Msun)
    formed_code: float | None          # stellar_mass_formed at t (code mass units), if logged
    formed_msun: float | None          # the same in physical Msun


def summarise(columns: dict[str, np.ndarray], t_code: float, *, hubble: float,
              units: Units = GADGET_UNITS) -> SfrSummary:
    t = columns["time"]
    formed = value_at(t, columns["stellar_mass_formed"], t_code) if "stellar_mass_formed" in columns else None
    to_msun = units.mass_g / c.SOLAR_MASS_G / hubble
    return SfrSummary(t_code=t_code, covered=bool(len(t)) and float(t[-1]) >= t_code,
                      integral_msun=integrated_mass_msun(t, columns["sfr_msun_per_yr"], t_code,
                                                         hubble=hubble, units=units),
                      formed_code=formed, formed_msun=None if formed is None else formed * to_msun)


def bin_sfr(t, sfr, width):
    """Mean SFR in bins of `width` (same time unit as t): the mass formed in
    each bin over its width. sfr.txt's rates are per step (one line per step,
    rate = mass formed in that step / its length), so a step-by-step curve is
    dominated by single spawning events; the bins show the history.
    Returns (bin centres, mean rates)."""
    t = np.asarray(t, dtype=float)
    sfr = np.asarray(sfr, dtype=float)
    if len(t) < 2:
        return t, sfr
    dt = np.diff(t, prepend=t[0])
    edges = np.arange(0.0, t[-1] + width, width)
    idx = np.clip(np.searchsorted(edges, t, side="left") - 1, 0, len(edges) - 2)
    formed = np.bincount(idx, weights=sfr * dt, minlength=len(edges) - 1)
    return 0.5 * (edges[1:] + edges[:-1]), formed / width


def plot_sfr(curves, out, t_mark_gyr: float | None = None, bin_gyr: float = 0.01) -> None:
    """SFR [Msun/yr] against t [h^-1 Gyr], one line per (label, t_gyr, sfr)
    curve, averaged in bins of bin_gyr (bin_sfr)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for label, t_gyr, sfr in curves:
        tb, sb = bin_sfr(t_gyr, sfr, bin_gyr)
        ax.step(tb, sb, where="mid", lw=1.2, label=label)
    if t_mark_gyr is not None:
        ax.axvline(t_mark_gyr, color="0.6", ls=":", lw=1)
    ax.set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    ax.set_ylabel(rf"SFR [M$_\odot$ yr$^{{-1}}$], mean over {bin_gyr:g} $h^{{-1}}$ Gyr")
    if curves:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
