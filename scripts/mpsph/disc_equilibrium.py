"""Does an isolated disc galaxy stay in equilibrium? (issue 16 item 2, the Milky-Way IC of S06 §4)

    python -m mpsph.disc_equilibrium RUN_DIR [--output PREFIX] [--check]

Measures, in every snapshot of RUN_DIR, the stellar disc (type 2 particles) in
its own frame (shrinking-sphere centre of the disc stars, plane normal to their
angular momentum):

- scale length R_d = R_half / 1.678, R_half the half-mass radius of the
  disc stars (exact for an exponential disc; a least-squares fit of ln Σ
  jumped by up to 30 % between snapshots 0.05 Gyr apart when transient ring
  waves crossed its window, while R_half moved by a few per cent);
- scale height z0: median |z| / atanh(1/2) of the stars with R < 4 R_d(0) (exact
  for the sech²(z/z0) layer of the IC, at any R);
- circular velocity V_c(R) = sqrt(<R a_R>) from the snapshot's Acceleration
  of disc stars in 1 h^-1 kpc annuli (stars feel gravity only, so this is the
  rotation curve of the whole mass model, not a gas kinematic quantity);
- bar: A2 = |Σ m e^{2iφ}| / Σ m of the stars inside 2 R_d(0);
- ring: the largest Σ(t)/Σ(0) - 1 over ten annuli holding a tenth each of the
  first snapshot's stars inside 4 R_d(0) (equal counts, so each has the same
  Poisson noise, sqrt(20/N_disc)).

Reported, not checked (CSV columns): the dark halo's (type 1) mass within
10 h^-1 kpc of the disc centre (``halo_mass_10``, 10^10 h^-1 M☉), and the
disc stars' mean radial velocity in 2 h^-1 kpc annuli to 10 (``vr_0_2`` …,
km/s), which show a contracting halo and a breathing disc.

The check (``--check``: exit 1 if any fails) compares the last snapshot with the
first; the limits are those of issue 16 and two stated here before any run was
measured: |ΔR_d/R_d| ≤ 0.10, |Δz0/z0| ≤ 0.10, |ΔV_c/V_c| ≤ 0.05 in every annulus
inside 15 h^-1 kpc, A2 ≤ 0.10, ring ≤ 0.25.
Writes PREFIX.png (Σ(R) and V_c(R) first vs last, R_d, z0, A2 and ring against
time) and PREFIX.csv (one row per snapshot).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import snapshot as snapmod
from .analysis.frame import angular_momentum_axis, disc_frame, shrinking_sphere_centre
from .analysis.profiles import cylindrical_radius
from .timeseries import write_csv

DISC_TYPE = 2
HALF_MASS_OVER_RD = 1.6783  # R_half / R_d of an exponential disc
ATANH_HALF = float(np.arctanh(0.5))  # median |z| / z0 of a sech²(z/z0) layer
LIMITS = {"scale_length": 0.10, "scale_height": 0.10, "rotation_curve": 0.05, "bar": 0.10, "ring": 0.25}
VC_RMAX = 15.0  # h^-1 kpc: the rotation curve is checked inside this radius
VC_EDGES = np.arange(1.0, VC_RMAX + 0.5, 1.0)
HALO_TYPE = 1
HALO_RADIUS = 10.0  # h^-1 kpc
VR_EDGES = np.arange(0.0, 10.5, 2.0)


@dataclass
class DiscState:
    time_gyr: float  # physical Gyr
    scale_length: float
    scale_height: float
    bar_a2: float
    vc: np.ndarray  # km/s in the VC_EDGES annuli
    sigma: np.ndarray  # Σ in the equal-count annuli of the first snapshot
    halo_mass: float = float("nan")  # type-1 mass within HALO_RADIUS of the disc centre
    mean_vr: np.ndarray = field(default_factory=lambda: np.zeros(0))  # km/s in the VR_EDGES annuli
    profile_r: np.ndarray = field(default_factory=lambda: np.zeros(0))
    profile_sigma: np.ndarray = field(default_factory=lambda: np.zeros(0))


@dataclass
class Geometry:
    """Fixed by the first snapshot so that every snapshot is measured alike."""

    rd: float  # R_d of the first snapshot
    r_out: float
    ring_edges: np.ndarray


def disc_frame_of(snap):
    d = snap[DISC_TYPE]
    pos, vel, m = d["Coordinates"], d["Velocities"], d["Masses"]
    # stop at a tenth of the disc: a 100-particle core wanders by ~0.1 R_d,
    # which moved the fitted R_d by several per cent between snapshots
    c = shrinking_sphere_centre(pos, m, n_min=max(100, len(m) // 10))
    r = np.linalg.norm(pos - c, axis=1)
    inner = r < np.quantile(r, 0.9)
    vc = np.average(vel[inner], axis=0, weights=m[inner])
    axis = angular_momentum_axis(pos, vel, m, centre=c, vcentre=vc, rmax=np.quantile(r, 0.9))
    x, v = disc_frame(pos, vel, c, axis, vcentre=vc)
    _, a = disc_frame(pos, d["Acceleration"], c, axis)
    return x, v, a, m, c


def half_mass_scale_length(R, m) -> float:
    order = np.argsort(R)
    cum = np.cumsum(m[order])
    return float(R[order][np.searchsorted(cum, 0.5 * cum[-1])]) / HALF_MASS_OVER_RD


def geometry(x, m) -> Geometry:
    R = cylindrical_radius(x)
    rd = half_mass_scale_length(R, m)
    inside = R < 4.0 * rd
    edges = np.quantile(R[inside], np.linspace(0.0, 1.0, 11))
    edges[0] = 0.0
    return Geometry(rd=rd, r_out=4.0 * rd, ring_edges=edges)


def measure(snap, geo: Geometry) -> DiscState:
    x, v, a, m, centre = disc_frame_of(snap)
    R = cylindrical_radius(x)
    rd = half_mass_scale_length(R, m)
    z0 = float(np.median(np.abs(x[R < geo.r_out, 2]))) / ATANH_HALF
    # R a_R: the inward radial component of the acceleration times R
    with np.errstate(invalid="ignore", divide="ignore"):
        ra = -(x[:, 0] * a[:, 0] + x[:, 1] * a[:, 1])
    sums, _ = np.histogram(R, bins=VC_EDGES, weights=ra)
    count, _ = np.histogram(R, bins=VC_EDGES)
    with np.errstate(invalid="ignore", divide="ignore"):
        vc = np.sqrt(np.maximum(sums / count, 0.0))
    inner = R < 2.0 * geo.rd
    phi = np.arctan2(x[inner, 1], x[inner, 0])
    a2 = float(np.abs(np.sum(m[inner] * np.exp(2j * phi))) / np.sum(m[inner]))
    e = geo.ring_edges
    ring_mass, _ = np.histogram(R, bins=e, weights=m)
    prof_edges = np.linspace(0.0, geo.r_out * 1.5, 31)
    pm, _ = np.histogram(R, bins=prof_edges, weights=m)
    area = np.pi * (prof_edges[1:] ** 2 - prof_edges[:-1] ** 2)
    t_gyr = snap.units.time_in_gyr(snap.time) / snap.hubble
    halo_mass = float("nan")
    if HALO_TYPE in snap.particles:
        h = snap[HALO_TYPE]
        near = np.linalg.norm(h["Coordinates"] - centre, axis=1) < HALO_RADIUS
        halo_mass = float(np.sum(h["Masses"][near]))
    with np.errstate(invalid="ignore", divide="ignore"):
        v_r = (x[:, 0] * v[:, 0] + x[:, 1] * v[:, 1]) / R
        vr_sum, _ = np.histogram(R, bins=VR_EDGES, weights=np.where(R > 0, v_r, 0.0))
        vr_n, _ = np.histogram(R, bins=VR_EDGES)
        mean_vr = vr_sum / vr_n
    return DiscState(time_gyr=float(t_gyr), scale_length=rd, scale_height=z0, bar_a2=a2, vc=vc,
                     sigma=ring_mass / (np.pi * (e[1:] ** 2 - e[:-1] ** 2)),
                     profile_r=0.5 * (prof_edges[1:] + prof_edges[:-1]), profile_sigma=pm / area,
                     halo_mass=halo_mass, mean_vr=mean_vr)


def ring_strength(first: DiscState, s: DiscState) -> float:
    return float(np.max(s.sigma / first.sigma - 1.0))


def verdict(first: DiscState, last: DiscState) -> dict[str, tuple[float, bool]]:
    """Each check: (measured deviation, passed)."""
    dev = {
        "scale_length": abs(last.scale_length / first.scale_length - 1.0),
        "scale_height": abs(last.scale_height / first.scale_height - 1.0),
        "rotation_curve": float(np.nanmax(np.abs(last.vc / first.vc - 1.0))),
        "bar": last.bar_a2,
        "ring": ring_strength(first, last),
    }
    return {k: (v, bool(np.isfinite(v) and v <= LIMITS[k])) for k, v in dev.items()}


def snapshots(run_dir) -> list[Path]:
    files = sorted(Path(run_dir).glob("snapshot_*.hdf5"))
    if len(files) < 2:
        raise FileNotFoundError(f"{run_dir}: needs at least two snapshots (snapshot_*.hdf5), found {len(files)}")
    return files


def analyse(run_dir) -> list[DiscState]:
    files = snapshots(run_dir)
    first = snapmod.load(files[0])
    if DISC_TYPE not in first.particles or "Acceleration" not in first[DISC_TYPE]:
        raise ValueError(f"{files[0]}: no disc stars (PartType{DISC_TYPE}) with Acceleration")
    geo = geometry(disc_frame_of(first)[0], first[DISC_TYPE]["Masses"])
    return [measure(first, geo)] + [measure(snapmod.load(f), geo) for f in files[1:]]


COLUMNS = ["time_gyr", "scale_length", "scale_height", "bar_a2", "ring"] + [
    f"vc_{lo:g}_{hi:g}" for lo, hi in zip(VC_EDGES[:-1], VC_EDGES[1:])] + ["halo_mass_10"] + [
    f"vr_{lo:g}_{hi:g}" for lo, hi in zip(VR_EDGES[:-1], VR_EDGES[1:])]


def rows(states: list[DiscState]) -> list[list]:
    return [[s.time_gyr, s.scale_length, s.scale_height, s.bar_a2, ring_strength(states[0], s), *s.vc,
             s.halo_mass, *s.mean_vr] for s in states]


def plot(states: list[DiscState], out_png, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first, last = states[0], states[-1]
    t = [s.time_gyr for s in states]
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    for s, style, name in ((first, "-", f"t = {first.time_gyr:.2f} Gyr"), (last, "--", f"t = {last.time_gyr:.2f} Gyr")):
        ax[0, 0].semilogy(s.profile_r, s.profile_sigma * 1e10, style, label=name)
        ax[0, 1].plot(0.5 * (VC_EDGES[1:] + VC_EDGES[:-1]), s.vc, style, label=name)
    ax[0, 0].set(xlabel="R [h$^{-1}$ kpc]", ylabel=r"$\Sigma_\star$ [h M$_\odot$ kpc$^{-2}$]", title="disc stars")
    ax[0, 1].set(xlabel="R [h$^{-1}$ kpc]", ylabel="V$_c$ [km/s]", title="circular velocity (disc-star accelerations)")
    for k, key, lim in ((1, "scale_length", LIMITS["scale_length"]), (2, "scale_height", LIMITS["scale_height"])):
        rel = [getattr(s, key) / getattr(first, key) for s in states]
        ax[1, 0].plot(t, rel, "o-", label={1: "R$_d$", 2: "z$_0$"}[k])
    ax[1, 0].axhspan(1 - LIMITS["scale_length"], 1 + LIMITS["scale_length"], color="0.9")
    ax[1, 0].set(xlabel="t [Gyr]", ylabel="value / initial", title="disc scale length and height (band: ±10 %)")
    ax[1, 1].plot(t, [s.bar_a2 for s in states], "o-", label="bar A$_2$")
    ax[1, 1].plot(t, [ring_strength(first, s) for s in states], "s-", label="ring")
    ax[1, 1].axhline(LIMITS["bar"], color="C0", ls=":")
    ax[1, 1].axhline(LIMITS["ring"], color="C1", ls=":")
    ax[1, 1].set(xlabel="t [Gyr]", ylabel="amplitude", title="non-axisymmetry (dotted: limits)")
    for a in ax.flat:
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.disc_equilibrium", description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--output", default=None, help="PNG/CSV prefix (default RUN_DIR/disc_equilibrium)")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every check passes")
    args = ap.parse_args(argv)
    try:
        states = analyse(args.run_dir)
    except (FileNotFoundError, ValueError, KeyError, OSError) as e:
        print(f"disc_equilibrium: {e}", file=sys.stderr)
        return 2
    prefix = Path(args.output) if args.output else Path(args.run_dir) / "disc_equilibrium"
    write_csv(prefix.with_suffix(".csv"), COLUMNS, rows(states))
    plot(states, prefix.with_suffix(".png"), str(args.run_dir))
    checks = verdict(states[0], states[-1])
    print(f"{args.run_dir}: t = {states[0].time_gyr:.3f} -> {states[-1].time_gyr:.3f} Gyr, "
          f"R_d {states[0].scale_length:.3f} -> {states[-1].scale_length:.3f}, "
          f"z0 {states[0].scale_height:.3f} -> {states[-1].scale_height:.3f} h^-1 kpc")
    for k, (v, ok) in checks.items():
        print(f"  {k:15s} {v:8.4f}  limit {LIMITS[k]:.2f}  {'pass' if ok else 'FAIL'}")
    print(f"wrote {prefix.with_suffix('.png')} and {prefix.with_suffix('.csv')}")
    return 0 if (not args.check or all(ok for _, ok in checks.values())) else 1


if __name__ == "__main__":
    sys.exit(main())
