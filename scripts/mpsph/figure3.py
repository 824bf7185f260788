"""S06 Figure 3: edge-on velocity field of recently promoted gas (arrows) over the
projected metallicity of all gas (colour), for F12-0.5 at 0.3, 0.4, 0.75 and
1.0 h^-1 Gyr.

    python -m mpsph.figure3 RUN_DIR [--times 0.3 0.4 0.75 1.0] [--window 0.2]
        [--extent KPC [KPC ...]] [--pixels 100] [--cells 16] [--no-smoothing]
        [--label LABEL] [--out fig3.png]

One panel per time, each from the snapshot nearest to it (table1.measure_run;
stderr names it). Frame: Figure 4's (figure4.disc_frame_of: figure1's disc
frame, the baryons' shrinking-sphere centre, z along the angular momentum of
the cold gas + stars inside 20 h^-1 kpc, velocities relative to the baryons
there); edge-on = projected onto (x, z), all particles along y.

Recently promoted = gas with LastPromotionTime >= 0 (never-promoted gas has
-1) and t_snap - LastPromotionTime <= window (default 0.2 h^-1 Gyr, S06's;
converted to code time with Units.time_in_gyr, as Table 1 converts snapshot
times).

Panels: ±extent h^-1 kpc; --extent gives one value for all or one per time,
else each panel gets the smallest 1, 2, 3 or 5 × 10^k h^-1 kpc holding 90 %
of its recently promoted mass (in max(|x|, |z|); 200 without any), since the
outflow of F12-0.5 grows from ~20 to ~300 h^-1 kpc between 0.3 and 1.0.
Colour: log10 of sum(Z m) / sum(m) per pixel (Z = Metallicity, the metal mass
fraction), one colour scale for all panels spanning 4 dex below the largest
value (Z = 0 gets the lowest colour, pixels without gas are black). Each gas
particle is spread over a 2-D cubic spline of radius max(SmoothingLength,
2 pixels), so the sums are kernel-weighted; --no-smoothing (or no
SmoothingLength in the file) counts each particle in its pixel only. Arrows:
the mass-weighted mean (v_x, v_z) of the recently promoted particles in each
of --cells × --cells cells, length proportional to speed with the same
length per km/s in every panel relative to its cells; the key is 1000 km/s
(S06: the longest arrows are ~1000 km/s).

CSV (next to the PNG), one row per panel, from all recently promoted
particles (not only those in the map; n_in_map counts the drawn ones): their
number and mass (code units and h^-1 M☉); mass-weighted mean and largest
speed |v| (km/s, 3-D), and the longest arrow drawn (v_cell_max_kms); the
mass-weighted mean of |v_z|/|v| (1 = along the disc axis, 0.5 for isotropic
directions; particles at rest left out); the mass fraction moving outwards
(v·r > 0, r from the centre); the mass fractions above (z > 0) and below
(z < 0) the disc plane. For all gas: the mass-weighted mean Z inside the slab
|z| <= 20 h^-1 kpc and outside it, and the share of the gas's metal mass
outside it.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from . import constants as c
from . import suite
from .figure1 import kpc_to_code
from .figure4 import disc_frame_of, enclosing_radius

DEFAULT_TIMES_GYR = (0.3, 0.4, 0.75, 1.0)
DEFAULT_WINDOW_GYR = 0.2
# Without --extent each panel is as wide as the smallest 1, 2, 3 or 5 × 10^k h^-1 kpc holding this
# share of the recently promoted mass: the outflow of F12-0.5 grows from ~20 to ~300 h^-1 kpc.
AUTO_EXTENT_FRACTION = 0.9
FALLBACK_EXTENT_KPC = 200.0   # a panel without recently promoted gas
DEFAULT_PIXELS = 100
DEFAULT_CELLS = 16
KEY_SPEED_KMS = 1000.0
# Gas within this |z| counts as the disc's, beyond it as the halo's: the metallicity split of the CSV.
SLAB_HALF_THICKNESS_KPC = 20.0
# The Z range drawn: this many dex below the largest pixel value.
COLOUR_DEX = 4.0
SMOOTHING_BUDGET = 1 << 20   # kernel values evaluated at a time (memory, not speed)
COLUMNS = ("label", "run", "snapshot", "t_request_gyr", "t_gyr", "t_code", "window_gyr", "extent_kpc_h", "cells",
           "n_recent", "m_recent_code", "m_recent_msun_h", "n_in_map", "v_mean_kms", "v_max_kms", "v_cell_max_kms",
           "vz_over_v_mean", "f_outward", "f_above", "f_below", "z_gas_slab", "z_gas_outside", "fmet_gas_outside")


def recently_promoted(last_promotion, t_now: float, window: float) -> np.ndarray:
    """Gas promoted in the last ``window`` (code time) before ``t_now``.

    The explicit ``>= 0`` matters: never-promoted gas carries -1, which a long
    enough window (>= t_now + 1) would otherwise take in."""
    last = np.asarray(last_promotion, np.float64)
    return (last >= 0) & (t_now - last <= window)


def _weighted_mean(values, weights) -> float | None:
    w = np.asarray(weights, np.float64)
    return float(np.sum(w * values) / w.sum()) if w.sum() > 0 else None


def _mass_fraction(sel, mass) -> float | None:
    return _weighted_mean(np.asarray(sel, np.float64), mass)


def outflow_numbers(pos, vel_kms, mass) -> dict:
    """Speeds, alignment with the disc axis, outward and above/below fractions of particles given
    in the disc frame (h^-1 kpc, km/s, code masses)."""
    pos = np.asarray(pos, np.float64).reshape(-1, 3)
    vel = np.asarray(vel_kms, np.float64).reshape(-1, 3)
    mass = np.asarray(mass, np.float64)
    speed = np.linalg.norm(vel, axis=1)
    moving = speed > 0
    return {"v_mean_kms": _weighted_mean(speed, mass), "v_max_kms": float(speed.max()) if len(speed) else None,
            "vz_over_v_mean": _weighted_mean(np.abs(vel[moving, 2]) / speed[moving], mass[moving]),
            "f_outward": _mass_fraction(np.sum(pos * vel, axis=1) > 0, mass),
            "f_above": _mass_fraction(pos[:, 2] > 0, mass), "f_below": _mass_fraction(pos[:, 2] < 0, mass)}


def metallicity_split(z, mass, metallicity, half_thickness: float = SLAB_HALF_THICKNESS_KPC) -> dict:
    """Mass-weighted Z of the gas with |z| <= half_thickness and beyond, and the beyond's share of the metals."""
    z = np.asarray(z, np.float64)
    mass = np.asarray(mass, np.float64)
    metallicity = np.asarray(metallicity, np.float64)
    metals = mass * metallicity
    out = np.abs(z) > half_thickness
    return {"z_gas_slab": _weighted_mean(metallicity[~out], mass[~out]),
            "z_gas_outside": _weighted_mean(metallicity[out], mass[out]),
            "fmet_gas_outside": float(metals[out].sum() / metals.sum()) if metals.sum() > 0 else None}


def _edge_on_sums(pos, weights, extent: float, n: int) -> np.ndarray:
    """Sum of ``weights`` per cell of an n × n grid over |x|, |z| <= extent, indexed [z, x]."""
    hist, _, _ = np.histogram2d(pos[:, 2], pos[:, 0], bins=n, range=[[-extent, extent], [-extent, extent]],
                                weights=weights)
    return hist


def _cubic_spline_2d(q) -> np.ndarray:
    """The cubic spline in two dimensions for support 1 (integrates to 1 over the unit disc)."""
    q = np.asarray(q, np.float64)
    inner = 1.0 - 6.0 * q * q + 6.0 * q ** 3
    outer = 2.0 * np.clip(1.0 - q, 0.0, None) ** 3
    return 40.0 / (7.0 * np.pi) * np.where(q < 0.5, inner, outer)


def _pixel_span(lo, hi, extent: float, dp: float, pixels: int) -> slice:
    """The pixel indices whose centres may lie between min(lo) and max(hi)."""
    first = int(np.clip(np.floor((np.min(lo) + extent) / dp), 0, pixels))
    last = int(np.clip(np.ceil((np.max(hi) + extent) / dp) + 1, 0, pixels))
    return slice(first, last)


def _smoothed_sums(pos, support, weights, extent: float, pixels: int) -> list[np.ndarray]:
    """Per weight array, its sum over an edge-on pixel grid (indexed [z, x]) with each particle
    spread over a 2-D cubic spline of radius max(support, 2 pixels): narrower kernels would fall
    between the pixel centres and lose their mass."""
    dp = 2.0 * extent / pixels
    centres = -extent + (np.arange(pixels) + 0.5) * dp
    x, z = pos[:, 0], pos[:, 2]
    radius = np.maximum(np.asarray(support, np.float64), 2.0 * dp)
    touching = np.flatnonzero((np.abs(x) < extent + radius) & (np.abs(z) < extent + radius))
    # Chunks of similar kernel sizes, each evaluated only on the pixels its kernels can reach:
    # the small kernels of the disc gas then cost little.
    touching = touching[np.argsort(radius[touching], kind="stable")]
    sums = [np.zeros((pixels, pixels)) for _ in weights]
    chunk = max(1, SMOOTHING_BUDGET // (pixels * pixels))
    for start in range(0, len(touching), chunk):
        k = touching[start:start + chunk]
        r = radius[k]
        ix = _pixel_span(x[k] - r, x[k] + r, extent, dp, pixels)
        iz = _pixel_span(z[k] - r, z[k] + r, extent, dp, pixels)
        d2 = ((centres[iz][None, :, None] - z[k][:, None, None]) ** 2
              + (centres[ix][None, None, :] - x[k][:, None, None]) ** 2)
        share = _cubic_spline_2d(np.sqrt(d2) / r[:, None, None]) * (dp * dp) / (r * r)[:, None, None]
        for total, w in zip(sums, weights):
            total[iz, ix] += np.tensordot(np.asarray(w, np.float64)[k], share, axes=1)
    return sums


def metallicity_map(pos, mass, metallicity, extent: float, pixels: int, support=None) -> np.ndarray:
    """sum(Z m) / sum(m) per pixel, edge-on, indexed [z, x]; NaN where there is no gas.

    ``support`` (the gas's SmoothingLength, h^-1 kpc) spreads each particle over its kernel
    (_smoothed_sums); None counts each particle in the pixel it is in."""
    mass = np.asarray(mass, np.float64)
    zm = mass * np.asarray(metallicity, np.float64)
    if support is None:
        m, zm = _edge_on_sums(pos, mass, extent, pixels), _edge_on_sums(pos, zm, extent, pixels)
    else:
        m, zm = _smoothed_sums(pos, support, (mass, zm), extent, pixels)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(m > 0, zm / m, np.nan)


def cell_velocities(pos, vel_kms, mass, extent: float, cells: int):
    """(cell-centre x, z, mean v_x, mean v_z) of the cells holding particles, mass-weighted (km/s)."""
    m = _edge_on_sums(pos, mass, extent, cells)
    vx = _edge_on_sums(pos, mass * vel_kms[:, 0], extent, cells)
    vz = _edge_on_sums(pos, mass * vel_kms[:, 2], extent, cells)
    centres = -extent + (np.arange(cells) + 0.5) * (2.0 * extent / cells)
    kz, kx = np.nonzero(m > 0)
    return centres[kx], centres[kz], vx[kz, kx] / m[kz, kx], vz[kz, kx] / m[kz, kx]


def auto_extent(pos, mass, fraction: float = AUTO_EXTENT_FRACTION) -> float:
    """The smallest 1, 2, 3 or 5 × 10^k h^-1 kpc half-width whose edge-on square holds ``fraction``
    of the mass; FALLBACK_EXTENT_KPC without particles."""
    pos = np.asarray(pos, np.float64).reshape(-1, 3)
    reach = enclosing_radius(np.max(np.abs(pos[:, [0, 2]]), axis=1), mass, fraction)
    if reach is None or reach <= 0:
        return FALLBACK_EXTENT_KPC
    decade = 10.0 ** math.floor(math.log10(reach))
    return next(k * decade for k in (1, 2, 3, 5, 10) if k * decade >= reach)


@dataclass
class Panel:
    """One time: the gas in the disc frame and which of it was promoted recently."""

    run: suite.SuiteRun
    t_request: float
    pos: np.ndarray          # h^-1 kpc
    vel_kms: np.ndarray
    mass: np.ndarray         # code units
    metallicity: np.ndarray
    recent: np.ndarray
    window_gyr: float
    support: np.ndarray | None = None   # SmoothingLength, h^-1 kpc
    extent: float = FALLBACK_EXTENT_KPC

    def arrows(self, cells: int):
        sel = self.recent
        return cell_velocities(self.pos[sel], self.vel_kms[sel], self.mass[sel], self.extent, cells)

    def row(self, cells: int) -> dict:
        res = self.run.result
        sel = self.recent
        in_map = np.all(np.abs(self.pos[sel][:, [0, 2]]) <= self.extent, axis=1)
        m_recent = float(self.mass[sel].sum())
        _, _, vx, vz = self.arrows(cells)
        return {"label": self.run.label, "run": self.run.name, "snapshot": res.snapshot.name,
                "t_request_gyr": self.t_request, "t_gyr": res.t_gyr, "t_code": res.t_code,
                "window_gyr": self.window_gyr, "extent_kpc_h": self.extent, "cells": cells,
                "n_recent": int(sel.sum()), "m_recent_code": m_recent,
                "m_recent_msun_h": m_recent * res.units.mass_g / c.SOLAR_MASS_G, "n_in_map": int(in_map.sum()),
                "v_cell_max_kms": float(np.hypot(vx, vz).max()) if len(vx) else None,
                **outflow_numbers(self.pos[sel], self.vel_kms[sel], self.mass[sel]),
                **metallicity_split(self.pos[:, 2], self.mass, self.metallicity)}


def measure_panel(run: suite.SuiteRun, t_request: float, window_gyr: float, extent: float | None = None) -> Panel:
    """The panel of the run's measured snapshot; ``extent`` None: auto_extent of the recently promoted gas."""
    res = run.result
    frame = disc_frame_of(run)
    gas = frame.snap.gas
    for name, hint in (("LastPromotionTime", " (was FeedbackOn 1?)"), ("Metallicity", "")):
        if name not in gas:
            raise SystemExit(f"error: {res.run_dir}: {res.snapshot.name} has no {name} in PartType0{hint}")
    n = frame.n_gas
    window_code = window_gyr / res.units.time_in_gyr(1.0)
    p = Panel(run, t_request, frame.pos[:n], frame.vel[:n] * frame.snap.units.velocity_cm_s / 1e5,
              frame.mass[:n], np.asarray(gas["Metallicity"], np.float64),
              recently_promoted(gas["LastPromotionTime"], res.t_code, window_code), window_gyr)
    if "SmoothingLength" in gas:
        p.support = np.asarray(gas["SmoothingLength"], np.float64) / kpc_to_code(frame.snap, 1.0)
    p.extent = auto_extent(p.pos[p.recent], p.mass[p.recent]) if extent is None else extent
    return p


def plot(panels: list[Panel], out, pixels: int, cells: int, smooth: bool = True) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    maps = [metallicity_map(p.pos, p.mass, p.metallicity, p.extent, pixels, p.support if smooth else None)
            for p in panels]
    positive = np.concatenate([z[z > 0] for z in maps])
    hi = math.log10(positive.max()) if positive.size else -1.0
    lo = max(math.log10(positive.min()), hi - COLOUR_DEX) if positive.size else hi - COLOUR_DEX
    cols = min(len(panels), 2)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.6 * rows + 0.8), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    cmap = plt.get_cmap("viridis").with_extremes(bad="black")
    for ax, p, zmap in zip(axes.flat, panels, maps):
        ext = p.extent
        with np.errstate(divide="ignore", invalid="ignore"):
            img = np.where(np.isnan(zmap), np.nan, np.log10(np.maximum(zmap, 10.0 ** lo)))
        im = ax.imshow(img, origin="lower", extent=(-ext, ext, -ext, ext), vmin=lo, vmax=hi, cmap=cmap)
        x, z, vx, vz = p.arrows(cells)
        # Lengths in units of the panel's own cells (1000 km/s = 1.5 cells), so that panels of different
        # extents read alike; the key gives the absolute scale.
        q = ax.quiver(x, z, vx, vz, angles="xy", scale_units="xy", scale=KEY_SPEED_KMS / (3.0 * ext / cells),
                      color="white", edgecolor="black", linewidth=0.4, width=0.006, headwidth=3.5, pivot="tail")
        ax.quiverkey(q, 0.80, 0.05, KEY_SPEED_KMS, f"{KEY_SPEED_KMS:g} km/s", labelpos="N", color="red",
                     labelcolor="white", fontproperties={"size": 8})
        res = p.run.result
        ax.set_title(rf"$t$ = {res.t_gyr:.2f} $h^{{-1}}$ Gyr ({res.snapshot.name}, {int(p.recent.sum())} promoted)",
                     fontsize=9)
        ax.set_xlim(-ext, ext)
        ax.set_ylim(-ext, ext)
        ax.set_xlabel(r"$x$ [$h^{-1}$ kpc]", fontsize=8)
        ax.set_ylabel(r"$z$ [$h^{-1}$ kpc]", fontsize=8)
    first = panels[0]
    fig.suptitle(f"{first.run.label}, edge-on: gas promoted in the last {first.window_gyr:g} $h^{{-1}}$ Gyr "
                 "(arrows: mass-weighted mean velocity per cell)", fontsize=10)
    fig.colorbar(im, ax=axes, orientation="horizontal", fraction=0.04, pad=0.08, extend="min").set_label(
        r"$\log_{10} Z$ of all gas (mass-weighted along $y$)")
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = suite.parser("figure3", __doc__, "fig3.png", None, one_run=True)
    ap.add_argument("--times", type=float, nargs="+", default=list(DEFAULT_TIMES_GYR), metavar="GYR",
                    help="times in h^-1 Gyr, one panel each (default 0.3 0.4 0.75 1.0); the nearest snapshots")
    ap.add_argument("--window", type=float, default=DEFAULT_WINDOW_GYR, metavar="GYR",
                    help="promoted within this many h^-1 Gyr before the snapshot (default 0.2)")
    ap.add_argument("--extent", type=float, nargs="+", metavar="KPC",
                    help="half-width of the panels in h^-1 kpc, one for all or one per time (default: per panel, "
                         "the smallest 1, 2, 3, 5 x 10^k holding 90%% of the recently promoted mass)")
    ap.add_argument("--pixels", type=int, default=DEFAULT_PIXELS, metavar="N",
                    help="metallicity pixels per side (default 100)")
    ap.add_argument("--cells", type=int, default=DEFAULT_CELLS, metavar="N",
                    help="arrow cells per side (default 16)")
    ap.add_argument("--no-smoothing", action="store_true",
                    help="count each gas particle in its pixel instead of spreading it over its SmoothingLength")
    args = ap.parse_args(argv)
    extents = args.extent or [None]
    if len(extents) == 1:
        extents = extents * len(args.times)
    if len(extents) != len(args.times):
        ap.error(f"--extent: give one value or one per time ({len(args.times)}), not {len(args.extent)}")
    if args.window <= 0 or any(e is not None and e <= 0 for e in extents) or args.pixels < 1 or args.cells < 1:
        ap.error("--window, --extent, --pixels and --cells must be positive")
    panels = []
    for t, extent in zip(args.times, extents):
        run = suite.measure_all(args.runs, t, args.label)[0]
        res = run.result
        print(f"{run.label}: t = {t:g} h^-1 Gyr: {res.snapshot.name} (t = {res.t_gyr:.4f} h^-1 Gyr)", file=sys.stderr)
        for note in suite.time_notes([run], only="nearest snapshot"):
            print(note, file=sys.stderr)
        panels.append(measure_panel(run, t, args.window, extent))
    suite.write_csv(suite.csv_path(args.out), COLUMNS, [p.row(args.cells) for p in panels])
    plot(panels, args.out, args.pixels, args.cells, not args.no_smoothing)
    print(f"wrote {args.out}, {suite.csv_path(args.out)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
