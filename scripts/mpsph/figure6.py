"""S06 Figure 6: cold gas, hot gas and unbound gas mass over the total baryonic
mass against time, one curve per run (D12, F12-0.1, F12-0.5, F12-0.9).

    python -m mpsph.figure6 RUN_DIR [RUN_DIR ...] [--out fig6.png] [--label LABEL ...]

Every snapshot of each run is measured with table1.snapshot_fractions
(mpsph.timeseries): cold gas A < A_crit, hot gas A >= A_crit (upper and middle
panels), unbound gas = gas with ½|v - v_cm|² + Φ > 0 in the centre-of-mass frame
(lower panel; gas only, as S06 §3.1 — the CSV also gives Table 1's unbound
gas + stars), each over M_bar = gas + stars formed, at that snapshot; t in
h^-1 Gyr. Writes the PNG and, next to it with the same stem, a CSV with one row
per run per snapshot. Runs whose snapshots lack Potential are refused.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .timeseries import (SNAPSHOT_COLUMNS, RunSeries, add_run_arguments, line_styles, read_runs_or_exit,
                         snapshot_columns, write_csv)

CSV_COLUMNS = SNAPSHOT_COLUMNS + (
    "m_bar", "m_gas_cold", "m_gas_hot", "m_unbound_gas", "m_unbound",
    "cold_over_mbar", "hot_over_mbar", "unbound_gas_over_mbar", "unbound_over_mbar")

PANELS = (("cold_over_mbar", r"$M_{\rm cold}/M_{\rm bar}$ ($A < A_{\rm crit}$)"),
          ("hot_over_mbar", r"$M_{\rm hot}/M_{\rm bar}$ ($A \geq A_{\rm crit}$)"),
          ("unbound_gas_over_mbar", r"$M_{\rm unbound\ gas}/M_{\rm bar}$"))


def curves(s: RunSeries) -> dict[str, object]:
    """The per-snapshot columns of one run (numpy arrays)."""
    m_bar = s.m_bar
    return {"m_bar": m_bar, "m_gas_cold": s.m_gas_cold, "m_gas_hot": s.m_gas_hot,
            "m_unbound_gas": s.m_unbound_gas, "m_unbound": s.m_unbound,
            "cold_over_mbar": s.m_gas_cold / m_bar, "hot_over_mbar": s.m_gas_hot / m_bar,
            "unbound_gas_over_mbar": s.m_unbound_gas / m_bar, "unbound_over_mbar": s.m_unbound / m_bar}


def rows(series: list[RunSeries]) -> list[list]:
    out = []
    for s in series:
        cols = curves(s)
        for k in range(len(s.snapshots)):
            out.append(snapshot_columns(s, k) + [cols[name][k] for name in CSV_COLUMNS[len(SNAPSHOT_COLUMNS):]])
    return out


def plot_figure6(series: list[RunSeries], out) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(5.5, 8.0), sharex=True)
    for s, ls in zip(series, line_styles(len(series))):
        cols = curves(s)
        for ax, (name, _) in zip(axes, PANELS):
            ax.plot(s.t_gyr, cols[name], ls=ls, lw=1.3, label=s.label)
    for ax, (_, ylabel) in zip(axes, PANELS):
        ax.set_ylabel(ylabel)
        ax.set_ylim(bottom=0)
    axes[0].legend(frameon=False, fontsize=8)
    axes[-1].set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure6", description=__doc__.split("\n\n")[0])
    add_run_arguments(ap, "fig6.png")
    args = ap.parse_args(argv)
    series = read_runs_or_exit(ap, args, require={"Potential": "the unbound gas of Fig. 6"})
    out = Path(args.out)
    csv_path = out.with_suffix(".csv")
    write_csv(csv_path, CSV_COLUMNS, rows(series))
    plot_figure6(series, out)
    for s in series:
        for note in s.notes:
            print(f"note: {s.label}: {note}")
    print(f"wrote {out}, {csv_path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
