"""S06 Table 1: stellar, unbound and metal fractions of finished runs next to the paper's rows.

    python -m mpsph.table1 RUN_DIR [RUN_DIR ...] [--out PREFIX] [--time GYR]
        [--label LABEL ...] [--paper CSV]

For each run directory (snapshots, parameters-usedvalues, info.txt, sfr.txt)
the snapshot nearest to t = 1.0 h^-1 Gyr (``--time``) gives the four columns
of physics.md §9:

- M_star/M_bar: mass of PartType4 (stars formed during the run) over gas +
  those stars;
- M_unbound/M_bar: gas + star mass with ½|v - v_cm|² + Φ > 0, v_cm the
  centre-of-mass velocity of all particles (every type, dark matter
  included), Φ the snapshot's Potential; thermal energy not counted;
- f_met^hot: metal mass Z m of gas with A = (γ-1) u ρ^(1-γ) >= A_crit over
  the metal mass in gas + stars; A_crit = A(T = 2T*, ρ = 0.1ρ*) with the
  code's T <-> u convention and the run's HubbleParam;
- f_met^stars: metal mass in stars over the same total.

A run is matched to its S06 row by directory name (D12, F12-0.5, F12-0.5-H, ...)
or by ``--label`` (one per RUN_DIR, in order; ``-`` keeps the directory name).
Output: Markdown on stdout; with ``--out PREFIX`` also PREFIX.md and
PREFIX.csv; the SFR histories of all runs go to PREFIX_sfr.png (sfr.png
without ``--out``), with the stellar mass formed by t in the tables.
Metal columns read "n/a" when a run has no metals at all; a run whose
snapshot lacks Potential (or Metallicity) gets the column left out, and says so.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from . import constants as c
from .analysis import (MetalBudget, a_crit, centre_of_mass_velocity, entropy_from_u, hot_cold_split, metal_budget,
                       mu_for_temperature, unbound_mask)
from .sfrlog import SfrSummary, plot_sfr, read_sfr, summarise
from .snapshot import Snapshot, code_time, load, snapshot_pieces
from .units import Units

PAPER_CSV = Path(__file__).resolve().parents[2] / "data" / "paper" / "paper_table1.csv"
DEFAULT_TIME_GYR = 1.0
# Snapshots of the paper series are 0.05 h^-1 Gyr apart; a farther one is worth a note.
TIME_TOLERANCE_GYR = 0.025
BARYON_TYPES = (0, 4)  # gas and stars formed during the run (the collapses have no IC stars)


# --- inputs ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PaperRow:
    """One row of S06 Table 1 (data/paper/paper_table1.csv)."""

    name: str
    log10_mvir: float
    n_gas: int
    eps_c: float | None
    mstar_over_mbar: float
    munbound_over_mbar: float
    fmet_hot: float
    fmet_stars: float


def read_paper_table(path=PAPER_CSV) -> dict[str, PaperRow]:
    with Path(path).open(newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for r in rows:
        out[r["name"]] = PaperRow(
            name=r["name"], log10_mvir=float(r["log10_mvir_msun_h"]), n_gas=int(r["n_gas"]),
            eps_c=float(r["eps_c"]) if r["eps_c"].strip() else None,
            mstar_over_mbar=float(r["mstar_over_mbar"]), munbound_over_mbar=float(r["munbound_over_mbar"]),
            fmet_hot=float(r["fmet_hot"]), fmet_stars=float(r["fmet_stars"]))
    return out


def read_used_values(path) -> dict[str, str]:
    """``Key value`` lines of parameters-usedvalues; ``%`` lines are comments (empty values)."""
    out = {}
    for line in Path(path).read_text().splitlines():
        s = line.strip()
        if not s or s.startswith("%") or s.startswith("#"):
            continue
        key, _, value = s.partition(" ")
        out[key] = value.strip()
    return out


def read_info_counts(path) -> dict[str, int]:
    """Initial particle counts from info.txt's ``particles: 9000 gas 9000 halo;`` line."""
    m = re.search(r"particles:((?:\s+\d+\s+\w+)+)", Path(path).read_text())
    if m is None:
        return {}
    words = m.group(1).split()
    return {words[k + 1]: int(words[k]) for k in range(0, len(words) - 1, 2)}


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def list_snapshots(run_dir, base: str = "snapshot") -> list[Path]:
    """``<base>_NNN.hdf5`` files and ``snapdir_NNN`` directories, in output order."""
    single = re.compile(rf"^{re.escape(base)}_(\d{{3,}})\.hdf5$")
    multi = re.compile(r"^snapdir_(\d{3,})$")
    found = []
    for p in Path(run_dir).iterdir():
        m = single.match(p.name) if p.is_file() else multi.match(p.name) if p.is_dir() else None
        if m:
            found.append((int(m.group(1)), p))
    return [p for _, p in sorted(found)]


def snapshot_time_gyr(path) -> tuple[float, float]:
    """(code time, h^-1 Gyr) from a snapshot's header, without reading particles."""
    with h5py.File(snapshot_pieces(path)[0], "r") as f:
        units = Units.from_attrs(f["Units"].attrs if "Units" in f else f["Parameters"].attrs)
        comoving = float(f["Header"].attrs.get("Omega0", 0.0)) != 0.0
        t = code_time(dict(f["Header"].attrs), comoving)
    if comoving:
        raise ValueError(f"{path}: comoving snapshot; Table 1 is defined for the isolated collapses")
    return t, float(units.time_in_gyr(t))


def nearest_snapshot(snapshots, t_gyr: float) -> tuple[Path, float, float]:
    """The snapshot whose time in h^-1 Gyr is nearest to t_gyr: (path, code time, Gyr)."""
    if not snapshots:
        raise FileNotFoundError("no snapshots")
    timed = [(p, *snapshot_time_gyr(p)) for p in snapshots]
    return min(timed, key=lambda x: abs(x[2] - t_gyr))


# --- the measurement -----------------------------------------------------------------------------

@dataclass
class Fractions:
    """Table 1 quantities of one snapshot (masses in code units)."""

    a_crit: float
    v_frame: np.ndarray
    m_total: float
    m_gas: float
    m_star: float
    m_unbound: float | None = None
    m_unbound_gas: float | None = None
    m_gas_hot: float | None = None             # gas with A >= A_crit (Fig. 6)
    metals: MetalBudget | None = None
    metals_unbound_gas: float | None = None    # metal mass in unbound gas (Fig. 12)
    m_star_initial: float | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def m_bar(self) -> float:
        return self.m_gas + self.m_star

    @property
    def mstar_over_mbar(self) -> float:
        return self.m_star / self.m_bar

    @property
    def munbound_over_mbar(self) -> float | None:
        return None if self.m_unbound is None else self.m_unbound / self.m_bar

    @property
    def fmet_hot(self) -> float | None:
        return None if self.metals is None else self.metals.hot_fraction

    @property
    def fmet_stars(self) -> float | None:
        return None if self.metals is None else self.metals.star_fraction

    @property
    def m_gas_cold(self) -> float | None:
        return None if self.m_gas_hot is None else self.m_gas - self.m_gas_hot

    @property
    def fmet_unbound_gas(self) -> float | None:
        """Metals in unbound gas over all metals in gas and stars (Fig. 12)."""
        if self.metals_unbound_gas is None or self.metals is None or self.metals.total <= 0:
            return None
        return self.metals_unbound_gas / self.metals.total

    def mean_metallicity(self, component: str) -> float | None:
        """Mass-weighted Z of "cold" gas, "hot" gas or "stars" (Fig. 9); None if it has no mass."""
        if self.metals is None or self.m_gas_hot is None:
            return None
        metal, mass = {"cold": (self.metals.gas - self.metals.hot_gas, self.m_gas_cold),
                       "hot": (self.metals.hot_gas, self.m_gas_hot),
                       "stars": (self.metals.stars, self.m_star)}[component]
        return metal / mass if mass > 0 else None


def _count(d: dict) -> int:
    return len(d["Masses"]) if "Masses" in d else 0


def snapshot_fractions(snap: Snapshot, hubble: float | None = None) -> Fractions:
    """The four Table 1 columns of one (non-comoving) snapshot.

    ``hubble`` is the run's HubbleParam (default: the snapshot header's); it
    only enters A_crit, through ρ* in code units.
    """
    if snap.comoving:
        raise ValueError(f"{snap.files[0]}: comoving snapshot; Table 1 is defined for the isolated collapses")
    h = snap.hubble if hubble is None else hubble
    gamma = float(snap.config.get("GAMMA", c.GAMMA))
    t_crit = 2.0 * c.T_STAR_K
    acrit = a_crit(t_crit, 0.1 * c.RHO_STAR_CGS, mu=mu_for_temperature(t_crit), units=snap.units, h=h, gamma=gamma)
    gas = snap.particles.get(0, {})
    stars = snap.particles.get(4, {})
    n_gas, n_star = _count(gas), _count(stars)
    if n_gas + n_star == 0:
        raise ValueError(f"{snap.files[0]}: no gas and no stars, no baryon fractions")
    m_gas = float(np.sum(gas["Masses"], dtype=np.float64)) if n_gas else 0.0
    m_star = float(np.sum(stars["Masses"], dtype=np.float64)) if n_star else 0.0
    moving = [d for d in snap.particles.values() if _count(d) and "Velocities" in d]
    v_frame = centre_of_mass_velocity([d["Velocities"] for d in moving], [d["Masses"] for d in moving])
    out = Fractions(a_crit=acrit, v_frame=v_frame, m_total=float(sum(np.sum(d["Masses"], dtype=np.float64)
                                                                       for d in snap.particles.values() if _count(d))),
                    m_gas=m_gas, m_star=m_star)
    if n_star and "InitialMass" in stars:
        out.m_star_initial = float(np.sum(stars["InitialMass"], dtype=np.float64))
    baryons = [(t, d) for t, d in ((0, gas), (4, stars)) if _count(d)]

    hot = None
    if n_gas:
        hot, _ = hot_cold_split(entropy_from_u(gas["InternalEnergy"].astype(np.float64),
                                               gas["Density"].astype(np.float64), gamma), acrit)
        out.m_gas_hot = float(np.sum(gas["Masses"][hot], dtype=np.float64))
    else:
        out.m_gas_hot = 0.0

    gas_unbound = None
    lacking = [f"PartType{t}" for t, d in baryons if "Potential" not in d]
    if lacking:
        out.notes.append(f"no Potential dataset in {', '.join(lacking)}: M_unbound/M_bar not measured")
    else:
        masks = {t: unbound_mask(d["Velocities"], d["Potential"], v_frame) for t, d in baryons}
        unbound = {t: float(np.sum(d["Masses"][masks[t]], dtype=np.float64)) for t, d in baryons}
        out.m_unbound = sum(unbound.values())
        out.m_unbound_gas = unbound.get(0, 0.0)
        gas_unbound = masks.get(0)

    lacking = [f"PartType{t}" for t, d in baryons if "Metallicity" not in d]
    if lacking:
        out.notes.append(f"no Metallicity dataset in {', '.join(lacking)}: metal fractions not measured")
    else:
        if n_gas:
            gas_part = (gas["Masses"], gas["Metallicity"], hot)
        else:
            gas_part = (np.zeros(0), np.zeros(0), np.zeros(0, bool))
        star_part = (stars["Masses"], stars["Metallicity"]) if n_star else (np.zeros(0), np.zeros(0))
        out.metals = metal_budget(*gas_part, *star_part)
        if gas_unbound is not None:
            out.metals_unbound_gas = float(np.sum(gas["Masses"][gas_unbound].astype(np.float64)
                                                  * gas["Metallicity"][gas_unbound], dtype=np.float64))
        elif not n_gas:
            out.metals_unbound_gas = 0.0
        if out.metals.total == 0:
            out.notes.append("no metal mass in gas or stars: metal fractions n/a")
    return out


@dataclass
class RunResult:
    """Everything one run contributes to the tables."""

    run_dir: Path
    label: str
    snapshot: Path
    t_code: float
    t_gyr: float
    hubble: float
    units: Units
    fractions: Fractions
    n_gas_initial: int | None
    n_gas: int
    n_star: int
    n_dark: int
    eps_c: float | None
    decoupling_alpha: float | None
    paper: PaperRow | None
    sfr: SfrSummary | None = None
    sfr_curve: tuple[np.ndarray, np.ndarray] | None = None  # (t [h^-1 Gyr], SFR [Msun/yr])
    notes: list[str] = field(default_factory=list)

    @property
    def log10_mtot(self) -> float:
        """Total mass in h^-1 Msun (the paper's M_vir column)."""
        return math.log10(self.fractions.m_total * self.units.mass_g / c.SOLAR_MASS_G)


def measure_run(run_dir, *, t_gyr: float = DEFAULT_TIME_GYR, label: str | None = None,
                paper: dict[str, PaperRow] | None = None) -> RunResult:
    """Pick the snapshot nearest to t_gyr, measure it and attach the paper row and sfr.txt summary."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"{run_dir}: not a directory")
    name = run_dir.resolve().name
    label = name if label in (None, "-") else label
    used = read_used_values(run_dir / "parameters-usedvalues") if (run_dir / "parameters-usedvalues").is_file() else {}
    notes = [] if used else ["no parameters-usedvalues: parameters taken from the snapshot"]
    snapshots = list_snapshots(run_dir, used.get("SnapshotFileBase", "snapshot"))
    if not snapshots:
        raise FileNotFoundError(f"{run_dir}: no snapshot_NNN.hdf5 or snapdir_NNN")
    path, t_code, t_snap = nearest_snapshot(snapshots, t_gyr)
    if abs(t_snap - t_gyr) > TIME_TOLERANCE_GYR:
        notes.append(f"nearest snapshot is {t_snap - t_gyr:+.3f} h^-1 Gyr from the requested {t_gyr:g}")
    snap = load(path)

    def param(key):
        return _number(used[key]) if key in used else _number(snap.parameters.get(key))

    hubble = param("HubbleParam")
    if hubble is None:
        hubble = snap.hubble
    elif abs(hubble - snap.hubble) > 1e-12 * hubble:
        notes.append(f"HubbleParam {hubble:g} (parameters-usedvalues) differs from the snapshot header's "
                     f"{snap.hubble:g}; using {hubble:g}")
    decoupling_on = param("DecouplingOn")
    alpha = param("DecouplingAlpha") if decoupling_on is None or decoupling_on != 0 else None
    # eps_c only means something with feedback on (runs written before FeedbackOn existed have neither key)
    feedback_on = param("FeedbackOn")
    eps_c = param("FeedbackEpsilonC") if feedback_on is not None and feedback_on != 0 else None
    fr = snapshot_fractions(snap, hubble)
    counts = read_info_counts(run_dir / "info.txt") if (run_dir / "info.txt").is_file() else {}
    result = RunResult(
        run_dir=run_dir, label=label, snapshot=path, t_code=t_code, t_gyr=t_snap, hubble=hubble, units=snap.units,
        fractions=fr, n_gas_initial=counts.get("gas"), n_gas=_count(snap.gas), n_star=_count(snap.stars),
        n_dark=_count(snap.dm), eps_c=eps_c, decoupling_alpha=alpha,
        paper=(paper or {}).get(label), notes=notes + fr.notes)
    sfr_path = run_dir / "sfr.txt"
    if sfr_path.is_file():
        cols = read_sfr(sfr_path)
        result.sfr = summarise(cols, t_code, hubble=hubble, units=snap.units)
        result.sfr_curve = (snap.units.time_in_gyr(cols["time"]), cols["sfr_msun_per_yr"])
        if not result.sfr.covered:
            result.notes.append(f"sfr.txt ends before t = {t_snap:.4g} h^-1 Gyr")
    else:
        result.notes.append("no sfr.txt")
    return result


# --- output ----------------------------------------------------------------------------------------

def _fmt(x, digits=3, missing="—") -> str:
    return missing if x is None else f"{x:.{digits}f}"


def _metal(fr: Fractions, name: str, digits=3) -> str:
    if fr.metals is None:
        return "—"
    value = getattr(fr, name)
    return "n/a" if value is None else f"{value:.{digits}f}"


def markdown(results: list[RunResult], t_gyr: float) -> str:
    lines = [f"## S06 Table 1 at t = {t_gyr:g} h^-1 Gyr", "",
             "| run | source | t (h^-1 Gyr) | log10 M_tot (h^-1 Msun) | N_gas | N_dark | eps_c "
             "| M_star/M_bar | M_unbound/M_bar | f_met^hot | f_met^stars |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        fr = r.fractions
        n_gas = r.n_gas_initial if r.n_gas_initial is not None else r.n_gas
        lines.append(f"| {r.label} | mpsph | {r.t_gyr:.3f} | {r.log10_mtot:.2f} | {n_gas} | {r.n_dark} | "
                     f"{_fmt(r.eps_c, 1, '–')} | {fr.mstar_over_mbar:.3f} | {_fmt(fr.munbound_over_mbar)} | "
                     f"{_metal(fr, 'fmet_hot')} | {_metal(fr, 'fmet_stars')} |")
        p = r.paper
        if p is not None:
            lines.append(f"| {r.label} | S06 | 1.0 | {p.log10_mvir:g} | {p.n_gas} | {p.n_gas} | "
                         f"{_fmt(p.eps_c, 1, '–')} | {p.mstar_over_mbar:.3f} | {p.munbound_over_mbar:.3f} | "
                         f"{p.fmet_hot:.3f} | {p.fmet_stars:.3f} |")
            d = differences(r)
            lines.append(f"| {r.label} | mpsph − S06 | | | | | | "
                         + " | ".join("—" if d[k] is None else f"{d[k]:+.3f}" for k in DIFF_COLUMNS) + " |")
    lines += ["", "Definitions (physics.md §9): M_bar = gas + stars formed during the run; unbound = "
              "½|v − v_cm|² + Φ > 0 with v_cm the centre-of-mass velocity of all particles (dark matter "
              "included) and Φ the snapshot's Potential, thermal energy not counted; hot = "
              "A = (γ−1) u ρ^(1−γ) ≥ A_crit(T = 8e4 K, ρ = 0.1ρ*, μ_ionised, run's h); metal mass = Z m, "
              "fractions of the metals in gas + stars. N_gas is the initial gas count (info.txt). "
              "n/a: no metals at all; —: not measurable from the snapshot (see notes).", ""]
    for r in results:
        fr = r.fractions
        frame = ", ".join(f"{v:.4g}" for v in fr.v_frame)
        extra = [f"{r.snapshot.name} (code time {r.t_code:.5g})", f"h = {r.hubble:g}", f"A_crit = {fr.a_crit:.5g}",
                 f"v_cm = ({frame}) km/s"]
        if fr.m_unbound_gas is not None:
            extra.append(f"unbound gas alone / M_bar = {fr.m_unbound_gas / fr.m_bar:.3f}")
        if r.decoupling_alpha is not None:
            extra.append(f"DecouplingAlpha = {r.decoupling_alpha:g}")
        if r.paper is None:
            extra.append("no S06 row of this name")
        lines.append(f"- {r.label}: " + "; ".join(extra + r.notes))
    with_sfr = [r for r in results if r.sfr is not None]
    if with_sfr:
        lines += ["", f"### Stellar mass formed by t = {t_gyr:g} h^-1 Gyr (sfr.txt)", "",
                  "| run | ∫ SFR dt (Msun) | stellar_mass_formed (Msun) | stellar_mass_formed (code mass) "
                  "| stars in snapshot (code mass) | their initial mass (code mass) |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for r in with_sfr:
            s, fr = r.sfr, r.fractions
            g = lambda x: "—" if x is None else f"{x:.4g}"  # noqa: E731
            lines.append(f"| {r.label} | {s.integral_msun:.4g} | {g(s.formed_msun)} | {g(s.formed_code)} | "
                         f"{fr.m_star:.4g} | {g(fr.m_star_initial)} |")
    return "\n".join(lines) + "\n"


DIFF_COLUMNS = ("mstar_over_mbar", "munbound_over_mbar", "fmet_hot", "fmet_stars")


def differences(r: RunResult) -> dict[str, float | None]:
    """mpsph − S06 for the four columns (None without a paper row or a measured value)."""
    out = {}
    for k in DIFF_COLUMNS:
        mine = getattr(r.fractions, k)
        theirs = None if r.paper is None else getattr(r.paper, k)
        out[k] = None if mine is None or theirs is None else mine - theirs
    return out


CSV_COLUMNS = (
    "run", "label", "snapshot", "t_code", "t_gyr", "hubble", "eps_c", "decoupling_alpha", "a_crit",
    "n_gas_initial", "n_gas", "n_star", "n_dark", "log10_mtot_msun_h", "m_total", "m_bar", "m_star",
    "m_star_initial", "m_unbound", "m_unbound_gas", "m_metals", "vcm_x", "vcm_y", "vcm_z",
    "mstar_over_mbar", "munbound_over_mbar", "fmet_hot", "fmet_stars",
    "sfr_integral_msun", "stellar_mass_formed_msun",
    "paper_log10_mvir_msun_h", "paper_n_gas", "paper_eps_c", "paper_mstar_over_mbar",
    "paper_munbound_over_mbar", "paper_fmet_hot", "paper_fmet_stars",
    *(f"diff_{k}" for k in DIFF_COLUMNS),
)


def csv_text(results: list[RunResult]) -> str:
    """One row per run, full precision; empty = not measured/no paper row, n/a = no metals."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    num = lambda x: "" if x is None else repr(float(x))  # noqa: E731
    for r in results:
        fr, p, s = r.fractions, r.paper, r.sfr
        metal = (lambda name: "" if fr.metals is None else
                 ("n/a" if getattr(fr, name) is None else repr(getattr(fr, name))))
        w.writerow([
            r.run_dir.resolve().name, r.label, r.snapshot.name, num(r.t_code), num(r.t_gyr), num(r.hubble),
            num(r.eps_c), num(r.decoupling_alpha), num(fr.a_crit),
            "" if r.n_gas_initial is None else r.n_gas_initial, r.n_gas, r.n_star, r.n_dark,
            num(r.log10_mtot), num(fr.m_total), num(fr.m_bar), num(fr.m_star), num(fr.m_star_initial),
            num(fr.m_unbound), num(fr.m_unbound_gas), num(None if fr.metals is None else fr.metals.total),
            *(num(v) for v in fr.v_frame),
            num(fr.mstar_over_mbar), num(fr.munbound_over_mbar), metal("fmet_hot"), metal("fmet_stars"),
            num(s.integral_msun if s else None), num(s.formed_msun if s else None),
            *(("",) * 7 if p is None else (num(p.log10_mvir), p.n_gas, num(p.eps_c), num(p.mstar_over_mbar),
                                           num(p.munbound_over_mbar), num(p.fmet_hot), num(p.fmet_stars))),
            *(num(v) for v in differences(r).values()),
        ])
    return buf.getvalue()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.table1", description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run output directories")
    ap.add_argument("--out", metavar="PREFIX", help="write PREFIX.md, PREFIX.csv and PREFIX_sfr.png")
    ap.add_argument("--time", type=float, default=DEFAULT_TIME_GYR, metavar="GYR",
                    help="time in h^-1 Gyr (default 1.0, the paper's); the nearest snapshot is used")
    ap.add_argument("--label", action="append", metavar="LABEL",
                    help="S06 row name per RUN_DIR, in order ('-' keeps the directory name)")
    ap.add_argument("--paper", default=str(PAPER_CSV), metavar="CSV", help="the S06 Table 1 rows")
    args = ap.parse_args(argv)
    if args.label is not None and len(args.label) != len(args.runs):
        ap.error(f"--label given {len(args.label)} times for {len(args.runs)} run directories")
    labels = args.label or [None] * len(args.runs)
    paper = read_paper_table(args.paper)
    results = []
    for run, label in zip(args.runs, labels):
        try:
            results.append(measure_run(run, t_gyr=args.time, label=label, paper=paper))
        except (FileNotFoundError, ValueError, KeyError) as e:
            ap.error(f"{run}: {e}")
    text = markdown(results, args.time)
    sys.stdout.write(text)
    png = Path(f"{args.out}_sfr.png") if args.out else Path("sfr.png")
    curves = [(r.label, *r.sfr_curve) for r in results if r.sfr_curve is not None]
    if args.out:
        Path(f"{args.out}.md").write_text(text)
        Path(f"{args.out}.csv").write_text(csv_text(results))
        print(f"wrote {args.out}.md, {args.out}.csv", file=sys.stderr)
    if curves:
        plot_sfr(curves, png, t_mark_gyr=args.time)
        print(f"wrote {png}", file=sys.stderr)
    else:
        print("no sfr.txt in any run: no SFR plot", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
