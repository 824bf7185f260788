"""S06 Figure 9: fraction of the metals in cold gas, hot gas and stars (left),
and the mean metallicity of each (right), against time, one curve per run.

    python -m mpsph.figure9 RUN_DIR [RUN_DIR ...] [--out fig9.png] [--label LABEL ...] [--final-time GYR]

Every snapshot is measured with table1.snapshot_fractions (mpsph.timeseries):
metal mass = Metallicity × Masses; cold gas A < A_crit, hot gas A >= A_crit,
stars = the stars formed during the run. Left panels: each component's metal
mass over the run's *final* total metal mass in gas + stars (S06: "normalized
to the final total mass in heavy elements"), so the three add up to 1 only at
the final time and to M_Z(t)/M_Z(final) before it. "Final" is the last
snapshot of the run, or with ``--final-time`` the snapshot nearest to that
time in h^-1 Gyr; later snapshots are then left out. A run without metals at
the final time gets empty fractions (and a note). Right panels: mass-weighted
mean Z of each component in units of Z☉ = 0.02 (constants.SOLAR_METALLICITY,
the Z☉ of the SD93 cooling tables' [Fe/H] axis); empty where the component has
no mass. Writes the PNG and, next to it with the same stem, a CSV with one row
per run per snapshot. Runs whose snapshots lack Metallicity are refused.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from . import constants as c
from .timeseries import (SNAPSHOT_COLUMNS, RunSeries, add_run_arguments, line_styles, read_runs_or_exit,
                         snapshot_columns, write_csv)

COMPONENTS = ("cold", "hot", "stars")
CSV_COLUMNS = SNAPSHOT_COLUMNS + (
    "final_snapshot", "metals_final", "metals_cold", "metals_hot", "metals_stars", "metals_total",
    "fmet_cold", "fmet_hot", "fmet_stars", "m_gas_cold", "m_gas_hot", "m_star",
    "z_cold_solar", "z_hot_solar", "z_stars_solar")
LABELS = {"cold": r"cold gas ($A < A_{\rm crit}$)", "hot": r"hot gas ($A \geq A_{\rm crit}$)", "stars": "stars"}


class MetalHistory:
    """One run up to its final snapshot, normalised to the metal mass there."""

    def __init__(self, series: RunSeries, final_time_gyr: float | None = None):
        self.series = series
        self.notes = list(series.notes)
        if final_time_gyr is None:
            self.final = len(series.snapshots) - 1
        else:
            self.final = int(np.argmin(np.abs(series.t_gyr - final_time_gyr)))
            if abs(series.t_gyr[self.final] - final_time_gyr) > 0.025:
                self.notes.append(f"final snapshot {series.snapshots[self.final].name} is at "
                                  f"{series.t_gyr[self.final]:.3f} h^-1 Gyr, not {final_time_gyr:g}")
        self.metals_final = float(series.metals_total[self.final])
        if not self.metals_final > 0:
            self.notes.append(f"no metals in gas or stars at {series.snapshots[self.final].name}: "
                              "fractions of the final metal mass n/a")

    def columns(self) -> dict[str, np.ndarray]:
        """Per-snapshot values up to and including the final snapshot."""
        s, n = self.series, self.final + 1
        metals = {"cold": s.metals_cold, "hot": s.metals_hot, "stars": s.metals_stars}
        norm = self.metals_final if self.metals_final > 0 else np.nan
        out = {"metals_final": np.full(len(s.snapshots), self.metals_final),
               **{f"metals_{k}": metals[k] for k in COMPONENTS}, "metals_total": s.metals_total,
               **{f"fmet_{k}": metals[k] / norm for k in COMPONENTS},
               "m_gas_cold": s.m_gas_cold, "m_gas_hot": s.m_gas_hot, "m_star": s.m_star,
               **{f"z_{k}_solar": s.mean_metallicity_solar(k) for k in COMPONENTS}}
        return {k: v[:n] for k, v in out.items()}

    @property
    def t_gyr(self) -> np.ndarray:
        return self.series.t_gyr[:self.final + 1]


def rows(runs: list[MetalHistory]) -> list[list]:
    out = []
    for r in runs:
        cols = r.columns()
        final = r.series.snapshots[r.final].name
        for k in range(r.final + 1):
            out.append(snapshot_columns(r.series, k) + [final] +
                       [cols[n][k] for n in CSV_COLUMNS[len(SNAPSHOT_COLUMNS) + 1:]])
    return out


def plot_figure9(runs: list[MetalHistory], out) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(9.0, 8.0), sharex=True)
    for r, ls in zip(runs, line_styles(len(runs))):
        cols = r.columns()
        for row, k in enumerate(COMPONENTS):
            (line,) = axes[row, 0].plot(r.t_gyr, cols[f"fmet_{k}"], ls=ls, lw=1.3, label=r.series.label)
            axes[row, 1].plot(r.t_gyr, cols[f"z_{k}_solar"], ls=ls, lw=1.3, color=line.get_color())
    for row, k in enumerate(COMPONENTS):
        axes[row, 0].set_ylabel(f"$M_Z$ {LABELS[k]}\n/ final $M_Z$", fontsize=9)
        axes[row, 0].set_ylim(bottom=0)
        axes[row, 1].set_ylabel(rf"$\langle Z\rangle/Z_\odot$, {LABELS[k]}" + "\n"
                                + rf"($Z_\odot = {c.SOLAR_METALLICITY:g}$)", fontsize=9)
        if any(np.any(np.isfinite(y) & (y > 0)) for y in (r.columns()[f"z_{k}_solar"] for r in runs)):
            axes[row, 1].set_yscale("log", nonpositive="mask")
    for ax in axes[-1]:
        ax.set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    axes[0, 0].legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure9", description=__doc__.split("\n\n")[0])
    add_run_arguments(ap, "fig9.png")
    ap.add_argument("--final-time", type=float, default=None, metavar="GYR",
                    help="normalise to the snapshot nearest this time (h^-1 Gyr) and stop there "
                         "(default: each run's last snapshot)")
    args = ap.parse_args(argv)
    series = read_runs_or_exit(ap, args, require={"Metallicity": "the metal fractions of Fig. 9"})
    runs = [MetalHistory(s, args.final_time) for s in series]
    out = Path(args.out)
    csv_path = out.with_suffix(".csv")
    write_csv(csv_path, CSV_COLUMNS, rows(runs))
    plot_figure9(runs, out)
    for r in runs:
        for note in r.notes:
            print(f"note: {r.series.label}: {note}")
    print(f"wrote {out}, {csv_path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
