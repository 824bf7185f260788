"""S06 Figure 11: the unbound baryon fraction against total mass at 0.85 h^-1 Gyr,
one line per ε_c, the 40000-particle (-H) runs as squared asterisks.

    python -m mpsph.figure11 RUN_DIR [RUN_DIR ...] [--time GYR] [--out fig11.png]
        [--label LABEL ...]

Plotted: M_unbound / M_bar with Table 1's definitions (mpsph.table1:
unbound = ½|v − v_cm|² + Φ > 0 in the centre-of-mass frame of all particles,
gas and stars counted; M_bar = gas + stars formed). S06 call it "unbound gas"
in the caption but, in the text, "the fraction of baryons that are swept away"
and give "the unbound gas fraction" of Table 1 as this same quantity
(§3.1: "As reference values we give in Table 1 the unbound gas fraction"),
whose column is M_unbound/M_bar of baryons. So Fig. 11 is read as Table 1's
quantity at 0.85 instead of 1.0 h^-1 Gyr. The CSV also gives the unbound
gas alone over M_bar and over the gas mass (the literal caption); stars are
rarely unbound, so the curves differ little.

x: log10 of the run's total mass (all particles) in h^-1 M☉. The caption
says "total baryonic mass", the text "virial mass", Fig. 12 "total mass";
S06's Table 1 mass column is the total (virial) mass, which is used here;
log10 M_bar is in the CSV.

S06's Table 1 is at 1.0 h^-1 Gyr, not 0.85: it is not drawn here (use
``python -m mpsph.table1`` for that comparison). D runs, if given, are drawn
as the solid "no feedback" line. Output: the PNG and, next to it, a CSV with
one row per run.
"""

from __future__ import annotations

import math

from . import constants as c
from . import suite

DEFAULT_TIME_GYR = 0.85
COLUMNS = ("label", "run", "snapshot", "t_gyr", "eps_c", "high_res", "n_gas_initial", "log10_mtot_msun_h",
           "log10_mbar_msun_h", "m_total", "m_bar", "m_gas", "m_unbound", "m_unbound_gas",
           "munbound_over_mbar", "munbound_gas_over_mbar", "munbound_gas_over_mgas")


def plotted(r: suite.SuiteRun) -> float | None:
    """The quantity on the y axis: unbound baryons over baryons (see the module docstring)."""
    return r.result.fractions.munbound_over_mbar


def row(r: suite.SuiteRun) -> dict:
    res, fr = r.result, r.result.fractions
    ratio = lambda a, b: None if a is None or not b else a / b  # noqa: E731
    return {"label": r.label, "run": r.name, "snapshot": res.snapshot.name, "t_gyr": res.t_gyr, "eps_c": r.eps_c,
            "high_res": r.high_res, "n_gas_initial": res.n_gas_initial, "log10_mtot_msun_h": r.log10_mtot,
            "log10_mbar_msun_h": math.log10(fr.m_bar * res.units.mass_g / c.SOLAR_MASS_G),
            "m_total": fr.m_total, "m_bar": fr.m_bar, "m_gas": fr.m_gas, "m_unbound": fr.m_unbound,
            "m_unbound_gas": fr.m_unbound_gas, "munbound_over_mbar": plotted(r),
            "munbound_gas_over_mbar": ratio(fr.m_unbound_gas, fr.m_bar),
            "munbound_gas_over_mgas": ratio(fr.m_unbound_gas, fr.m_gas)}


def plot(runs: list[suite.SuiteRun], out, t_gyr: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    suite.plot_against_mass(ax, runs, plotted)
    ax.set_xlabel(r"$\log_{10} M_{\rm tot}$ [$h^{-1}$ M$_\odot$]")
    ax.set_ylabel(r"$M_{\rm unbound} / M_{\rm bar}$")
    ax.set_ylim(0, 1)
    ax.set_title(rf"unbound baryons, $t$ = {t_gyr:g} $h^{{-1}}$ Gyr", fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    return suite.against_mass_main("figure11", __doc__, "fig11.png", DEFAULT_TIME_GYR, COLUMNS, row, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
