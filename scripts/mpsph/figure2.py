"""S06 Figure 2: density-temperature of promoted particles before and after
promotion, in panels by the time of promotion.

    python -m mpsph.figure2 RUN_DIR [--out fig2.png] [--panels N] [--mu MU]

For each pair of consecutive snapshots (t_a, t_b], the particles whose
LastPromotionTime falls in it and whose PromotionCount rose by exactly one
are drawn as arrows from their state in snapshot a to their state in b.
"Before" is therefore the state up to one snapshot interval before the
promotion (the code does not store the state at the moment of promotion),
and "after" up to one interval after it: with 0.1 h^-1 Gyr between
snapshots both ends have moved on (cooling, expansion) — the panels show
where promoted gas comes from and where it is found next, not the jump
itself. The lines are the phase boundaries of the feedback scheme
(T = 2 T*, rho = 0.1 rho*; physical density in g cm^-3, T with the code's
T <-> u convention and MU).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from . import constants as c
from .analysis import temperature_from_u
from .snapshot import Snapshot, load
from .table1 import list_snapshots


@dataclass
class Promotions:
    t0_gyr: float
    t1_gyr: float
    rho_before: np.ndarray  # g cm^-3, physical
    t_before: np.ndarray    # K
    rho_after: np.ndarray
    t_after: np.ndarray


def _state(snap: Snapshot, mu: float):
    g = snap.gas
    rho = snap.physical(0, "Density")
    temp = temperature_from_u(g["InternalEnergy"], mu=mu, units=snap.units)
    return np.asarray(g["ParticleIDs"]), rho, temp, np.asarray(g["PromotionCount"]), np.asarray(g["LastPromotionTime"])


def promotions_between(a: Snapshot, b: Snapshot, mu: float = c.MU_IONISED) -> Promotions:
    """Particles promoted once in (t_a, t_b], with their states in a and b."""
    if "PromotionCount" not in b.gas:
        raise ValueError(f"{b.files[0]}: no PromotionCount field (was FeedbackOn 1?)")
    ida, rho_a, t_a, count_a, _ = _state(a, mu)
    idb, rho_b, t_b, count_b, last_b = _state(b, mu)
    sel = (last_b > a.time) & (last_b <= b.time)
    ids = idb[sel]
    order = np.argsort(ida)
    pos = np.searchsorted(ida[order], ids)
    found = (pos < len(ida)) & (ida[order][np.minimum(pos, len(ida) - 1)] == ids)
    ka = order[pos[found]]
    kb = np.flatnonzero(sel)[found]
    once = count_b[kb] == count_a[ka] + 1
    ka, kb = ka[once], kb[once]
    return Promotions(a.units.time_in_gyr(a.time), b.units.time_in_gyr(b.time), rho_a[ka], t_a[ka], rho_b[kb], t_b[kb])


def plot_figure2(panels: list[Promotions], out, mu: float = c.MU_IONISED) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(panels)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), squeeze=False, sharex=True, sharey=True)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, p in zip(axes.flat, panels):
        lr0, lt0 = np.log10(p.rho_before), np.log10(p.t_before)
        lr1, lt1 = np.log10(p.rho_after), np.log10(p.t_after)
        ax.quiver(lr0, lt0, lr1 - lr0, lt1 - lt0, angles="xy", scale_units="xy", scale=1, width=0.004,
                  headwidth=3, color="k", alpha=0.6)
        ax.axhline(np.log10(2 * c.T_STAR_K), color="tab:red", lw=1)
        ax.axvline(np.log10(0.1 * c.RHO_STAR_CGS), color="tab:red", lw=1)
        ax.set_title(f"{p.t0_gyr:.2f}-{p.t1_gyr:.2f} $h^{{-1}}$ Gyr ({len(lr0)})", fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel(r"log $\rho$ [g cm$^{-3}$]")
    for ax in axes[:, 0]:
        ax.set_ylabel("log T [K]")
    all_r = np.concatenate([np.log10(np.r_[p.rho_before, p.rho_after]) for p in panels] + [np.array([-26.0])])
    all_t = np.concatenate([np.log10(np.r_[p.t_before, p.t_after]) for p in panels] + [np.array([4.0])])
    axes[0, 0].set_xlim(all_r.min() - 0.3, all_r.max() + 0.3)
    axes[0, 0].set_ylim(all_t.min() - 0.3, all_t.max() + 0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure2", description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="run output directory (snapshots with PromotionCount, LastPromotionTime)")
    ap.add_argument("--out", default="fig2.png", help="PNG to write")
    ap.add_argument("--mu", type=float, default=c.MU_IONISED, help="mean molecular weight of the T <-> u map")
    args = ap.parse_args(argv)
    snaps = list_snapshots(args.run)
    if len(snaps) < 2:
        ap.error(f"{args.run}: needs at least two snapshots")
    loaded = [load(p) for p in snaps]
    panels = [promotions_between(a, b, args.mu) for a, b in zip(loaded, loaded[1:])]
    panels = [p for p in panels if len(p.rho_before)]
    if not panels:
        ap.error(f"{args.run}: no promotions between its snapshots")
    print("| interval (h^-1 Gyr) | promoted once | median log rho before / after | median log T before / after |")
    print("| --- | --- | --- | --- |")
    for p in panels:
        print(f"| {p.t0_gyr:.2f}-{p.t1_gyr:.2f} | {len(p.rho_before)} | "
              f"{np.median(np.log10(p.rho_before)):.2f} / {np.median(np.log10(p.rho_after)):.2f} | "
              f"{np.median(np.log10(p.t_before)):.2f} / {np.median(np.log10(p.t_after)):.2f} |")
    plot_figure2(panels, args.out, args.mu)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
