"""The Table 1 quantities of every snapshot of a run, as time series (S06 Figs 6, 7, 9).

``read_series(run_dir)`` reads each snapshot of the run once and measures it
with :func:`mpsph.table1.snapshot_fractions`, so the definitions are Table 1's
(physics.md §9): M_bar = gas + stars formed during the run; hot gas has
A = (γ-1) u ρ^(1-γ) >= A_crit, cold gas A < A_crit; unbound = ½|v - v_cm|² + Φ > 0
in the centre-of-mass frame of all particles; metal mass = Z m. Masses are in
code units, times in code units and h^-1 Gyr (``Units.time_in_gyr``, as
Table 1). Quantities a snapshot cannot give (no Potential, no Metallicity, a
component without mass) are NaN; ``RunSeries.require`` turns a missing dataset
into an error naming the run folder and the snapshots. A snapshot whose gas and
stars all have Potential exactly 0 (snapshot_000 of runs made before
41b41a1, which wrote each snapshot before computing its potentials) has its unbound masses set to "not
measured" (NaN, with a note) instead of table1's "everything is unbound".

The figure commands share the rest: ``add_run_arguments`` / ``read_runs_or_exit``
(RUN_DIR..., --out, --label; a bad folder ends with an argparse error naming it)
and ``write_csv``.
"""

from __future__ import annotations

import argparse
import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import constants as c
from .snapshot import load
from .table1 import Fractions, list_snapshots, read_used_values, snapshot_fractions
from .units import Units

BARYON_TYPES = (0, 4)
CHECKED_DATASETS = ("Potential", "Metallicity")


def _baryons(snap) -> list[dict]:
    return [d for d in (snap.particles.get(t, {}) for t in BARYON_TYPES) if len(d.get("Masses", ()))]


def lacking_datasets(snap) -> set[str]:
    """Which of CHECKED_DATASETS some baryon type with particles does not have."""
    return {name for name in CHECKED_DATASETS for d in _baryons(snap) if name not in d}


def potential_unset(snap) -> bool:
    """True if every gas and star particle has Potential exactly 0 (not computed when written)."""
    parts = _baryons(snap)
    return bool(parts) and all("Potential" in d and not np.any(d["Potential"]) for d in parts)


@dataclass
class RunSeries:
    """One run: per snapshot, its time and its table1.Fractions."""

    run_dir: Path
    label: str
    hubble: float
    units: Units
    snapshots: list[Path]
    t_code: np.ndarray
    t_gyr: np.ndarray
    fractions: list[Fractions]
    lacking: list[set[str]] = field(default_factory=list)  # per snapshot, from CHECKED_DATASETS
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.run_dir.resolve().name

    def values(self, get) -> np.ndarray:
        """``get(fractions)`` for every snapshot as a float array, NaN where it is None."""
        out = [get(f) for f in self.fractions]
        return np.array([np.nan if v is None else float(v) for v in out], dtype=np.float64)

    # masses (code units)
    @property
    def m_bar(self) -> np.ndarray:
        return self.values(lambda f: f.m_bar)

    @property
    def m_star(self) -> np.ndarray:
        return self.values(lambda f: f.m_star)

    @property
    def m_star_initial(self) -> np.ndarray:
        """Σ InitialMass of the stars (0 without stars, NaN if they lack InitialMass)."""
        return self.values(lambda f: 0.0 if f.m_star == 0 and f.m_star_initial is None else f.m_star_initial)

    @property
    def m_gas_cold(self) -> np.ndarray:
        return self.values(lambda f: f.m_gas_cold)

    @property
    def m_gas_hot(self) -> np.ndarray:
        return self.values(lambda f: f.m_gas_hot)

    @property
    def m_unbound_gas(self) -> np.ndarray:
        return self.values(lambda f: f.m_unbound_gas)

    @property
    def m_unbound(self) -> np.ndarray:
        """Unbound gas + stars (Table 1's M_unbound)."""
        return self.values(lambda f: f.m_unbound)

    # metal masses Z m (code units)
    def _metals(self, get) -> np.ndarray:
        return self.values(lambda f: None if f.metals is None else get(f.metals))

    @property
    def metals_cold(self) -> np.ndarray:
        return self._metals(lambda m: m.gas - m.hot_gas)

    @property
    def metals_hot(self) -> np.ndarray:
        return self._metals(lambda m: m.hot_gas)

    @property
    def metals_stars(self) -> np.ndarray:
        return self._metals(lambda m: m.stars)

    @property
    def metals_total(self) -> np.ndarray:
        return self._metals(lambda m: m.total)

    def mean_metallicity(self, component: str) -> np.ndarray:
        """Mass-weighted Z of "cold" gas, "hot" gas or "stars" (NaN: no mass or no Metallicity)."""
        return self.values(lambda f: f.mean_metallicity(component))

    def mean_metallicity_solar(self, component: str) -> np.ndarray:
        """The same in units of Z☉ = constants.SOLAR_METALLICITY (0.02)."""
        return self.mean_metallicity(component) / c.SOLAR_METALLICITY

    def missing(self, dataset: str) -> list[str]:
        """Names of the snapshots whose gas or stars lack ``dataset`` ("Potential", "Metallicity")."""
        if dataset not in CHECKED_DATASETS:
            raise ValueError(f"missing(): {dataset} is not one of {CHECKED_DATASETS}")
        return [p.name for p, lacking in zip(self.snapshots, self.lacking) if dataset in lacking]

    def require(self, dataset: str, purpose: str) -> None:
        lacking = self.missing(dataset)
        if lacking:
            shown = ", ".join(lacking[:3]) + (f" and {len(lacking) - 3} more" if len(lacking) > 3 else "")
            raise ValueError(f"{self.run_dir}: no {dataset} dataset in the gas or stars of {shown} "
                             f"(needed for {purpose})")


def open_run(run_dir) -> tuple[Path, dict, list]:
    """The run folder, its parameters-usedvalues ({} without one) and its snapshots
    in output order; FileNotFoundError naming the folder if it has none."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"{run_dir}: not a directory")
    used_path = run_dir / "parameters-usedvalues"
    used = read_used_values(used_path) if used_path.is_file() else {}
    snapshots = list_snapshots(run_dir, used.get("SnapshotFileBase", "snapshot"))
    if not snapshots:
        raise FileNotFoundError(f"{run_dir}: no snapshot_NNN.hdf5 or snapdir_NNN")
    return run_dir, used, snapshots


def read_series(run_dir, label: str | None = None) -> RunSeries:
    """Measure every snapshot of ``run_dir`` (each read once), in output order.

    HubbleParam and SnapshotFileBase come from parameters-usedvalues when the
    run has one (HubbleParam otherwise from each snapshot's header).
    """
    run_dir, used, snapshots = open_run(run_dir)
    hubble = float(used["HubbleParam"]) if used.get("HubbleParam") else None
    notes = [] if used else ["no parameters-usedvalues: HubbleParam from the snapshots"]
    t_code, t_gyr, fractions, lacking, units, headers_h = [], [], [], [], None, set()
    for p in snapshots:
        try:
            snap = load(p)
            headers_h.add(snap.hubble)
            fr = snapshot_fractions(snap, snap.hubble if hubble is None else hubble)
        except KeyError as e:
            raise ValueError(f"{run_dir}: {p.name}: dataset or attribute {e} missing") from e
        except (OSError, ValueError) as e:
            raise ValueError(f"{run_dir}: {p.name}: {e}") from e
        if potential_unset(snap):
            fr.m_unbound = fr.m_unbound_gas = fr.metals_unbound_gas = None
            notes.append(f"{p.name}: Potential is 0 for every gas and star particle (not computed when it was "
                         "written): unbound masses not measured")
        lacking.append(lacking_datasets(snap))
        units = units or snap.units
        t_code.append(snap.time)
        t_gyr.append(float(snap.units.time_in_gyr(snap.time)))
        fractions.append(fr)
        del snap  # only the measurements are kept
    if hubble is not None and any(abs(hubble - x) > 1e-12 * hubble for x in headers_h):
        notes.append(f"HubbleParam {hubble:g} (parameters-usedvalues) differs from the snapshot headers' "
                     f"{', '.join(f'{x:g}' for x in sorted(headers_h))}; using {hubble:g}")
    if any(b < a for a, b in zip(t_code, t_code[1:])):
        notes.append("snapshot times are not increasing with the snapshot number")
    return RunSeries(run_dir=run_dir, label=run_dir.resolve().name if label in (None, "-") else label,
                     hubble=hubble if hubble is not None else max(headers_h), units=units, snapshots=snapshots,
                     t_code=np.array(t_code), t_gyr=np.array(t_gyr), fractions=fractions, lacking=lacking,
                     notes=notes)


# --- shared by the figure commands ---------------------------------------------------------------

def add_run_arguments(ap: argparse.ArgumentParser, default_out: str) -> None:
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run output directories")
    ap.add_argument("--out", default=default_out,
                    help=f"PNG to write (default {default_out}); the CSV goes next to it, same stem")
    ap.add_argument("--label", action="append", default=[], metavar="LABEL",
                    help="one per RUN_DIR, in order, repeated as table1's ('-' keeps the directory name)")


def read_runs_or_exit(ap: argparse.ArgumentParser, args, require: dict[str, str] | None = None) -> list[RunSeries]:
    """read_series for every RUN_DIR; ap.error (SystemExit 2) naming the folder on any failure
    or when a run lacks a dataset of ``require`` ({dataset: what it is needed for})."""
    if args.label and len(args.label) != len(args.runs):
        ap.error(f"--label given {len(args.label)} labels for {len(args.runs)} run directories")
    labels = args.label or [None] * len(args.runs)
    out = []
    for run, label in zip(args.runs, labels):
        try:
            s = read_series(run, label)
            for dataset, purpose in (require or {}).items():
                s.require(dataset, purpose)
        except (FileNotFoundError, ValueError) as e:
            ap.error(str(e))
        out.append(s)
    return out


def csv_cell(v) -> str:
    """A CSV cell: text as it is, integers plain, floats at full precision, None/NaN empty."""
    if v is None:
        return ""
    if isinstance(v, (str, Path)):
        return str(v)
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    x = float(v)
    return "" if math.isnan(x) else repr(x)


def write_csv(path, columns, rows) -> None:
    """``rows`` of values in the order of ``columns``; floats at full precision, NaN/None empty."""
    with Path(path).open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([csv_cell(v) for v in r])


def snapshot_columns(s: RunSeries, k: int) -> list:
    """The first columns of every per-snapshot CSV row: run, label, snapshot, t_code, t_gyr."""
    return [s.name, s.label, s.snapshots[k].name, s.t_code[k], s.t_gyr[k]]


SNAPSHOT_COLUMNS = ("run", "label", "snapshot", "t_code", "t_gyr")


def line_styles(n: int) -> list[str]:
    return [("-", "--", "-.", ":")[k % 4] for k in range(n)]
