"""S06 Figure 10: star formation rate normalised to the total (virial) mass against
time, one panel per total mass, the run without feedback (solid) and the
ε_c = 0.1, 0.5, 0.9 runs (dotted, dashed, dash-dotted) in each.

    python -m mpsph.figure10 RUN_DIR [RUN_DIR ...] [--out fig10.png] [--bin GYR]
        [--label LABEL ...]

SFR: sfr.txt's ``sfr_msun_per_yr`` (physical M☉/yr, h-free) averaged in bins of
0.01 h^-1 Gyr (``--bin``; sfrlog.bin_sfr, as table1's SFR plot: mass formed in
the bin over its width), against t in h^-1 Gyr.

Normalisation: SFR / M_tot in units of h Gyr^-1, i.e. the number plotted is
SFR [M☉ yr^-1] / (M_tot / 10^9 h^-1 M☉), with M_tot the run's total mass (all
particles, first snapshot) in h^-1 M☉. With physical units SFR/M_tot =
h × (that number) Gyr^-1; the number itself does not depend on h (it is
dM*/dt / M_tot in code units over 0.978 h^-1 Gyr), and its integral over t in
h^-1 Gyr is the stellar mass formed over M_tot.

Runs are put in one panel when their total masses agree to 0.05 dex;
40000-particle (-H) runs, if given, are drawn thick. Output: the PNG and,
next to it, a CSV of the binned curves (one row per run and bin).
"""

from __future__ import annotations

import sys

import numpy as np

from . import suite
from .sfrlog import bin_sfr

DEFAULT_BIN_GYR = 0.01
PER_MASS_MSUN_H = 1e9   # SFR [Msun/yr] per 10^9 h^-1 Msun = SFR/M_tot in h Gyr^-1
COLUMNS = ("panel_log10_mtot", "label", "run", "eps_c", "high_res", "log10_mtot_msun_h", "t_gyr",
           "sfr_msun_per_yr", "sfr_over_mtot_h_per_gyr")


def normalised_curve(r: suite.SuiteRun, bin_gyr: float = DEFAULT_BIN_GYR):
    """(bin centres [h^-1 Gyr], mean SFR [Msun/yr], SFR/M_tot [h Gyr^-1]) of one run."""
    t_gyr, sfr = r.result.sfr_curve
    t_mid, rate = bin_sfr(t_gyr, sfr, bin_gyr)
    return t_mid, rate, rate * PER_MASS_MSUN_H / r.m_tot_msun_h


def rows(runs: list[suite.SuiteRun], bin_gyr: float) -> list[dict]:
    out = []
    for mass, group in suite.by_mass(runs).items():
        for r in group:
            for t, s, n in zip(*normalised_curve(r, bin_gyr)):
                out.append({"panel_log10_mtot": mass, "label": r.label, "run": r.name, "eps_c": r.eps_c,
                            "high_res": r.high_res, "log10_mtot_msun_h": r.log10_mtot, "t_gyr": float(t),
                            "sfr_msun_per_yr": float(s), "sfr_over_mtot_h_per_gyr": float(n)})
    return out


def plot(runs: list[suite.SuiteRun], out, bin_gyr: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = suite.by_mass(runs)
    ncol = 2 if len(groups) > 1 else 1
    nrow = -(-len(groups) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.0 * ncol, 2.8 * nrow), sharex=True, squeeze=False)
    for ax, (mass, group) in zip(axes.flat, groups.items()):
        for r in group:
            t, _, n = normalised_curve(r, bin_gyr)
            ax.plot(t, n, ls=suite.line_style(r.eps_c), color="k", lw=2.2 if r.high_res else 1.0,
                    drawstyle="steps-mid", label=r.label)
        ax.set_title(suite.mass_label(mass), fontsize=9)
        ax.set_ylim(bottom=0)
        ax.legend(frameon=False, fontsize=7)
    for ax in axes.flat[len(groups):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"SFR / $M_{\rm tot}$ [$h$ Gyr$^{-1}$]" "\n" r"(M$_\odot$ yr$^{-1}$ per $10^9 h^{-1}$ M$_\odot$)",
                      fontsize=8)
    fig.suptitle(f"SFR in bins of {bin_gyr:g} " r"$h^{-1}$ Gyr, normalised to the total mass", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = suite.parser("figure10", __doc__, "fig10.png", None)
    ap.add_argument("--bin", type=float, default=DEFAULT_BIN_GYR, metavar="GYR",
                    help="SFR bin width in h^-1 Gyr (default 0.01)")
    args = ap.parse_args(argv)
    # the total mass from the first snapshot (it does not change); the SFR from sfr.txt
    runs = suite.measure_all(args.runs, 0.0, args.label, need_sfr=True)
    suite.write_csv(suite.csv_path(args.out), COLUMNS, rows(runs, args.bin))
    plot(runs, args.out, args.bin)
    print(f"wrote {args.out}, {suite.csv_path(args.out)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
