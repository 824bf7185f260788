"""Runs of the S06 collapse suite grouped by total mass, ε_c and resolution, for
the figures that compare them (Figs 4, 5, 10, 11, 12).

Every run is measured with :func:`mpsph.table1.measure_run` (nearest snapshot
to the requested time, the run's HubbleParam, ε_c only when FeedbackOn is set,
the sfr.txt curve), so these figures use exactly the Table 1 definitions.

- ε_c: from parameters-usedvalues (``FeedbackEpsilonC`` with ``FeedbackOn 1``);
  None = no energy feedback (the D runs).
- high resolution: the label ends with ``-H`` (S06's names: F12-0.5-H is the
  40000-particle twin of F12-0.5); the initial gas count from info.txt is
  reported beside it in the CSVs.
- total mass: all particles of the measured snapshot, log10 in h^-1 M☉
  (``RunResult.log10_mtot``); runs whose masses agree to 0.05 dex share a
  mass group (one panel of Fig. 10).

Errors (missing folder, no snapshot, unreadable file) become SystemExit
naming the folder, as the commands report them.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path

from .table1 import RunResult, measure_run
from .timeseries import csv_cell, write_csv as timeseries_write_csv

HIGH_RES_SUFFIX = "-H"
# Paper line styles (S06 Figs 10-12): no feedback solid, ε_c = 0.1 dotted, 0.5 dashed, 0.9 dash-dotted.
EPS_STYLES = {None: "-", 0.1: ":", 0.5: "--", 0.9: "-."}
EXTRA_STYLES = [(0, (5, 1, 1, 1, 1, 1)), (0, (1, 3)), (0, (8, 3))]


@dataclass
class SuiteRun:
    """One measured run and where it sits in the suite."""

    result: RunResult

    @property
    def label(self) -> str:
        return self.result.label

    @property
    def name(self) -> str:
        """The folder's name."""
        return self.result.run_dir.resolve().name

    @property
    def eps_c(self) -> float | None:
        return self.result.eps_c

    @property
    def high_res(self) -> bool:
        return self.label.endswith(HIGH_RES_SUFFIX)

    @property
    def base_label(self) -> str:
        """The label of the 9000-particle twin (F12-0.5 for F12-0.5-H; itself otherwise)."""
        return self.label[: -len(HIGH_RES_SUFFIX)] if self.high_res else self.label

    @property
    def log10_mtot(self) -> float:
        return self.result.log10_mtot

    @property
    def mass_key(self) -> float:
        """log10 M_tot rounded to 0.1 dex: runs of one nominal mass share it."""
        return round(self.log10_mtot, 1)

    @property
    def m_tot_msun_h(self) -> float:
        return 10.0 ** self.log10_mtot


def measure(run_dir, t_gyr: float, label: str | None = None, *, need_sfr: bool = False) -> SuiteRun:
    """table1.measure_run with errors as SystemExit naming the folder."""
    try:
        r = measure_run(run_dir, t_gyr=t_gyr, label=label)
    except (FileNotFoundError, ValueError, KeyError, OSError) as e:
        text = str(e)
        raise SystemExit(f"error: {text if str(run_dir) in text else f'{run_dir}: {text}'}") from e
    if need_sfr and r.sfr_curve is None:
        raise SystemExit(f"error: {run_dir}: no sfr.txt")
    return SuiteRun(r)


def measure_all(run_dirs, t_gyr: float, labels=None, *, need_sfr: bool = False) -> list[SuiteRun]:
    labels = labels or [None] * len(run_dirs)
    if len(labels) != len(run_dirs):
        raise SystemExit(f"error: --label given {len(labels)} times for {len(run_dirs)} run directories")
    return [measure(d, t_gyr, lab, need_sfr=need_sfr) for d, lab in zip(run_dirs, labels)]


def series(runs: list[SuiteRun]) -> dict[tuple[float | None, bool], list[SuiteRun]]:
    """Runs keyed by (ε_c, high resolution), each list sorted by total mass; keys in
    plotting order (no feedback first, then ε_c ascending; 9000-particle lines before -H)."""
    out: dict[tuple[float | None, bool], list[SuiteRun]] = {}
    for r in runs:
        out.setdefault((r.eps_c, r.high_res), []).append(r)
    order = sorted(out, key=lambda k: (k[1], -1.0 if k[0] is None else k[0]))
    return {k: sorted(out[k], key=lambda r: r.log10_mtot) for k in order}


def by_mass(runs: list[SuiteRun]) -> dict[float, list[SuiteRun]]:
    """Runs keyed by mass group (ascending), each list in series order (D, then ε_c ascending)."""
    out: dict[float, list[SuiteRun]] = {}
    for r in runs:
        out.setdefault(r.mass_key, []).append(r)
    key = lambda r: (r.high_res, -1.0 if r.eps_c is None else r.eps_c, r.label)  # noqa: E731
    return {m: sorted(out[m], key=key) for m in sorted(out)}


def eps_label(eps_c: float | None) -> str:
    return "no feedback" if eps_c is None else rf"$\epsilon_c$ = {eps_c:g}"


def line_style(eps_c: float | None):
    if eps_c in EPS_STYLES:
        return EPS_STYLES[eps_c]
    return EXTRA_STYLES[int(round(eps_c * 10)) % len(EXTRA_STYLES)]


def num(x) -> str:
    """CSV number (timeseries.csv_cell; booleans as 0/1)."""
    return str(int(x)) if isinstance(x, bool) else csv_cell(x)


def write_csv(path, columns, rows) -> None:
    """``rows`` of dicts keyed by ``columns`` (timeseries.write_csv takes them in order)."""
    timeseries_write_csv(path, columns, ([row[c] if isinstance(row[c], str) else num(row[c]) for c in columns]
                                         for row in rows))


def csv_path(png) -> Path:
    """fig11.png -> fig11.csv, next to the PNG."""
    return Path(png).with_suffix(".csv")


def parser(prog: str, doc: str, default_out: str, default_time: float | None, *,
           one_run: bool = False) -> argparse.ArgumentParser:
    """The options every suite figure shares: RUN_DIR..., --out, --label, (--time).
    ``one_run``: a single RUN_DIR (still a one-element list in ``runs``)."""
    ap = argparse.ArgumentParser(prog=f"python -m mpsph.{prog}", description=doc.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    if one_run:
        ap.add_argument("runs", nargs=1, metavar="RUN_DIR", help="run output directory")
    else:
        ap.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run output directories")
    ap.add_argument("--out", default=default_out, metavar="PNG",
                    help=f"PNG to write (default {default_out}); the CSV goes next to it (.csv)")
    ap.add_argument("--label", action="append", metavar="LABEL",
                    help="run name per RUN_DIR, in order ('-' keeps the directory name); "
                         "a name ending in -H marks a 40000-particle run")
    if default_time is not None:
        ap.add_argument("--time", type=float, default=default_time, metavar="GYR",
                        help=f"time in h^-1 Gyr (default {default_time:g}); the nearest snapshot is used")
    return ap


def time_notes(runs: list[SuiteRun], only: str | None = None) -> list[str]:
    """measure_run's notes (snapshot far from the requested time, missing datasets), per run;
    with ``only``, just the notes containing that text."""
    return [f"note: {r.label}: {n}" for r in runs for n in r.result.notes if only is None or only in n]


def mass_label(log10_m: float) -> str:
    return rf"$M_{{\rm tot}} = 10^{{{log10_m:.3g}}}\,h^{{-1}}$M$_\odot$"


def is_finite(x) -> bool:
    return x is not None and math.isfinite(x)


def plot_against_mass(ax, runs: list[SuiteRun], value, *, lw: float = 1.2, tag: str = "") -> None:
    """One line per ε_c (9000-particle runs, joined in mass order; no feedback solid)
    and the -H runs as squared asterisks; ``value(run)`` gives y (None: left out)."""
    for (eps, high), group in series(runs).items():
        pts = [(r.log10_mtot, value(r)) for r in group]
        pts = [(x, y) for x, y in pts if is_finite(y)]
        if not pts:
            continue
        x, y = zip(*pts)
        name = f"{eps_label(eps)}{tag}"
        if high:
            ax.plot(x, y, ls="none", marker="s", mfc="none", mec="k", ms=9, mew=lw)
            ax.plot(x, y, ls="none", marker="*", color="k", ms=7, label=f"{name}, 40000 (-H)")
        else:
            ax.plot(x, y, ls=line_style(eps), color="k", lw=lw, marker="." if len(x) == 1 else None,
                    label=name)


def against_mass_main(prog: str, doc: str, default_out: str, default_time: float, columns, row, plot, argv=None) -> int:
    """The command of a figure against mass (Figs 11, 12): measure, CSV, PNG."""
    import sys

    args = parser(prog, doc, default_out, default_time).parse_args(argv)
    runs = measure_all(args.runs, args.time, args.label)
    for note in time_notes(runs):
        print(note, file=sys.stderr)
    write_csv(csv_path(args.out), columns, [row(r) for r in runs])
    plot(runs, args.out, args.time)
    print(f"wrote {args.out}, {csv_path(args.out)}", file=sys.stderr)
    return 0
