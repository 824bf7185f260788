#!/usr/bin/env python3
"""Compare an mpsph hydro-test snapshot with its exact solution.

  hydro_check.py sod    SNAPSHOT [--interface 1.0] [--window 0.6 1.5]
  hydro_check.py sedov  SNAPSHOT [--energy E] [--rho0 1]
  hydro_check.py gresho SNAPSHOT

Prints CSV rows (scene,N,metric,error,time) so results can be collected
next to the C++ physics tests' rows. Same measurements as
tests/physics/sod_scene.hpp (L1 of density, velocity and pressure),
sedov_quick.cpp (half-maximum shock radius, at the bin edge and
interpolated between bin centres; energy error from the energy.txt next to
the snapshot, if there is one) and gresho_scene.hpp (L1 of v_phi).
"""

from __future__ import annotations

import argparse
import sys

import h5py
import numpy as np

from pathlib import Path

from mpsph import riemann, sedov

GAMMA = 5.0 / 3.0


def load(path, extra=()):
    with h5py.File(path, "r") as f:
        t = float(f["Header"].attrs["Time"])
        box = float(f["Header"].attrs["BoxSize"])
        g = f["PartType0"]
        out = [t, box, g["Coordinates"][...].astype(float), g["Density"][...].astype(float),
               g["Masses"][...].astype(float)]
        return tuple(out + [g[k][...].astype(float) for k in extra])


def sod_l1(path, interface=1.0, window=(0.6, 1.5)):
    """Per-particle mean |q - q_exact| of rho, v_x and P = (gamma - 1) rho u in the window."""
    t, _, x, rho, _, v, u = load(path, ("Velocities", "InternalEnergy"))
    sel = (x[:, 0] > window[0]) & (x[:, 0] < window[1])
    r_ex, u_ex, p_ex = riemann.sod(x[sel, 0], t, x0=interface)
    l1 = {
        "density": float(np.mean(np.abs(rho[sel] - r_ex))),
        "velocity": float(np.mean(np.abs(v[sel, 0] - u_ex))),
        "pressure": float(np.mean(np.abs((GAMMA - 1.0) * rho[sel] * u[sel] - p_ex))),
    }
    return t, len(rho), l1


def gresho_l1(path):
    """Mean |v_phi - v_exact(R)| over the particles with R < 0.5 about the box centre's z axis."""
    t, box, x, rho, _, v = load(path, ("Velocities",))
    dx, dy = x[:, 0] - 0.5 * box, x[:, 1] - 0.5 * box
    r = np.hypot(dx, dy)
    sel = (r < 0.5) & (r > 0)
    vphi = (-dy[sel] * v[sel, 0] + dx[sel] * v[sel, 1]) / r[sel]
    rs = r[sel]
    exact = np.where(rs < 0.2, 5.0 * rs, np.where(rs < 0.4, 2.0 - 5.0 * rs, 0.0))
    return t, len(rho), float(np.mean(np.abs(vphi - exact)))


def energy_error(snapshot):
    """(E_last - E_first) / E_first from the energy.txt beside the snapshot, or None."""
    path = Path(snapshot).parent / "energy.txt"
    if not path.exists():
        return None
    e = np.atleast_2d(np.loadtxt(path))
    return float(e[-1, 4] / e[0, 4] - 1.0)


def sedov_radius(path, energy=1.0, rho0=1.0):
    t, box, x, rho, m = load(path)
    r = np.linalg.norm(x - 0.5 * box, axis=1)
    dr = 0.25 * box / round(len(rho) ** (1 / 3))
    bins = np.arange(0.0, 0.5 * box + dr, dr)
    idx = np.digitize(r, bins) - 1
    prof = np.array([np.sum((m * rho)[idx == b]) / max(np.sum(m[idx == b]), 1e-300) for b in range(len(bins) - 1)])
    peak = int(np.argmax(prof))
    half = 1.0 + 0.5 * (prof[peak] - 1.0)
    outer = peak + int(np.argmax(prof[peak:] < half))
    r_half = bins[outer]
    # Between the centres of the last bin above and the first below half.
    r_lin = (outer - 0.5 + (prof[outer - 1] - half) / (prof[outer - 1] - prof[outer])) * dr
    r_exact = sedov.shock_radius(t, energy, rho0)
    return t, len(rho), abs(r_half - r_exact) / r_exact, r_half, r_exact, (r_lin - r_exact) / r_exact


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", choices=["sod", "sedov", "gresho"])
    ap.add_argument("snapshot")
    ap.add_argument("--interface", type=float, default=1.0)
    ap.add_argument("--window", type=float, nargs=2, default=(0.6, 1.5))
    ap.add_argument("--energy", type=float, default=1.0)
    ap.add_argument("--rho0", type=float, default=1.0)
    a = ap.parse_args(argv)
    if a.scene == "sod":
        t, n, l1 = sod_l1(a.snapshot, a.interface, tuple(a.window))
        for k, v in l1.items():
            print(f"sod,{n},L1_{k}_t{t:g},{v:.6g},{t:g}")
    elif a.scene == "gresho":
        t, n, l1 = gresho_l1(a.snapshot)
        print(f"gresho,{n},L1_vphi_t{t:g},{l1:.6g},{t:g}")
    else:
        t, n, err, r, r_exact, err_lin = sedov_radius(a.snapshot, a.energy, a.rho0)
        print(f"# R_half-max {r:.4f}, R_exact {r_exact:.4f}", file=sys.stderr)
        print(f"sedov,{n},shock_radius_rel_t{t:g},{err:.6g},{t:g}")
        print(f"sedov,{n},shock_radius_interp_rel_t{t:g},{err_lin:.6g},{t:g}")
        de = energy_error(a.snapshot)
        if de is not None:
            print(f"sedov,{n},energy_rel_t{t:g},{de:.6g},{t:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
