"""S06 Figure 8: mass fraction of promoted gas against its z-velocity, for the
F12 runs at 0.8 h^-1 Gyr.

    python -m mpsph.figure8 RUN_DIR [RUN_DIR ...] [--time GYR] [--out fig8.png]
        [--label LABEL ...] [--bin KMS]

Definitions (S06 §3.3): promoted gas = gas particles promoted at least once
(snapshot field PromotionCount > 0); v_z is the velocity along the disc axis
in the frame of Figure 1 (baryons' shrinking-sphere centre, z along the cold
baryons' angular momentum inside 20 h^-1 kpc), signed positive for gas moving
away from the disc plane (sign(z) v_z). Each curve is the promoted mass per
velocity bin over the run's total promoted mass. For comparison the table
also gives, for all gas, the fraction with |v_z| < 100 km/s (S06 quote 89 %
for D12) and the largest |v_z|.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import constants as c
from .analysis import a_crit, hot_cold_split
from .figure1 import DISC_RADIUS_KPC, kpc_to_code, disc_coordinates
from .snapshot import Snapshot, load
from .table1 import list_snapshots, nearest_snapshot

DEFAULT_TIME_GYR = 0.8
DEFAULT_BIN_KMS = 100.0


@dataclass
class Outflow:
    label: str
    time_gyr: float
    v_out: np.ndarray         # promoted gas: sign(z) v_z, km/s
    mass: np.ndarray          # promoted gas masses
    v_all: np.ndarray         # all gas
    mass_all: np.ndarray

    @property
    def promoted_fraction_of_gas(self) -> float:
        return float(self.mass.sum() / self.mass_all.sum()) if self.mass_all.sum() > 0 else 0.0

    def fraction(self, sel) -> float:
        return float(self.mass[sel].sum() / self.mass.sum()) if self.mass.sum() > 0 else float("nan")


def outflow_velocities(snap: Snapshot, label: str = "", mu: float = c.MU_IONISED) -> Outflow:
    """sign(z) v_z of every gas particle in the disc frame, and which were promoted."""
    g, s = snap.gas, snap.stars
    if "PromotionCount" not in g:
        raise ValueError(f"{label or snap.files[0]}: no PromotionCount field (was FeedbackOn 1?)")
    to_kpc = 1.0 / kpc_to_code(snap, 1.0)
    _, cold = hot_cold_split(g["Entropy"], a_crit(mu=mu, units=snap.units, h=snap.hubble))
    has_stars = bool(s) and len(s.get("Coordinates", [])) > 0
    pos = np.concatenate([g["Coordinates"], s["Coordinates"]]) if has_stars else g["Coordinates"]
    vel = np.concatenate([g["Velocities"], s["Velocities"]]) if has_stars else g["Velocities"]
    mass = np.concatenate([g["Masses"], s["Masses"]]) if has_stars else g["Masses"]
    cold_all = np.concatenate([cold, np.ones(len(pos) - len(cold), bool)])
    x, v = disc_coordinates(pos * to_kpc, vel, mass, cold_all, DISC_RADIUS_KPC)
    n = len(g["Masses"])
    v_kms = v[:n, 2] * snap.units.velocity_cm_s / 1e5
    v_out = np.sign(x[:n, 2]) * v_kms
    promoted = np.asarray(g["PromotionCount"]) > 0
    m = np.asarray(g["Masses"], float)
    return Outflow(label, snap.units.time_in_gyr(snap.time), v_out[promoted], m[promoted], v_out, m)


def histogram(o: Outflow, bin_kms: float = DEFAULT_BIN_KMS) -> tuple[np.ndarray, np.ndarray]:
    """(bin edges, promoted mass fraction per bin), bins of bin_kms covering every particle."""
    lo = bin_kms * np.floor(min(o.v_out.min(initial=0.0), -bin_kms) / bin_kms)
    hi = bin_kms * np.ceil(max(o.v_out.max(initial=0.0), bin_kms) / bin_kms)
    edges = np.arange(lo, hi + 0.5 * bin_kms, bin_kms)
    h, _ = np.histogram(o.v_out, edges, weights=o.mass)
    return edges, h / o.mass.sum() if o.mass.sum() > 0 else h


def table(outflows: list[Outflow]) -> str:
    rows = ["| run | t (h^-1 Gyr) | promoted particles | promoted / gas mass | v_z > 500 km/s | v_z < 0 "
            "| max v_z (km/s) | all gas: abs(v_z) < 100 km/s | all gas: max abs(v_z) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for o in outflows:
        slow = o.mass_all[np.abs(o.v_all) < 100].sum() / o.mass_all.sum()
        vmax = f"{o.v_out.max():.0f}" if len(o.v_out) else "-"
        rows.append(f"| {o.label} | {o.time_gyr:.3f} | {len(o.v_out)} | {o.promoted_fraction_of_gas:.3f} | "
                    f"{o.fraction(o.v_out > 500):.2f} | {o.fraction(o.v_out < 0):.2f} | {vmax} | {slow:.2f} | "
                    f"{np.abs(o.v_all).max():.0f} |")
    return "\n".join(rows)


def plot_figure8(outflows: list[Outflow], out, bin_kms: float = DEFAULT_BIN_KMS) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    styles = [":", "--", "-.", "-"]
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for k, o in enumerate(outflows):
        if not len(o.v_out):
            continue
        edges, f = histogram(o, bin_kms)
        ax.step(edges[:-1], f, where="post", ls=styles[k % len(styles)], color="k",
                label=f"{o.label} ({len(o.v_out)} particles)")
    ax.set_xlabel(r"$v_z$ [km s$^{-1}$] (> 0: away from the disc)")
    ax.set_ylabel("fraction of promoted gas mass")
    ax.axvline(0, color="0.7", lw=0.8)
    ax.set_title(f"promoted gas, t = {outflows[0].time_gyr:.2f} $h^{{-1}}$ Gyr")
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure8", description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="run output directories (snapshots with PromotionCount)")
    ap.add_argument("--time", type=float, default=DEFAULT_TIME_GYR, help="h^-1 Gyr (default 0.8)")
    ap.add_argument("--out", default="fig8.png", help="PNG to write")
    ap.add_argument("--label", nargs="*", default=[], help="one per run (default: the directory names)")
    ap.add_argument("--bin", type=float, default=DEFAULT_BIN_KMS, help="velocity bin, km/s")
    args = ap.parse_args(argv)
    if args.label and len(args.label) != len(args.runs):
        ap.error("--label needs one label per run")
    outflows = []
    for k, run in enumerate(args.runs):
        snaps = list_snapshots(run)
        if not snaps:
            ap.error(f"{run}: no snapshots")
        path, _, t_gyr = nearest_snapshot(snaps, args.time)
        if abs(t_gyr - args.time) > 0.025:
            print(f"note: {run}: nearest snapshot {path.name} is at {t_gyr:.3f} h^-1 Gyr")
        label = args.label[k] if args.label else Path(run).name
        outflows.append(outflow_velocities(load(path), label))
    print(table(outflows))
    plot_figure8(outflows, args.out, args.bin)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
