"""S06 Figure 1: hot and cold gas surface density in the disc plane and the hot
baryon fraction against radius, standard SPH against the decoupled run; and
the alpha-sensitivity table (hot mass fraction inside 20 h^-1 kpc).

    python -m mpsph.figure1 SNAP_STANDARD SNAP_DECOUPLED --out fig1.png \
        [--table LABEL=SNAP ...]

Each SNAP may be a comma-separated list of snapshots of one run (e.g. the
outputs around 0.9 h^-1 Gyr): the curves are then averaged over them, which
beats down the particle noise of single snapshots, and the alpha table gives
the hot fraction's mean and its scatter between the snapshots.

Definitions (S06 §2.1.2, physics.md §9): hot = A >= A_crit with A_crit at
T = 2 T*, rho = 0.1 rho*; the disc plane is |z| < 2 h^-1 kpc in the frame of
the baryons' shrinking-sphere centre with z along the cold gas's angular
momentum inside 20 h^-1 kpc; the hot fraction is hot gas mass over gas +
star mass per annulus (the lower panel's quantity). All lengths are h^-1 kpc.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from . import constants as c
from .analysis import (a_crit, angular_momentum_axis, annulus_areas, disc_frame, hot_cold_split, hot_fraction_profile,
                       shrinking_sphere_centre, surface_density_profile)
from .snapshot import Snapshot, load

DISC_HALF_THICKNESS_KPC = 2.0  # |z| < 2 h^-1 kpc
DISC_RADIUS_KPC = 20.0         # the alpha-sensitivity radius and the angular-momentum aperture
DEFAULT_EDGES_KPC = np.linspace(0.0, 30.0, 16)


@dataclass
class Profiles:
    """One snapshot's Figure 1 curves (code units: mass / (h^-1 kpc)^2 with the default units)."""

    r_mid: np.ndarray
    sigma_hot: np.ndarray
    sigma_cold: np.ndarray
    hot_fraction: np.ndarray
    hot_fraction_inside: float   # hot / baryonic mass, R < DISC_RADIUS_KPC, |z| < 2 h^-1 kpc
    time: float
    hot_fraction_inside_scatter: float = 0.0  # standard deviation between the averaged snapshots
    n_snapshots: int = 1
    # Cold mass with |z| < 2 h^-1 kpc inside each bin's outer edge: the cumulative
    # profile is less noisy than the per-annulus ratio at 9000 particles.
    cold_mass_inside: np.ndarray | None = None
    time_gyr: float | None = None  # the time in h^-1 Gyr, when the units are known (snapshots)


def average_profiles(profiles: list[Profiles]) -> Profiles:
    """Mean curves of several snapshots of one run (same radial bins); the
    time is the mean time and the hot fraction inside 20 h^-1 kpc carries
    its scatter between the snapshots."""
    if not profiles:
        raise ValueError("average_profiles: no profiles")
    r = profiles[0].r_mid
    if any(len(p.r_mid) != len(r) or not np.allclose(p.r_mid, r) for p in profiles):
        raise ValueError("average_profiles: the profiles use different radial bins")
    mean = lambda name: np.mean([getattr(p, name) for p in profiles], axis=0)  # noqa: E731
    inside = np.array([p.hot_fraction_inside for p in profiles])
    cold_inside = mean("cold_mass_inside") if all(p.cold_mass_inside is not None for p in profiles) else None
    gyr = float(mean("time_gyr")) if all(p.time_gyr is not None for p in profiles) else None
    return Profiles(r, mean("sigma_hot"), mean("sigma_cold"), mean("hot_fraction"), float(inside.mean()),
                    float(mean("time")), float(inside.std(ddof=1)) if len(inside) > 1 else 0.0, len(profiles),
                    cold_inside, gyr)


def kpc_to_code(snap: Snapshot, kpc: float) -> float:
    """h^-1 kpc in code lengths (the code length is h^-1 U_L)."""
    return kpc * c.KPC_CM / snap.units.length_cm


def disc_coordinates(pos, vel, mass, cold, aperture):
    """Positions/velocities in the disc frame: shrinking-sphere centre of the
    given (baryonic) particles, z along the cold particles' angular momentum
    within ``aperture`` of the centre (all particles if none is cold)."""
    pos = np.asarray(pos, float)
    vel = np.asarray(vel, float)
    mass = np.asarray(mass, float)
    centre = shrinking_sphere_centre(pos, mass, n_min=min(100, max(len(pos) // 10, 1)))
    near = np.sum((pos - centre) ** 2, axis=1) < aperture * aperture
    vcentre = np.average(vel[near], axis=0, weights=mass[near]) if near.any() else np.zeros(3)
    sel = np.asarray(cold, bool) if np.any(cold) else np.ones(len(pos), bool)
    axis = angular_momentum_axis(pos[sel], vel[sel], mass[sel], centre, vcentre, rmax=aperture)
    return disc_frame(pos, vel, centre, axis, vcentre)


def profiles_from_arrays(pos_gas, vel_gas, mass_gas, entropy, a_critical, *, pos_stars=None, vel_stars=None,
                         mass_stars=None, edges=DEFAULT_EDGES_KPC, zmax=DISC_HALF_THICKNESS_KPC,
                         aperture=DISC_RADIUS_KPC, time=0.0) -> Profiles:
    """Figure 1 curves from arrays in code units (lengths already in h^-1 kpc)."""
    hot, cold = hot_cold_split(entropy, a_critical)
    n_gas = len(pos_gas)
    has_stars = pos_stars is not None and len(pos_stars) > 0
    pos = np.concatenate([pos_gas, pos_stars]) if has_stars else np.asarray(pos_gas, float)
    vel = np.concatenate([vel_gas, vel_stars]) if has_stars else np.asarray(vel_gas, float)
    mass = np.concatenate([mass_gas, mass_stars]) if has_stars else np.asarray(mass_gas, float)
    cold_all = np.concatenate([cold, np.ones(len(pos) - n_gas, bool)])
    p, _ = disc_coordinates(pos, vel, mass, cold_all, aperture)
    pg, ps = p[:n_gas], p[n_gas:]
    mg = np.asarray(mass_gas, float)
    sig_hot, r_mid = surface_density_profile(pg[hot], mg[hot], edges, zmax)
    sig_cold, _ = surface_density_profile(pg[cold], mg[cold], edges, zmax)
    ms = np.asarray(mass_stars, float) if has_stars else None
    frac = hot_fraction_profile(pg, mg, hot, edges, zmax, ps if has_stars else None, ms)
    inside = hot_fraction_profile(pg, mg, hot, [0.0, aperture], zmax, ps if has_stars else None, ms)[0]
    return Profiles(r_mid, sig_hot, sig_cold, frac, float(inside), time,
                    cold_mass_inside=np.cumsum(sig_cold * annulus_areas(edges)))


def snapshot_profiles(snap: Snapshot, *, edges_kpc=DEFAULT_EDGES_KPC, a_critical: float | None = None,
                      mu: float = c.MU_IONISED) -> Profiles:
    """Figure 1 curves of one snapshot; radii in h^-1 kpc, Σ in code mass per (h^-1 kpc)^2."""
    g = snap.gas
    if a_critical is None:
        a_critical = a_crit(mu=mu, units=snap.units, h=snap.hubble)
    to_kpc = 1.0 / kpc_to_code(snap, 1.0)
    s = snap.stars
    has_stars = bool(s) and len(s.get("Coordinates", [])) > 0
    prof = profiles_from_arrays(
        g["Coordinates"] * to_kpc, g["Velocities"], g["Masses"], g["Entropy"], a_critical,
        pos_stars=s["Coordinates"] * to_kpc if has_stars else None,
        vel_stars=s["Velocities"] if has_stars else None,
        mass_stars=s["Masses"] if has_stars else None,
        edges=np.asarray(edges_kpc, float), time=snap.time)
    if not snap.comoving:  # the code time unit is h^-1 U_L / U_V
        prof.time_gyr = snap.units.time_in_gyr(snap.time)
    return prof


def alpha_table(labelled: list[tuple[str, Profiles]]) -> str:
    """Markdown table of the hot mass fraction inside 20 h^-1 kpc per run, and
    its largest relative spread among the runs (the S06 alpha-sensitivity claim)."""
    rows = ["| run | time (code units) | snapshots | hot fraction (R < 20 h^-1 kpc, abs(z) < 2 h^-1 kpc) | scatter |",
            "| --- | --- | --- | --- | --- |"]
    for label, p in labelled:
        rows.append(f"| {label} | {p.time:.4g} | {p.n_snapshots} | {p.hot_fraction_inside:.4f} | "
                    f"{p.hot_fraction_inside_scatter:.4f} |")
    f = np.array([p.hot_fraction_inside for _, p in labelled])
    if len(f) > 1 and np.all(np.isfinite(f)) and f.min() > 0:
        rows.append(f"\nlargest relative difference: {(f.max() - f.min()) / f.min():.3f}")
    return "\n".join(rows)


def plot_figure1(standard: Profiles, decoupled: Profiles, out, labels=("standard SPH", r"decoupled, $\alpha=50$")):
    """The paper's layout: top Σ_hot (dashed) and Σ_cold (solid), thin = standard,
    thick = decoupled; bottom the hot baryon fraction."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bot) = plt.subplots(2, 1, sharex=True, figsize=(5, 7), gridspec_kw={"height_ratios": [2, 1]})
    for prof, lw, lab in ((standard, 0.8, labels[0]), (decoupled, 2.2, labels[1])):
        with np.errstate(divide="ignore"):
            top.plot(prof.r_mid, prof.sigma_cold, "k-", lw=lw, label=f"cold, {lab}")
            top.plot(prof.r_mid, prof.sigma_hot, "k--", lw=lw, label=f"hot, {lab}")
        bot.plot(prof.r_mid, prof.hot_fraction, "k-", lw=lw, label=lab)
    top.set_yscale("log")
    top.set_ylabel(r"$\Sigma$ [code mass / ($h^{-1}$ kpc)$^2$]")
    top.legend(fontsize=7)
    bot.set_xlabel(r"$R$ [$h^{-1}$ kpc]")
    bot.set_ylabel("hot baryon fraction")
    bot.set_ylim(0, 1)
    t = decoupled.time if decoupled.time_gyr is None else decoupled.time_gyr
    unit = "" if decoupled.time_gyr is None else r" $h^{-1}$ Gyr"
    when = (r"$t$ = %.3g%s" % (t, unit) if decoupled.n_snapshots == 1
            else r"mean of %d snapshots, $\bar t$ = %.3g%s" % (decoupled.n_snapshots, t, unit))
    fig.suptitle(r"$|z| < 2\,h^{-1}$ kpc, " + when, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.figure1", description=__doc__.split("\n\n")[0])
    ap.add_argument("standard", help="snapshot of the standard-SPH run")
    ap.add_argument("decoupled", help="snapshot of the decoupled run")
    ap.add_argument("--out", default="fig1.png", help="PNG to write")
    ap.add_argument("--table", nargs="*", default=[], metavar="LABEL=SNAP",
                    help="further snapshots for the alpha-sensitivity table")
    ap.add_argument("--mu", type=float, default=c.MU_IONISED, help="mean molecular weight of the T <-> u map")
    args = ap.parse_args(argv)

    def run_profiles(paths: str) -> Profiles:
        return average_profiles([snapshot_profiles(load(p), mu=args.mu) for p in paths.split(",") if p])

    std = run_profiles(args.standard)
    dec = run_profiles(args.decoupled)
    plot_figure1(std, dec, args.out)
    labelled = [("standard", std), ("decoupled", dec)]
    for item in args.table:
        label, _, path = item.partition("=")
        labelled.append((label, run_profiles(path)))
    print("R_mid  sigma_cold_std  sigma_cold_dec  sigma_hot_std  sigma_hot_dec  fhot_std  fhot_dec  "
          "Mcold_std(<R_out)  Mcold_dec(<R_out)")
    for k in range(len(std.r_mid)):
        print(f"{std.r_mid[k]:6.2f}  {std.sigma_cold[k]:.4e}  {dec.sigma_cold[k]:.4e}  {std.sigma_hot[k]:.4e}  "
              f"{dec.sigma_hot[k]:.4e}  {std.hot_fraction[k]:.4f}  {dec.hot_fraction[k]:.4f}  "
              f"{std.cold_mass_inside[k]:.4e}  {dec.cold_mass_inside[k]:.4e}")
    print(alpha_table(labelled))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
