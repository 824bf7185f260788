"""S06 Figure 12: the fraction of metals in unbound gas (thin lines) and in stars
(thick lines) against total mass at 0.85 h^-1 Gyr, one line style per ε_c, the
40000-particle (-H) runs as squared asterisks.

    python -m mpsph.figure12 RUN_DIR [RUN_DIR ...] [--time GYR] [--out fig12.png]
        [--label LABEL ...]

Definitions (mpsph.table1.Fractions): metal mass = Z m; f_met^unbound gas =
metals in unbound gas (½|v − v_cm|² + Φ > 0, centre-of-mass frame of all
particles) over the metals in gas + stars; f_met^stars = metals in stars over
the same total (Table 1's column). x: log10 of the run's total mass (all
particles) in h^-1 M☉. D runs, if given, are drawn as the solid lines.
Output: the PNG and, next to it, a CSV with one row per run.
"""

from __future__ import annotations


from . import suite

DEFAULT_TIME_GYR = 0.85
COLUMNS = ("label", "run", "snapshot", "t_gyr", "eps_c", "high_res", "n_gas_initial", "log10_mtot_msun_h",
           "m_metals", "m_metals_unbound_gas", "m_metals_stars", "fmet_unbound_gas", "fmet_stars")


def unbound(r: suite.SuiteRun) -> float | None:
    return r.result.fractions.fmet_unbound_gas


def stars(r: suite.SuiteRun) -> float | None:
    return r.result.fractions.fmet_stars


def row(r: suite.SuiteRun) -> dict:
    res, fr = r.result, r.result.fractions
    return {"label": r.label, "run": r.name, "snapshot": res.snapshot.name, "t_gyr": res.t_gyr, "eps_c": r.eps_c,
            "high_res": r.high_res, "n_gas_initial": res.n_gas_initial, "log10_mtot_msun_h": r.log10_mtot,
            "m_metals": None if fr.metals is None else fr.metals.total,
            "m_metals_unbound_gas": fr.metals_unbound_gas,
            "m_metals_stars": None if fr.metals is None else fr.metals.stars,
            "fmet_unbound_gas": unbound(r), "fmet_stars": stars(r)}


def plot(runs: list[suite.SuiteRun], out, t_gyr: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    suite.plot_against_mass(ax, runs, unbound, lw=0.9, tag=", unbound gas")
    suite.plot_against_mass(ax, runs, stars, lw=2.4, tag=", stars")
    ax.set_xlabel(r"$\log_{10} M_{\rm tot}$ [$h^{-1}$ M$_\odot$]")
    ax.set_ylabel("fraction of metals")
    ax.set_ylim(0, 1)
    ax.set_title(rf"metals in unbound gas (thin) and stars (thick), $t$ = {t_gyr:g} $h^{{-1}}$ Gyr", fontsize=9)
    ax.legend(frameon=False, fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    return suite.against_mass_main("figure12", __doc__, "fig12.png", DEFAULT_TIME_GYR, COLUMNS, row, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
