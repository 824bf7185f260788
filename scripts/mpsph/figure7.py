"""S06 Figure 7: star formation rate (left) and integrated stellar mass
fraction (right) against time, one curve per run.

    python -m mpsph.figure7 RUN_DIR [RUN_DIR ...] [--out fig7.png] [--label LABEL ...] [--bin GYR]

Left: sfr.txt's ``sfr_msun_per_yr`` (physical Msun/yr) averaged in bins of
0.01 h^-1 Gyr (``--bin``; sfrlog.bin_sfr, as Table 1's SFR plot), t = code time
in h^-1 Gyr. Right, solid with markers: M_star/M_bar of each snapshot, the
current mass of the stars formed over gas + those stars (Table 1's column,
table1.snapshot_fractions). Right, thin dotted: sfr.txt's cumulative
``stellar_mass_formed`` over the initial baryon mass (M_bar of the first
snapshot) — the mass turned into stars, before the stars return mass to the
gas, so it lies above the solid curve once stars lose mass; it is compared with
the snapshots' Σ InitialMass / M_bar, and a difference of more than 0.1 % is
noted. Writes the PNG, PREFIX.csv (one row per run per snapshot) and
PREFIX_sfr.csv (one row per run per SFR bin) next to it. A run without sfr.txt
is refused.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from .sfrlog import bin_sfr, read_sfr
from .timeseries import (SNAPSHOT_COLUMNS, RunSeries, add_run_arguments, line_styles, read_runs_or_exit,
                         snapshot_columns, write_csv)

DEFAULT_BIN_GYR = 0.01
AGREEMENT = 1e-3  # relative: stellar_mass_formed against Σ InitialMass

CSV_COLUMNS = SNAPSHOT_COLUMNS + (
    "m_bar", "m_star", "m_star_initial", "stellar_mass_formed",
    "mstar_over_mbar", "mstar_initial_over_mbar", "formed_over_mbar_initial")
SFR_CSV_COLUMNS = ("run", "label", "t_gyr", "bin_gyr", "sfr_msun_per_yr")


class StarFormation:
    """One run: its snapshot series and its sfr.txt."""

    def __init__(self, series: RunSeries, bin_gyr: float = DEFAULT_BIN_GYR):
        path = series.run_dir / "sfr.txt"
        if not path.is_file():
            raise FileNotFoundError(f"{series.run_dir}: no sfr.txt (the SFR panel of Fig. 7 needs it)")
        try:
            self.log = read_sfr(path)
        except ValueError as e:
            raise ValueError(f"{series.run_dir}: {e}") from e
        self.series = series
        self.bin_gyr = bin_gyr
        self.log_t_gyr = np.asarray(series.units.time_in_gyr(self.log["time"]), dtype=np.float64)
        self.m_bar_initial = float(series.m_bar[0])
        self.notes = list(series.notes)
        m_bar = series.m_bar
        if np.any(np.abs(m_bar - self.m_bar_initial) > 1e-6 * self.m_bar_initial):
            self.notes.append(f"M_bar changes between snapshots ({m_bar.min():.6g} to {m_bar.max():.6g}); "
                              f"stellar_mass_formed is divided by the first, {self.m_bar_initial:.6g}")

    def binned_sfr(self) -> tuple[np.ndarray, np.ndarray]:
        """(bin centres in h^-1 Gyr, mean SFR in Msun/yr)."""
        return bin_sfr(self.log_t_gyr, self.log["sfr_msun_per_yr"], self.bin_gyr)

    def formed_at_snapshots(self) -> np.ndarray:
        """stellar_mass_formed at each snapshot's code time (linear in the log; NaN before it or without
        the column)."""
        t = self.log["time"]
        if "stellar_mass_formed" not in self.log or not len(t):
            return np.full(len(self.series.snapshots), np.nan)
        formed = np.interp(self.series.t_code, t, self.log["stellar_mass_formed"])
        return np.where(self.series.t_code < t[0], np.nan, formed)

    def columns(self) -> dict[str, np.ndarray]:
        s = self.series
        m_bar, m_star, m_init, formed = s.m_bar, s.m_star, s.m_star_initial, self.formed_at_snapshots()
        return {"m_bar": m_bar, "m_star": m_star, "m_star_initial": m_init, "stellar_mass_formed": formed,
                "mstar_over_mbar": m_star / m_bar, "mstar_initial_over_mbar": m_init / m_bar,
                "formed_over_mbar_initial": formed / self.m_bar_initial}

    def disagreements(self) -> list[str]:
        """Snapshots where stellar_mass_formed and Σ InitialMass differ by more than AGREEMENT."""
        cols = self.columns()
        formed, init = cols["stellar_mass_formed"], cols["m_star_initial"]
        scale = np.maximum(np.abs(init), 1e-12 * self.m_bar_initial)
        bad = np.flatnonzero(np.isfinite(formed) & np.isfinite(init) & (np.abs(formed - init) > AGREEMENT * scale))
        return [f"{self.series.snapshots[k].name}: sfr.txt stellar_mass_formed {formed[k]:.6g} but the stars' "
                f"InitialMass sums to {init[k]:.6g}" for k in bad]


def rows(runs: list[StarFormation]) -> list[list]:
    out = []
    for r in runs:
        cols = r.columns()
        for k in range(len(r.series.snapshots)):
            out.append(snapshot_columns(r.series, k) + [cols[n][k] for n in CSV_COLUMNS[len(SNAPSHOT_COLUMNS):]])
    return out


def sfr_rows(runs: list[StarFormation]) -> list[list]:
    out = []
    for r in runs:
        for t, sfr in zip(*r.binned_sfr()):
            out.append([r.series.name, r.series.label, t, r.bin_gyr, sfr])
    return out


def plot_figure7(runs: list[StarFormation], out) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for r, ls in zip(runs, line_styles(len(runs))):
        s = r.series
        tb, sb = r.binned_sfr()
        (line,) = left.step(tb, sb, where="mid", ls=ls, lw=1.2, label=s.label)
        cols = r.columns()
        right.plot(s.t_gyr, cols["mstar_over_mbar"], ls=ls, marker=".", ms=4, lw=1.3, color=line.get_color(),
                   label=s.label)
        if "stellar_mass_formed" in r.log:
            right.plot(r.log_t_gyr, r.log["stellar_mass_formed"] / r.m_bar_initial, ls=":", lw=0.8,
                       color=line.get_color())
    left.set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    left.set_ylabel(rf"SFR [M$_\odot$ yr$^{{-1}}$], mean over {runs[0].bin_gyr:g} $h^{{-1}}$ Gyr")
    right.set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    right.set_ylabel(r"$M_{\rm star}/M_{\rm bar}$ (dotted: formed, sfr.txt)")
    for ax in (left, right):
        ax.set_ylim(bottom=0)
    left.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure7", description=__doc__.split("\n\n")[0])
    add_run_arguments(ap, "fig7.png")
    ap.add_argument("--bin", type=float, default=DEFAULT_BIN_GYR, metavar="GYR",
                    help="SFR bin width in h^-1 Gyr (default 0.01, as Table 1)")
    args = ap.parse_args(argv)
    if not args.bin > 0:
        ap.error("--bin must be positive")
    runs = []
    for s in read_runs_or_exit(ap, args):
        try:
            runs.append(StarFormation(s, args.bin))
        except (FileNotFoundError, ValueError) as e:
            ap.error(str(e))
    out = Path(args.out)
    csv_path, sfr_path = out.with_suffix(".csv"), out.with_name(out.stem + "_sfr.csv")
    write_csv(csv_path, CSV_COLUMNS, rows(runs))
    write_csv(sfr_path, SFR_CSV_COLUMNS, sfr_rows(runs))
    plot_figure7(runs, out)
    for r in runs:
        for note in r.notes + r.disagreements():
            print(f"note: {r.series.label}: {note}")
    print(f"wrote {out}, {csv_path}, {sfr_path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
