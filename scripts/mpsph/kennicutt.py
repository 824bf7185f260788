"""S06 Figure 13 (the Kennicutt relation) and the numbers of S06 section 4.

    python -m mpsph.kennicutt RUN_DIR [RUN_DIR ...] [--out kennicutt.png] [--label LABEL ...]
        [--times 0.5 1.0 1.5] [--sfr-estimator instantaneous|recent] [--recent-myr 50]
        [--annulus 2] [--rmax 30] [--zmax KPC] [--gas all|cold]
        [--disc-rmax 30] [--disc-zmax 2] [--wind-radius 20] [--wind-shell 2]

Times. S06 print "0.5, 1.0, 1.5 Gyr"; like every other figure command (and
physics.md §9, which reads the paper's times as h^-1 Gyr) these are h^-1 Gyr
of code time (code time x 0.97779, ``Units.time_in_gyr``), and the snapshot
nearest to each is used (``table1.measure_run``, with its note when it is
more than 0.025 h^-1 Gyr off). The CSVs also give t_gyr / h (physical Gyr).

Frame. Figure 1's (``figure1.disc_coordinates``): centre = shrinking-sphere
centre of the baryons, z along the angular momentum of the cold gas and the
stars inside 20 h^-1 kpc, velocities relative to the baryons inside that
radius. Baryons here are the gas and every star type (PartType2/3, the old
disc and bulge of the Milky-Way ICs, and PartType4, stars formed in the run).
Hot/cold is Table 1's A_crit split (T = 2T*, rho = 0.1 rho*, the run's h).

Figure 13: face-on annuli of ``--annulus`` h^-1 kpc (default 2: S06 average
"over broad annuli") out to ``--rmax`` 30 h^-1 kpc; all gas in the column
(``--zmax`` none) of both phases (``--gas all``; ``cold`` keeps A < A_crit),
the same selection for Σ_gas and Σ_SFR. Σ_gas in physical M☉ pc^-2 =
Σ_code x 10^4 h (physics.md §9), Σ_SFR in physical M☉ yr^-1 kpc^-2 = SFR /
(area_code / h^2). Two SFR estimators, both in the CSV:

- ``instantaneous`` (default): the gas's StarFormationRate dataset, which the
  star-formation module writes as c m / τ_dyn of the gas eligible at output
  (M☉/yr, the code's year 3.155e7 s). It is S06 eq. 7 itself and free of the
  Poisson noise of a few spawned star particles per annulus.
- ``recent``: InitialMass (else Masses) of PartType4 stars born in the last
  ``--recent-myr`` 50 Myr (physical, code window = 50 Myr x h / U_t), at
  their present position, over that window (shortened to the time since
  TimeBegin when the run is younger).

The plot shows log Σ_SFR against log Σ_gas, one colour per run, one marker
per time (triangle, square, diamond for the first three, as S06), with the
K98 line Σ_SFR = 2.5e-4 (Σ_gas / M☉ pc^-2)^1.4. Annuli with no gas or no star
formation have no logarithm: they are not plotted, and the CSV says so
(``plotted`` 0 and ``note``).

Section 4 (second CSV, and a Markdown table on stdout), per run and time:

- disc gas fraction: cold gas (A < A_crit) with R < ``--disc-rmax`` 30 and
  |z| < ``--disc-zmax`` 2 h^-1 kpc (Figure 1's disc slab) in the disc frame,
  over the same mass in the run's first snapshot ("initial cold disc gas").
  S06 (Milky-Way runs): 30/17/11 % for c = 0.1, 81/67/54 % for c = 0.01.
  A run whose first snapshot holds less than 10 % of its gas in that cold
  disc (a collapse, which starts as a sphere) gets no disc fraction and no
  S06 numbers (they are the Milky-Way runs'), with a note.
- f_met^hot: Table 1's metal mass in A >= A_crit gas over metals in gas +
  stars (S06: 51 % for c = 0.01 at 1.5 Gyr); and the unbound share of that hot
  gas, by mass and by metal mass, with Table 1's unbound (½|v - v_cm|² + Φ > 0,
  v_cm of all particles). S06 say "99 per cent of this gas", which is the
  mass share; the metal-weighted one is beside it.
- wind rate, two ways: S06's own, the hot unbound gas mass "divided by the age
  of the system", taken as its growth since the first snapshot over the time
  since then (S06: 6 M☉/yr); and the outflow through a sphere, Σ m v_r / Δ
  over gas with v_r > 0 in the shell |r - ``--wind-radius`` 20| < Δ/2, Δ =
  ``--wind-shell`` 2 h^-1 kpc, at the snapshot. Both physical M☉/yr.
- SFR: the mean since the first snapshot, ∫ SFR dt of sfr.txt (as Figure 5)
  or, without sfr.txt, the growth of the stars' Σ InitialMass, over that time
  (S06: 2 M☉/yr); and the present Σ StarFormationRate of all gas, to set
  beside the flux.

The S06 columns are filled where the run's StarFormationEfficiency and the
time match a value the paper quotes (they are Milky-Way run numbers). Output:
the PNG (``--out`` or ``--output``; a name without .png is a prefix), beside it
<stem>.csv (one row per run, time and annulus) and <stem>_s06.csv (one row per
run and time). A bad folder, or a snapshot without the dataset the chosen
estimator needs, ends with an argparse error (exit 2) naming it.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import constants as c
from .analysis import (annulus_areas, cylindrical_radius, entropy_from_u, hot_cold_split, surface_density_profile,
                       unbound_mask)
from .figure1 import DISC_HALF_THICKNESS_KPC, DISC_RADIUS_KPC, disc_coordinates, kpc_to_code
from .snapshot import Snapshot, load
from .table1 import (TIME_TOLERANCE_GYR, RunResult, _number, measure_run, nearest_snapshot,
                     snapshot_time_gyr)
from .timeseries import add_run_arguments, open_run, potential_unset, write_csv
from .units import Units

DEFAULT_TIMES_GYR = (0.5, 1.0, 1.5)
ESTIMATORS = ("instantaneous", "recent")
STAR_TYPES = (2, 3, 4)      # old disc, bulge (Milky-Way ICs) and stars formed in the run
K98_A, K98_N = 2.5e-4, 1.4  # Kennicutt 1998: Σ_SFR [M☉/yr/kpc²] = A (Σ_gas [M☉/pc²])^N
MARKERS = ("^", "s", "D", "o", "v", "p", "*")

# S06 section 4, Milky-Way runs: {c: {t: fraction of the initial cold disc gas in the disc}},
# and the c = 0.01 numbers at 1.5 Gyr.
S06_DISC_FRACTION = {0.1: {0.5: 0.30, 1.0: 0.17, 1.5: 0.11}, 0.01: {0.5: 0.81, 1.0: 0.67, 1.5: 0.54}}
MIN_INITIAL_DISC_SHARE = 0.1  # cold disc gas / all gas in the first snapshot (Milky Way: 0.4)
S06_FINAL = {"c": 0.01, "t": 1.5, "fmet_hot": 0.51, "hot_unbound": 0.99, "wind": 6.0, "sfr_mean": 2.0}


@dataclass(frozen=True)
class Settings:
    """Every choice S06 leave open; lengths in h^-1 kpc (see the module docstring)."""

    estimator: str = "instantaneous"
    recent_myr: float = 50.0
    annulus: float = 2.0
    rmax: float = 30.0
    zmax: float | None = None
    gas: str = "all"
    disc_rmax: float = 30.0
    disc_zmax: float = DISC_HALF_THICKNESS_KPC
    wind_radius: float = 20.0
    wind_shell: float = 2.0

    @property
    def edges(self) -> np.ndarray:
        """Annulus edges from 0; the last annulus ends at rmax (narrower if rmax is not a multiple)."""
        n = max(1, int(math.ceil(self.rmax / self.annulus - 1e-9)))
        return np.minimum(self.annulus * np.arange(n + 1), self.rmax)


# --- units --------------------------------------------------------------------------------------

def msun_per_yr(units: Units) -> float:
    """M☉/yr per code mass per code time (h-free: both carry 1/h), with the code's year."""
    return units.mass_g / c.SOLAR_MASS_G / (units.time_s / c.SECONDS_PER_YEAR)


def sigma_gas_msun_pc2(sigma, units: Units, hubble: float):
    """Code mass per (h^-1 kpc)² -> physical M☉ pc^-2: the mass carries 1/h, the area
    1/h², so × h (10^4 h with the default units, physics.md §9)."""
    return np.asarray(sigma) * (units.mass_g / c.SOLAR_MASS_G) * hubble / 1e6


def k98(sigma_gas):
    """Kennicutt (1998) Σ_SFR [M☉ yr^-1 kpc^-2] at Σ_gas [M☉ pc^-2]."""
    return K98_A * np.asarray(sigma_gas, dtype=np.float64) ** K98_N


def recent_star_rates(t_form, mass, t_now: float, window: float, t_begin: float,
                      units: Units) -> tuple[np.ndarray, float]:
    """Per star, its share of the recent SFR in M☉/yr: m / window for stars born in
    (t_now - window, t_now], 0 otherwise (code times and masses). The window is cut at
    t_begin; returns (rates, window used); NaN rates if no time has passed."""
    span = min(window, t_now - t_begin)
    t_form = np.asarray(t_form, dtype=np.float64)
    if not span > 0:
        return np.full(len(t_form), np.nan), 0.0
    recent = (t_form > t_now - span) & (t_form <= t_now)
    return np.where(recent, np.asarray(mass, dtype=np.float64), 0.0) / span * msun_per_yr(units), span


def recent_window_code(myr: float, units: Units, hubble: float) -> float:
    """Physical Myr (code year) in code time, t_code = t_phys h / U_t."""
    return myr * 1e6 * c.SECONDS_PER_YEAR * hubble / units.time_s


# --- one snapshot -------------------------------------------------------------------------------

def disc_mass(x, mass, cold, rmax: float, zmax: float) -> float:
    """Cold mass with R < rmax and |z| < zmax (disc-frame positions)."""
    x = np.asarray(x, dtype=np.float64)
    sel = np.asarray(cold, bool) & (cylindrical_radius(x) < rmax) & (np.abs(x[:, 2]) < zmax)
    return float(np.sum(np.asarray(mass, dtype=np.float64)[sel]))


def outflow_rate(x, v_kms, mass, radius: float, shell: float, units: Units) -> float:
    """Σ m v_r / Δ over particles with v_r > 0 in |r - radius| < Δ/2, in M☉/yr
    (x in h^-1 kpc about the centre, v in km/s, code masses; h cancels)."""
    x = np.asarray(x, dtype=np.float64)
    r = np.linalg.norm(x, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_r = np.where(r > 0, np.sum(x * np.asarray(v_kms, dtype=np.float64), axis=1) / r, 0.0)
    sel = (np.abs(r - radius) < 0.5 * shell) & (v_r > 0)
    flux = np.sum(np.asarray(mass, dtype=np.float64)[sel] * v_r[sel]) / shell   # code mass km/s per h^-1 kpc
    return float(flux * units.mass_g * 1e5 * c.SECONDS_PER_YEAR / (c.KPC_CM * c.SOLAR_MASS_G))


@dataclass
class Annuli:
    """Figure 13 values per annulus (physical units, see the column names of CSV_COLUMNS)."""

    edges: np.ndarray                      # h^-1 kpc
    area_kpc2: np.ndarray
    m_gas_msun: np.ndarray
    sigma_gas: np.ndarray                  # M☉ pc^-2
    sfr: dict[str, np.ndarray | None]      # estimator -> M☉/yr per annulus (None: not measurable)

    def sigma_sfr(self, estimator: str) -> np.ndarray | None:
        s = self.sfr[estimator]
        return None if s is None else s / self.area_kpc2


@dataclass
class SnapshotMeasure:
    """What one snapshot gives (masses in code units unless named *_msun)."""

    result: RunResult
    annuli: Annuli
    m_disc: float
    m_hot_unbound: float | None
    metals_hot_unbound: float | None
    wind_flux_msun_yr: float
    sfr_now_msun_yr: float | None
    notes: list[str] = field(default_factory=list)


def gas_hot(snap: Snapshot, a_critical: float) -> np.ndarray:
    """Table 1's hot mask of the gas: A = (γ-1) u ρ^(1-γ) >= A_crit."""
    gas = snap.gas
    if not len(gas.get("Masses", ())):
        return np.zeros(0, bool)
    gamma = float(snap.config.get("GAMMA", c.GAMMA))
    a = entropy_from_u(gas["InternalEnergy"].astype(np.float64), gas["Density"].astype(np.float64), gamma)
    return hot_cold_split(a, a_critical)[0]


def disc_frame(snap: Snapshot, hot) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{type: (positions [h^-1 kpc], velocities [km/s])} of the gas and star types in the
    disc frame of figure1.disc_coordinates; the cold set is the cold gas and all stars."""
    types = [t for t in (0, *STAR_TYPES) if len(snap.particles.get(t, {}).get("Masses", ()))]
    parts = [snap.particles[t] for t in types]
    pos = np.concatenate([d["Coordinates"] for d in parts]).astype(np.float64) / kpc_to_code(snap, 1.0)
    vel = np.concatenate([d["Velocities"] for d in parts]).astype(np.float64) * snap.units.velocity_cm_s / 1e5
    mass = np.concatenate([d["Masses"] for d in parts]).astype(np.float64)
    cold = np.concatenate([~np.asarray(hot) if t == 0 else np.ones(len(d["Masses"]), bool)
                           for t, d in zip(types, parts)])
    x, v = disc_coordinates(pos, vel, mass, cold, DISC_RADIUS_KPC)
    bounds = np.cumsum([0] + [len(d["Masses"]) for d in parts])
    return {t: (x[a:b], v[a:b]) for t, a, b in zip(types, bounds[:-1], bounds[1:])}


def measure_snapshot(snap: Snapshot, result: RunResult, settings: Settings = Settings()) -> SnapshotMeasure:
    """Annuli, disc mass, hot unbound gas and outflow of ``snap``, the loaded result.snapshot."""
    h, units, fr = result.hubble, snap.units, result.fractions
    gas, new = snap.gas, snap.particles.get(4, {})
    n_gas, n_new = len(gas.get("Masses", ())), len(new.get("Masses", ()))
    hot = gas_hot(snap, fr.a_crit)
    frame = disc_frame(snap, hot)
    none3 = (np.zeros((0, 3)), np.zeros((0, 3)))
    (xg, vg), (xs, _) = frame.get(0, none3), frame.get(4, none3)
    mg = gas["Masses"].astype(np.float64) if n_gas else np.zeros(0)
    notes = []

    # Figure 13; the same gas for Σ_gas and the instantaneous SFR
    edges = settings.edges
    area = annulus_areas(edges)  # (h^-1 kpc)^2

    def per_annulus(x, w):
        return surface_density_profile(x, w, edges, settings.zmax)[0] * area

    keep = ~hot if settings.gas == "cold" else np.ones(n_gas, bool)
    m_code = per_annulus(xg[keep], mg[keep])
    sfr: dict[str, np.ndarray | None] = {}
    rate = gas.get("StarFormationRate") if n_gas else np.zeros(0)
    sfr["instantaneous"] = None if rate is None else per_annulus(xg[keep], rate.astype(np.float64)[keep])
    if n_new and "StellarFormationTime" not in new:
        sfr["recent"] = None
    else:
        if n_new and "InitialMass" not in new:
            notes.append("PartType4 has no InitialMass: the recent SFR uses the present Masses")
        birth_mass = new.get("InitialMass", new.get("Masses", np.zeros(0)))
        rates, span = recent_star_rates(new.get("StellarFormationTime", np.zeros(0)), birth_mass, snap.time,
                                        recent_window_code(settings.recent_myr, units, h),
                                        float(snap.parameters.get("TimeBegin", 0.0)), units)
        sfr["recent"] = per_annulus(xs, rates) if span > 0 else np.full(len(area), np.nan)
    msun_per_code_mass = units.mass_g / c.SOLAR_MASS_G / h
    annuli = Annuli(edges=edges, area_kpc2=area / h**2, m_gas_msun=m_code * msun_per_code_mass,
                    sigma_gas=sigma_gas_msun_pc2(m_code / area, units, h), sfr=sfr)

    # Section 4: hot gas that is unbound (Table 1's criterion, frame and Potential)
    m_hot_unbound = metals_hot_unbound = None
    if n_gas and fr.m_unbound_gas is not None and not potential_unset(snap):
        unbound = unbound_mask(gas["Velocities"], gas["Potential"], fr.v_frame) & hot
        m_hot_unbound = float(np.sum(mg[unbound]))
        if "Metallicity" in gas:
            metals_hot_unbound = float(np.sum(mg[unbound] * gas["Metallicity"][unbound].astype(np.float64)))
    return SnapshotMeasure(
        result=result, annuli=annuli, m_disc=disc_mass(xg, mg, ~hot, settings.disc_rmax, settings.disc_zmax),
        m_hot_unbound=m_hot_unbound, metals_hot_unbound=metals_hot_unbound,
        wind_flux_msun_yr=outflow_rate(xg, vg, mg, settings.wind_radius, settings.wind_shell, units),
        sfr_now_msun_yr=None if rate is None else float(np.sum(rate, dtype=np.float64)), notes=notes)


# --- one run ------------------------------------------------------------------------------------

@dataclass
class RunMeasure:
    """A run's first snapshot and the snapshots nearest the requested times."""

    run_dir: Path
    label: str
    efficiency: float | None               # StarFormationEfficiency c (None: star formation off)
    initial: SnapshotMeasure
    times: list[tuple[float, SnapshotMeasure]]  # (requested h^-1 Gyr, measure)
    notes: list[str] = field(default_factory=list)
    has_initial_disc: bool = True  # the first snapshot holds a cold gas disc (the Milky-Way runs)

    @property
    def name(self) -> str:
        return self.run_dir.resolve().name


def measure_times(run_dir, times_gyr=DEFAULT_TIMES_GYR, settings: Settings = Settings(),
                  label: str | None = None) -> RunMeasure:
    """measure_snapshot of the run's first snapshot and of those nearest ``times_gyr``."""
    run_dir, used, snapshots = open_run(run_dir)
    params, done, notes = {}, {}, []

    def one(t_gyr):
        path, _, t_snap = nearest_snapshot(snapshots, t_gyr)
        if path in done:  # each snapshot is measured once (the first may also be the nearest to a time)
            if abs(t_snap - t_gyr) > TIME_TOLERANCE_GYR:
                notes.append(f"nearest snapshot to {t_gyr:g} h^-1 Gyr is {path.name}, {t_snap - t_gyr:+.3f} away")
            return done[path]
        result = measure_run(run_dir, t_gyr=t_gyr, label=label)
        snap = load(result.snapshot)
        params.update(snap.parameters)
        m = measure_snapshot(snap, result, settings)
        if m.annuli.sfr[settings.estimator] is None:
            what = "StarFormationRate in the gas" if settings.estimator == "instantaneous" \
                else "StellarFormationTime in PartType4"
            raise ValueError(f"{run_dir}: {result.snapshot.name}: no {what} (needed by --sfr-estimator "
                             f"{settings.estimator}; the other estimator may work)")
        done[path] = m
        return m

    initial = one(snapshot_time_gyr(snapshots[0])[1])
    measured = [(t, one(t)) for t in times_gyr]
    get = lambda k: used[k] if k in used else params.get(k)  # noqa: E731
    sf_on = _number(get("StarFormationOn"))
    efficiency = _number(get("StarFormationEfficiency")) if sf_on is None or sf_on != 0 else None
    notes = [n for _, m in measured for n in m.result.notes + m.notes] + notes
    if initial.m_hot_unbound is None:
        notes.append(f"{initial.result.snapshot.name}: unbound hot gas not measurable (no or unset Potential); "
                     "the wind's unbound mass is counted from 0")
    # A collapse starts as a rotating sphere: its first snapshot has (almost) no cold
    # disc, and "the fraction of the initial disc gas" has no meaning (it came out 58).
    gas0 = initial.result.fractions.m_gas
    has_disc = bool(gas0) and initial.m_disc > MIN_INITIAL_DISC_SHARE * gas0
    if not has_disc:
        notes.append(f"{initial.result.snapshot.name}: no initial cold disc (< {MIN_INITIAL_DISC_SHARE:.0%} of the gas): "
                     "disc fraction and S06's Milky-Way numbers not given")
    return RunMeasure(run_dir=run_dir, label=initial.result.label, efficiency=efficiency, initial=initial,
                      times=measured, notes=list(dict.fromkeys(notes)), has_initial_disc=has_disc)


# --- section-4 numbers ------------------------------------------------------------------------------

def _quoted(efficiency, t_req: float, c_paper: float, t_paper: float) -> bool:
    """The run's c and the requested time are those of an S06 number."""
    return efficiency is not None and abs(efficiency - c_paper) <= 1e-6 * c_paper and abs(t_req - t_paper) < 1e-9


def _s06_disc_fraction(efficiency, t_req: float):
    return next((v for cc, by_t in S06_DISC_FRACTION.items() for t, v in by_t.items()
                 if _quoted(efficiency, t_req, cc, t)), None)


def _ratio(a, b):
    return None if a is None or b is None or not b else a / b


def section4(run: RunMeasure, t_req: float, m: SnapshotMeasure) -> dict:
    """The S06 §4 numbers of one measured snapshot against the run's first one."""
    r, r0 = m.result, run.initial.result
    fr = r.fractions
    dt = r.t_code - r0.t_code
    rate = msun_per_yr(r.units)
    mass_msun = r.units.mass_g / c.SOLAR_MASS_G / r.hubble
    unbound0 = run.initial.m_hot_unbound or 0.0
    wind = None if m.m_hot_unbound is None or not dt > 0 else (m.m_hot_unbound - unbound0) / dt * rate
    if r.sfr is not None and r0.sfr is not None:
        years = dt * r.units.time_s / r.hubble / c.SECONDS_PER_YEAR
        sfr_mean = (r.sfr.integral_msun - r0.sfr.integral_msun) / years if dt > 0 else None
        source = "sfr.txt"
    else:
        formed = [0.0 if x.fractions.m_star == 0 else x.fractions.m_star_initial for x in (r, r0)]
        sfr_mean = None if None in formed or not dt > 0 else (formed[0] - formed[1]) / dt * rate
        source = "InitialMass"
    mw = run.has_initial_disc  # S06's section-4 numbers are those of the Milky-Way runs
    final = S06_FINAL if mw and _quoted(run.efficiency, t_req, S06_FINAL["c"], S06_FINAL["t"]) else {}
    return {
        "run": run.name, "label": run.label, "efficiency": run.efficiency, "t_request_gyr": t_req,
        "snapshot": r.snapshot.name, "t_code": r.t_code, "t_gyr": r.t_gyr, "t_gyr_phys": r.t_gyr / r.hubble,
        "initial_snapshot": r0.snapshot.name, "m_disc_initial_msun": run.initial.m_disc * mass_msun,
        "m_disc_msun": m.m_disc * mass_msun, "disc_fraction": _ratio(m.m_disc, run.initial.m_disc) if mw else None,
        "s06_disc_fraction": _s06_disc_fraction(run.efficiency, t_req) if mw else None,
        "fmet_hot": fr.fmet_hot, "s06_fmet_hot": final.get("fmet_hot"),
        "m_hot_msun": None if fr.m_gas_hot is None else fr.m_gas_hot * mass_msun,
        "m_hot_unbound_msun": None if m.m_hot_unbound is None else m.m_hot_unbound * mass_msun,
        "hot_unbound_fraction": _ratio(m.m_hot_unbound, fr.m_gas_hot),
        "hot_metals_unbound_fraction": _ratio(m.metals_hot_unbound, None if fr.metals is None else fr.metals.hot_gas),
        "s06_hot_unbound_fraction": final.get("hot_unbound"),
        "wind_unbound_rate_msun_yr": wind, "s06_wind_msun_yr": final.get("wind"),
        "wind_flux_msun_yr": m.wind_flux_msun_yr, "sfr_mean_msun_yr": sfr_mean, "sfr_mean_source": source,
        "s06_sfr_mean_msun_yr": final.get("sfr_mean"), "sfr_now_msun_yr": m.sfr_now_msun_yr,
    }


S06_COLUMNS = ("run", "label", "efficiency", "t_request_gyr", "snapshot", "t_code", "t_gyr", "t_gyr_phys",
               "initial_snapshot", "m_disc_initial_msun", "m_disc_msun", "disc_fraction", "s06_disc_fraction",
               "fmet_hot", "s06_fmet_hot", "m_hot_msun", "m_hot_unbound_msun", "hot_unbound_fraction",
               "hot_metals_unbound_fraction", "s06_hot_unbound_fraction", "wind_unbound_rate_msun_yr",
               "s06_wind_msun_yr", "wind_flux_msun_yr", "sfr_mean_msun_yr", "sfr_mean_source",
               "s06_sfr_mean_msun_yr", "sfr_now_msun_yr")


def markdown(rows: list[dict], runs: list[RunMeasure], settings: Settings) -> str:
    def f(x, fmt="{:.3f}"):
        return "—" if x is None else fmt.format(x)

    def pair(row, mine, paper, fmt="{:.3f}"):
        p = row[paper]
        return f(row[mine], fmt) + ("" if p is None else f" ({fmt.format(p)})")

    lines = ["## S06 section 4 (S06's Milky-Way numbers in brackets)", "",
             "| run | c | t (h^-1 Gyr) | snapshot | disc gas / initial | f_met^hot | hot gas unbound "
             "| hot metals unbound | wind ΔM_unb/Δt (M☉/yr) | wind flux (M☉/yr) | mean SFR (M☉/yr) "
             "| SFR now (M☉/yr) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(" | ".join([
            f"| {r['label']}", f(r["efficiency"], "{:g}"), f"{r['t_request_gyr']:g}",
            f"{r['snapshot']} ({r['t_gyr']:.3f})", pair(r, "disc_fraction", "s06_disc_fraction"),
            pair(r, "fmet_hot", "s06_fmet_hot"), pair(r, "hot_unbound_fraction", "s06_hot_unbound_fraction"),
            f(r["hot_metals_unbound_fraction"]), pair(r, "wind_unbound_rate_msun_yr", "s06_wind_msun_yr", "{:.3g}"),
            f(r["wind_flux_msun_yr"], "{:.3g}"), pair(r, "sfr_mean_msun_yr", "s06_sfr_mean_msun_yr", "{:.3g}"),
            f(r["sfr_now_msun_yr"], "{:.3g}")]) + " |")
    zmax = "none" if settings.zmax is None else f"{settings.zmax:g}"
    lines += ["", f"Disc: cold gas (A < A_crit), R < {settings.disc_rmax:g}, |z| < {settings.disc_zmax:g} h^-1 kpc, "
              f"over the same in the first snapshot. Wind flux through r = {settings.wind_radius:g} ± "
              f"{settings.wind_shell / 2:g} h^-1 kpc (v_r > 0); ΔM_unb/Δt = growth of unbound hot gas since the "
              "first snapshot over the time since then; mean SFR over the same time. "
              f"Figure 13: {settings.gas} gas, annuli of {settings.annulus:g} to {settings.rmax:g} h^-1 kpc, "
              f"|z| cut {zmax}, SFR estimator {settings.estimator}.", ""]
    for run in runs:
        for n in run.notes:
            lines.append(f"- {run.label}: {n}")
    return "\n".join(lines) + "\n"


# --- Figure 13 -------------------------------------------------------------------------------------

CSV_COLUMNS = ("run", "label", "t_request_gyr", "snapshot", "t_code", "t_gyr", "estimator", "r_in_kpc_h",
               "r_out_kpc_h", "area_kpc2", "m_gas_msun", "sigma_gas_msun_pc2", "sfr_instantaneous_msun_yr",
               "sfr_recent_msun_yr", "sigma_sfr_instantaneous_msun_yr_kpc2", "sigma_sfr_recent_msun_yr_kpc2",
               "sigma_sfr_msun_yr_kpc2", "sigma_sfr_k98_msun_yr_kpc2", "log10_sigma_gas", "log10_sigma_sfr",
               "plotted", "note")


def plotted_points(a: Annuli, estimator: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(log10 Σ_gas, log10 Σ_SFR) with NaN where there is no logarithm, and why, per annulus."""
    sg = a.sigma_gas
    ss = a.sigma_sfr(estimator)
    ss = np.full(len(sg), np.nan) if ss is None else ss
    notes = ["no gas: not plotted" if not g > 0 else "no star formation (Σ_SFR = 0): not plotted" if s == 0
             else "" if s > 0 else "SFR not measurable: not plotted" for g, s in zip(sg, ss)]
    with np.errstate(divide="ignore", invalid="ignore"):
        return (np.where(sg > 0, np.log10(np.where(sg > 0, sg, 1.0)), np.nan),
                np.where(ss > 0, np.log10(np.where(ss > 0, ss, 1.0)), np.nan), notes)


def annulus_rows(run: RunMeasure, estimator: str) -> list[list]:
    out = []
    for t_req, m in run.times:
        a, r = m.annuli, m.result
        lg, ls, notes = plotted_points(a, estimator)
        inst, rec = a.sigma_sfr("instantaneous"), a.sigma_sfr("recent")
        for k in range(len(a.area_kpc2)):
            pick = lambda arr: None if arr is None else arr[k]  # noqa: E731
            out.append([run.name, run.label, t_req, r.snapshot.name, r.t_code, r.t_gyr, estimator,
                        a.edges[k], a.edges[k + 1], a.area_kpc2[k], a.m_gas_msun[k], a.sigma_gas[k],
                        pick(a.sfr["instantaneous"]), pick(a.sfr["recent"]), pick(inst), pick(rec),
                        pick(a.sigma_sfr(estimator)), k98(a.sigma_gas[k]), lg[k], ls[k],
                        int(not notes[k]), notes[k]])
    return out


def plot(runs: list[RunMeasure], out, settings: Settings) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.8))
    xs = []
    for k, run in enumerate(runs):
        for j, (t_req, m) in enumerate(run.times):
            lg, ls, notes = plotted_points(m.annuli, settings.estimator)
            ok = np.array([not n for n in notes], bool)
            xs.extend(lg[ok])
            ax.plot(lg[ok], ls[ok], ls="none", marker=MARKERS[j % len(MARKERS)], color=f"C{k % 10}", ms=5,
                    label=f"{run.label}, {t_req:g}")
    lo, hi = (min(xs) - 0.3, max(xs) + 0.3) if xs else (-0.5, 3.5)
    x = np.linspace(lo, hi, 2)
    ax.plot(x, math.log10(K98_A) + K98_N * x, "k--", lw=1, label="Kennicutt (1998)")
    ax.set_xlabel(r"$\log_{10}\,\Sigma_{\rm gas}$ [M$_\odot$ pc$^{-2}$]")
    ax.set_ylabel(r"$\log_{10}\,\Sigma_{\rm SFR}$ [M$_\odot$ yr$^{-1}$ kpc$^{-2}$]")
    ax.set_title(f"{settings.estimator} SFR, {settings.gas} gas, annuli of {settings.annulus:g} "
                 rf"$h^{{-1}}$ kpc to {settings.rmax:g}; $t$ in $h^{{-1}}$ Gyr", fontsize=9)
    ax.legend(frameon=False, fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


# --- command line ----------------------------------------------------------------------------------

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.kennicutt", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_arguments(ap, "kennicutt.png")
    d = Settings()
    ap.add_argument("--output", dest="out", help="the same as --out (a name without .png is a prefix)")
    ap.add_argument("--times", type=float, nargs="+", default=list(DEFAULT_TIMES_GYR), metavar="GYR",
                    help="times in h^-1 Gyr (default 0.5 1.0 1.5); the nearest snapshots are used")
    ap.add_argument("--sfr-estimator", choices=ESTIMATORS, default=d.estimator,
                    help="Σ_SFR from the gas's StarFormationRate (default) or from stars born recently")
    ap.add_argument("--recent-myr", type=float, default=d.recent_myr, metavar="MYR",
                    help="window of the recent estimator in physical Myr (default 50)")
    ap.add_argument("--annulus", type=float, default=d.annulus, metavar="KPC", help="annulus width, h^-1 kpc (2)")
    ap.add_argument("--rmax", type=float, default=d.rmax, metavar="KPC", help="outer radius, h^-1 kpc (30)")
    ap.add_argument("--zmax", type=float, default=d.zmax, metavar="KPC",
                    help="Figure 13 keeps |z| < zmax h^-1 kpc (default: no cut, the whole column)")
    ap.add_argument("--gas", choices=("all", "cold"), default=d.gas, help="gas in Σ_gas and Σ_SFR (all)")
    ap.add_argument("--disc-rmax", type=float, default=d.disc_rmax, metavar="KPC", help="disc radius (30)")
    ap.add_argument("--disc-zmax", type=float, default=d.disc_zmax, metavar="KPC", help="disc half-thickness (2)")
    ap.add_argument("--wind-radius", type=float, default=d.wind_radius, metavar="KPC",
                    help="radius of the outflow sphere, h^-1 kpc (20)")
    ap.add_argument("--wind-shell", type=float, default=d.wind_shell, metavar="KPC",
                    help="thickness of the shell the flux is measured in, h^-1 kpc (2)")
    args = ap.parse_args(argv)
    for name in ("recent_myr", "annulus", "rmax", "disc_rmax", "disc_zmax", "wind_radius", "wind_shell", "zmax"):
        value = getattr(args, name)
        if value is not None and not value > 0:
            ap.error(f"--{name.replace('_', '-')} must be positive")
    if args.label and len(args.label) != len(args.runs):
        ap.error(f"--label given {len(args.label)} labels for {len(args.runs)} run directories")
    settings = Settings(estimator=args.sfr_estimator, recent_myr=args.recent_myr, annulus=args.annulus,
                        rmax=args.rmax, zmax=args.zmax, gas=args.gas, disc_rmax=args.disc_rmax,
                        disc_zmax=args.disc_zmax, wind_radius=args.wind_radius, wind_shell=args.wind_shell)
    runs = []
    for run_dir, label in zip(args.runs, args.label or [None] * len(args.runs)):
        try:
            runs.append(measure_times(run_dir, args.times, settings, label))
        except (FileNotFoundError, ValueError, KeyError, OSError) as e:
            text = str(e)
            ap.error(text if str(run_dir) in text else f"{run_dir}: {text}")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        out = out.with_name(out.name + ".png")
    csv_path, s06_path = out.with_suffix(".csv"), out.with_name(out.stem + "_s06.csv")
    write_csv(csv_path, CSV_COLUMNS, [row for run in runs for row in annulus_rows(run, settings.estimator)])
    rows = [section4(run, t, m) for run in runs for t, m in run.times]
    write_csv(s06_path, S06_COLUMNS, [[row[k] for k in S06_COLUMNS] for row in rows])
    plot(runs, out, settings)
    sys.stdout.write(markdown(rows, runs, settings))
    print(f"wrote {out}, {csv_path}, {s06_path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
