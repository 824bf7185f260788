"""S06 Figure 5: star formation rates of the 9000-particle runs against their
40000-particle (-H) counterparts, and per pair the mean SFR and stellar mass
formed by 1.0 h^-1 Gyr.

    python -m mpsph.figure5 RUN_DIR [RUN_DIR ...] [--out fig5.png] [--time GYR]
        [--bin GYR] [--label LABEL ...]

Runs are paired by name: X-H with X (F12-0.5-H with F12-0.5, ...); every run
given must have its partner (else SystemExit naming it). One panel per pair,
pairs by decreasing total mass; thin = 9000, thick = 40000 particles, SFR from
sfr.txt (physical M☉/yr) averaged in bins of 0.01 h^-1 Gyr (``--bin``).

CSV (next to the PNG), one row per pair, up to t_end = 1.0 h^-1 Gyr (``--time``):
- mean SFR over 0 ≤ t ≤ t_end: ∫ SFR dt (trapezoid over sfr.txt's rows,
  nothing before the first) over t_end, in physical M☉/yr;
- stellar mass formed by t_end: sfr.txt's ``stellar_mass_formed`` at t_end in
  physical M☉ (code mass × U_M/h), or ∫ SFR dt where the column is absent
  (``mstar_source`` says which);
- the ratios 40000 / 9000 of both; ``covered`` is 0 when a log ends before t_end.
"""

from __future__ import annotations

import sys

from . import constants as c
from . import suite
from .sfrlog import bin_sfr, read_sfr, summarise

DEFAULT_TIME_GYR = 1.0
DEFAULT_BIN_GYR = 0.01
COLUMNS = ("pair", "label_9000", "label_40000", "log10_mtot_msun_h", "t_end_gyr",
           "mean_sfr_9000_msun_per_yr", "mean_sfr_40000_msun_per_yr", "mean_sfr_ratio",
           "mstar_formed_9000_msun", "mstar_formed_40000_msun", "mstar_formed_ratio",
           "mstar_source_9000", "mstar_source_40000", "covered_9000", "covered_40000")


def pairs(runs: list[suite.SuiteRun]) -> list[tuple[suite.SuiteRun, suite.SuiteRun]]:
    """(9000-particle run, its -H twin) by name, by decreasing mass; SystemExit for a run without its twin."""
    low = {r.label: r for r in runs if not r.high_res}
    high = {r.base_label: r for r in runs if r.high_res}
    if len(low) + len(high) != len(runs):
        raise SystemExit("error: the same run name is given twice")
    for r in runs:
        has_twin = r.base_label in low if r.high_res else r.label in high
        if not has_twin:
            partner = r.base_label if r.high_res else f"{r.label}{suite.HIGH_RES_SUFFIX}"
            raise SystemExit(f"error: {r.result.run_dir}: no run named {partner} among the runs given "
                             f"(Fig. 5 pairs X with X{suite.HIGH_RES_SUFFIX})")
    return sorted(((low[k], high[k]) for k in low), key=lambda p: -p[0].log10_mtot)


def formed_by(r: suite.SuiteRun, t_end_gyr: float) -> dict:
    """Mean SFR over [0, t_end] (Msun/yr) and stellar mass formed by t_end (Msun) from sfr.txt."""
    res = r.result
    t_code = t_end_gyr / res.units.time_in_gyr(1.0)
    s = summarise(read_sfr(res.run_dir / "sfr.txt"), t_code, hubble=res.hubble, units=res.units)
    years = t_code * res.units.time_s / res.hubble / c.SECONDS_PER_YEAR  # the year the SFR column uses
    return {"mean_sfr": s.integral_msun / years,
            "mstar": s.formed_msun if s.formed_msun is not None else s.integral_msun,
            "source": "stellar_mass_formed" if s.formed_msun is not None else "integral",
            "covered": s.covered}


def rows(runs: list[suite.SuiteRun], t_end_gyr: float) -> list[dict]:
    out = []
    for lo, hi in pairs(runs):
        a, b = formed_by(lo, t_end_gyr), formed_by(hi, t_end_gyr)
        ratio = lambda x, y: y / x if x else None  # noqa: E731
        out.append({"pair": lo.label, "label_9000": lo.label, "label_40000": hi.label,
                    "log10_mtot_msun_h": lo.log10_mtot, "t_end_gyr": t_end_gyr,
                    "mean_sfr_9000_msun_per_yr": a["mean_sfr"], "mean_sfr_40000_msun_per_yr": b["mean_sfr"],
                    "mean_sfr_ratio": ratio(a["mean_sfr"], b["mean_sfr"]),
                    "mstar_formed_9000_msun": a["mstar"], "mstar_formed_40000_msun": b["mstar"],
                    "mstar_formed_ratio": ratio(a["mstar"], b["mstar"]),
                    "mstar_source_9000": a["source"], "mstar_source_40000": b["source"],
                    "covered_9000": a["covered"], "covered_40000": b["covered"]})
    return out


def plot(runs: list[suite.SuiteRun], out, t_end_gyr: float, bin_gyr: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ps = pairs(runs)
    fig, axes = plt.subplots(len(ps), 1, figsize=(6, 2.6 * len(ps)), sharex=True, squeeze=False)
    for ax, (lo, hi) in zip(axes[:, 0], ps):
        for r, lw, n in ((lo, 0.9, "9000"), (hi, 2.2, "40000")):
            t, s = bin_sfr(*r.result.sfr_curve, bin_gyr)
            ax.plot(t, s, color="k", lw=lw, drawstyle="steps-mid", label=f"{r.label} ({n})")
        ax.axvline(t_end_gyr, color="0.6", ls=":", lw=1)
        ax.set_ylabel(r"SFR [M$_\odot$ yr$^{-1}$]")
        ax.set_ylim(bottom=0)
        ax.legend(frameon=False, fontsize=8)
    axes[-1, 0].set_xlabel(r"$t$ [$h^{-1}$ Gyr]")
    fig.suptitle(f"SFR in bins of {bin_gyr:g} " r"$h^{-1}$ Gyr: 9000 (thin) vs 40000 (thick) particles", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = suite.parser("figure5", __doc__, "fig5.png", DEFAULT_TIME_GYR)
    ap.add_argument("--bin", type=float, default=DEFAULT_BIN_GYR, metavar="GYR",
                    help="SFR bin width in h^-1 Gyr (default 0.01)")
    args = ap.parse_args(argv)
    runs = suite.measure_all(args.runs, args.time, args.label, need_sfr=True)
    table = rows(runs, args.time)
    for row in table:
        for n in ("9000", "40000"):
            if not row[f"covered_{n}"]:
                print(f"note: {row[f'label_{n}']}: sfr.txt ends before {args.time:g} h^-1 Gyr", file=sys.stderr)
    suite.write_csv(suite.csv_path(args.out), COLUMNS, table)
    plot(runs, args.out, args.time, args.bin)
    print(f"wrote {args.out}, {suite.csv_path(args.out)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
