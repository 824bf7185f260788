"""S06 Figure 4: face-on maps of the hot gas, the cold gas and the stars at
1.2 h^-1 Gyr, one row per run (S06: D12 above F12-0.5), and how far each
component reaches.

    python -m mpsph.figure4 RUN_DIR [RUN_DIR ...] [--time GYR] [--out fig4.png]
        [--extent KPC] [--star-extent KPC] [--pixels N] [--label LABEL ...]

Snapshot: the one nearest to --time (default 1.2 h^-1 Gyr). Hot = A >= A_crit,
cold = A < A_crit with Table 1's A_crit (mpsph.table1: T = 2T*, ρ = 0.1ρ*,
the run's HubbleParam; A from u and ρ). Frame: Figure 1's disc frame
(figure1.disc_coordinates): centre = shrinking-sphere centre of the baryons
(gas + stars), z along the angular momentum of the cold gas and stars inside
20 h^-1 kpc; face-on = projected along that z, all particles in the column
(no |z| cut). Maps span ±300 h^-1 kpc (--extent; the text quotes hot gas out
to ~300 h^-1 kpc with feedback, ~100 without), the stars the same unless
--star-extent; Σ = mass per pixel area in h M☉ pc^-2 (h^-1 M☉ per (h^-1 pc)^2;
physical M☉ pc^-2 = h × that), shown as log10.

CSV (next to the PNG), one row per run and component:
- m_map: mass inside the map (|x|, |y| <= extent), code units and h^-1 M☉;
- r50_map, r90_map: projected radius R in the disc plane enclosing 50 % and
  90 % of the mass inside the map;
- r50_all, r90_all: 3-D radius about the centre enclosing 50 % and 90 % of
  all of the component's mass (also what leaves the map);
- sigma_max: the largest pixel value (h M☉ pc^-2).
An enclosing radius is that of the first particle, outwards, at which the
enclosed mass reaches the fraction (no interpolation); radii in h^-1 kpc.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from . import constants as c
from . import suite
from .analysis import entropy_from_u, hot_cold_split
from .figure1 import DISC_RADIUS_KPC, disc_coordinates, kpc_to_code
from .snapshot import Snapshot, load

DEFAULT_TIME_GYR = 1.2
DEFAULT_EXTENT_KPC = 300.0
DEFAULT_PIXELS = 150
COMPONENTS = ("hot gas", "cold gas", "stars")
COLUMNS = ("label", "run", "snapshot", "t_gyr", "component", "extent_kpc_h", "pixels", "m_map_code",
           "m_map_msun_h", "m_total_code", "r50_map_kpc_h", "r90_map_kpc_h", "r50_all_kpc_h", "r90_all_kpc_h",
           "sigma_max_h_msun_pc2")


@dataclass
class Component:
    """One component in the disc frame: positions (h^-1 kpc) and masses (code units)."""

    name: str
    pos: np.ndarray
    mass: np.ndarray


@dataclass
class DiscFrame:
    """The gas and stars of a run's measured snapshot in the disc frame: positions in h^-1 kpc
    from the centre, velocities (code units) relative to the baryons inside DISC_RADIUS_KPC,
    gas first."""

    snap: Snapshot
    hot: np.ndarray     # gas with A >= A_crit (Table 1's split)
    pos: np.ndarray
    vel: np.ndarray
    mass: np.ndarray
    n_gas: int


def disc_frame_of(run: suite.SuiteRun) -> DiscFrame:
    """Figure 1's disc frame of the run's measured snapshot (z along the cold gas + stars' angular momentum)."""
    res = run.result
    snap = load(res.snapshot)
    gas, stars = snap.gas, snap.stars
    gamma = float(snap.config.get("GAMMA", c.GAMMA))
    n_gas = len(gas.get("Masses", []))
    n_star = len(stars.get("Masses", []))
    if n_gas:
        hot, _ = hot_cold_split(entropy_from_u(gas["InternalEnergy"].astype(np.float64),
                                               gas["Density"].astype(np.float64), gamma), res.fractions.a_crit)
    else:
        hot = np.zeros(0, bool)
    parts = [d for d, n in ((gas, n_gas), (stars, n_star)) if n]
    to_kpc = 1.0 / kpc_to_code(snap, 1.0)
    pos = np.concatenate([d["Coordinates"] for d in parts]).astype(np.float64) * to_kpc
    vel = np.concatenate([d["Velocities"] for d in parts]).astype(np.float64)
    mass = np.concatenate([d["Masses"] for d in parts]).astype(np.float64)
    cold_baryons = np.concatenate([~hot, np.ones(n_star, bool)])
    x, v = disc_coordinates(pos, vel, mass, cold_baryons, DISC_RADIUS_KPC)
    return DiscFrame(snap, hot, x, v, mass, n_gas)


def disc_components(run: suite.SuiteRun) -> list[Component]:
    """Hot gas, cold gas and stars of the run's measured snapshot in the disc frame."""
    f = disc_frame_of(run)
    n, hot = f.n_gas, f.hot
    xg, mg, xs, ms = f.pos[:n], f.mass[:n], f.pos[n:], f.mass[n:]
    return [Component("hot gas", xg[hot], mg[hot]), Component("cold gas", xg[~hot], mg[~hot]),
            Component("stars", xs, ms)]


def enclosing_radius(r, m, fraction: float) -> float | None:
    """Smallest particle radius at which the mass inside (inclusive) reaches fraction × total."""
    r = np.asarray(r, np.float64)
    m = np.asarray(m, np.float64)
    if not len(r) or m.sum() <= 0:
        return None
    order = np.argsort(r, kind="stable")
    cum = np.cumsum(m[order])
    return float(r[order][min(np.searchsorted(cum, fraction * cum[-1], side="left"), len(r) - 1)])


def surface_density(comp: Component, extent: float, pixels: int, units) -> tuple[np.ndarray, np.ndarray]:
    """(Σ map [h Msun/pc^2], indexed [y, x]; mask of the particles inside the map)."""
    inside = (np.abs(comp.pos[:, 0]) <= extent) & (np.abs(comp.pos[:, 1]) <= extent)
    hist, _, _ = np.histogram2d(comp.pos[inside, 1], comp.pos[inside, 0], bins=pixels,
                                range=[[-extent, extent], [-extent, extent]], weights=comp.mass[inside])
    pixel_pc2 = (2.0 * extent / pixels * 1e3) ** 2      # (h^-1 pc)^2
    return hist * (units.mass_g / c.SOLAR_MASS_G) / pixel_pc2, inside


@dataclass
class RunMaps:
    run: suite.SuiteRun
    maps: dict[str, np.ndarray]
    extents: dict[str, float]
    rows: list[dict]


def run_maps(run: suite.SuiteRun, extent: float, star_extent: float, pixels: int) -> RunMaps:
    res = run.result
    msun = res.units.mass_g / c.SOLAR_MASS_G
    maps, extents, rows = {}, {}, []
    for comp in disc_components(run):
        ext = star_extent if comp.name == "stars" else extent
        sigma, inside = surface_density(comp, ext, pixels, res.units)
        r_proj = np.hypot(comp.pos[:, 0], comp.pos[:, 1])
        r_3d = np.linalg.norm(comp.pos, axis=1)
        m_map = float(comp.mass[inside].sum())
        maps[comp.name], extents[comp.name] = sigma, ext
        rows.append({"label": run.label, "run": run.name, "snapshot": res.snapshot.name, "t_gyr": res.t_gyr,
                     "component": comp.name, "extent_kpc_h": ext, "pixels": pixels, "m_map_code": m_map,
                     "m_map_msun_h": m_map * msun, "m_total_code": float(comp.mass.sum()),
                     "r50_map_kpc_h": enclosing_radius(r_proj[inside], comp.mass[inside], 0.5),
                     "r90_map_kpc_h": enclosing_radius(r_proj[inside], comp.mass[inside], 0.9),
                     "r50_all_kpc_h": enclosing_radius(r_3d, comp.mass, 0.5),
                     "r90_all_kpc_h": enclosing_radius(r_3d, comp.mass, 0.9),
                     "sigma_max_h_msun_pc2": float(sigma.max()) if sigma.size else 0.0})
    return RunMaps(run, maps, extents, rows)


def plot(all_maps: list[RunMaps], out) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(all_maps), 3, figsize=(11, 3.5 * len(all_maps)), squeeze=False)
    for k, name in enumerate(COMPONENTS):
        values = np.concatenate([m.maps[name][m.maps[name] > 0] for m in all_maps])
        hi = np.log10(values.max()) if values.size else 0.0
        lo = max(np.log10(values.min()), hi - 5.0) if values.size else -1.0
        for row, m in zip(axes, all_maps):
            ax, ext = row[k], m.extents[name]
            with np.errstate(divide="ignore"):
                img = np.where(m.maps[name] > 0, np.log10(m.maps[name]), np.nan)
            im = ax.imshow(img, origin="lower", extent=(-ext, ext, -ext, ext), vmin=lo, vmax=hi, cmap="magma")
            ax.set_facecolor("black")
            ax.set_title(f"{m.run.label}: {name}", fontsize=9)
            ax.set_xlabel(r"$x$ [$h^{-1}$ kpc]", fontsize=8)
            ax.set_ylabel(r"$y$ [$h^{-1}$ kpc]", fontsize=8)
            fig.colorbar(im, ax=ax, shrink=0.8).set_label(r"$\log_{10}\Sigma$ [$h$ M$_\odot$ pc$^{-2}$]", fontsize=7)
    t = all_maps[0].run.result.t_gyr
    fig.suptitle(rf"face-on, $t$ = {t:.3g} $h^{{-1}}$ Gyr (hot: $A \geq A_{{\rm crit}}$, cold: $A < A_{{\rm crit}}$)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = suite.parser("figure4", __doc__, "fig4.png", DEFAULT_TIME_GYR)
    ap.add_argument("--extent", type=float, default=DEFAULT_EXTENT_KPC, metavar="KPC",
                    help="half-width of the gas maps in h^-1 kpc (default 300)")
    ap.add_argument("--star-extent", type=float, default=None, metavar="KPC",
                    help="half-width of the star maps in h^-1 kpc (default: --extent)")
    ap.add_argument("--pixels", type=int, default=DEFAULT_PIXELS, metavar="N", help="pixels per side (default 150)")
    args = ap.parse_args(argv)
    if args.extent <= 0 or (args.star_extent is not None and args.star_extent <= 0) or args.pixels < 1:
        ap.error("--extent, --star-extent and --pixels must be positive")
    runs = suite.measure_all(args.runs, args.time, args.label)
    for note in suite.time_notes(runs, only="nearest snapshot"):
        print(note, file=sys.stderr)
    star_extent = args.extent if args.star_extent is None else args.star_extent
    all_maps = [run_maps(r, args.extent, star_extent, args.pixels) for r in runs]
    suite.write_csv(suite.csv_path(args.out), COLUMNS, [row for m in all_maps for row in m.rows])
    plot(all_maps, args.out)
    print(f"wrote {args.out}, {suite.csv_path(args.out)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
