"""mpsph.disc_equilibrium on synthetic discs with known answers.

Each test writes two snapshots of a disc (type 2) with an exponential profile,
a sech² layer, circular orbits and the accelerations of a chosen V_c(R); the
second snapshot changes one property by a known amount (or nothing, drawn with
another seed), and the check must measure that amount and pass or fail on it.
"""

import csv

import numpy as np
import pytest

from mpsph import disc_equilibrium as deq
from mpsph.testing import write_synthetic_snapshot

N = 20000
RD, Z0 = 2.5, 0.5


def vc_flat(R):
    return 220.0 * R / np.sqrt(R * R + 1.0)


def disc(seed, rd=RD, z0=Z0, vc_scale=1.0, bar=0.0):
    rng = np.random.default_rng(seed)
    R = -rd * np.log(rng.random(N) * rng.random(N))  # Gamma(2, rd): an exponential disc
    z = z0 * np.arctanh(2.0 * rng.random(N) - 1.0)
    phi = rng.uniform(0, 2 * np.pi, N)
    if bar:  # density ∝ 1 + 2 bar cos 2φ inside 2 R_d (A2 = bar there), by rejection
        inner = np.flatnonzero(R < 2 * RD)
        for _ in range(100):
            redo = inner[rng.random(inner.size) * (1 + 2 * bar) > 1 + 2 * bar * np.cos(2 * phi[inner])]
            if redo.size == 0:
                break
            phi[redo] = rng.uniform(0, 2 * np.pi, redo.size)
            inner = redo
    pos = np.column_stack([R * np.cos(phi), R * np.sin(phi), z])
    v = vc_scale * vc_flat(R)
    vel = np.column_stack([-v * np.sin(phi), v * np.cos(phi), np.zeros(N)])
    acc = -(v * v / R)[:, None] * np.column_stack([np.cos(phi), np.sin(phi), np.zeros(N)])
    return pos, vel, acc


def tilt_and_shift(pos, vel, acc, angle=0.6, shift=(5.0, -3.0, 2.0), bulk=(30.0, 0.0, -10.0)):
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return pos @ rot.T + np.asarray(shift), vel @ rot.T + np.asarray(bulk), acc @ rot.T


def write(run_dir, k, pos, vel, acc, time):
    fields = {2: {"Coordinates": pos, "Velocities": vel, "Acceleration": acc,
                  "Masses": np.full(N, 1.5e-4), "ParticleIDs": np.arange(1, N + 1, dtype=np.uint64)}}
    write_synthetic_snapshot(run_dir / f"snapshot_{k:03d}.hdf5", n_gas=10, n_dm=10, n_star=0,
                             fields=fields, time=time, code_units=True)


def run(tmp_path, second, first=None):
    write(tmp_path, 0, *(first or disc(1)), time=0.0)
    write(tmp_path, 1, *second, time=0.35795)
    code = deq.main([str(tmp_path), "--check", "--output", str(tmp_path / "deq")])
    with open(tmp_path / "deq.csv") as f:
        rows = list(csv.DictReader(f))
    return code, rows


def ratio(rows, key):
    return float(rows[1][key]) / float(rows[0][key])


def test_the_same_disc_redrawn_passes_every_check(tmp_path):
    code, rows = run(tmp_path, disc(2))
    assert code == 0
    assert abs(ratio(rows, "scale_length") - 1) < 0.02
    assert abs(ratio(rows, "scale_height") - 1) < 0.03
    assert float(rows[1]["bar_a2"]) < 0.03
    assert abs(float(rows[1]["time_gyr"]) - 0.5) < 1e-3  # 0.35795 code units at h = 0.7


def test_the_measured_scale_length_is_the_drawn_one_and_20_percent_more_fails(tmp_path):
    code, rows = run(tmp_path, disc(2, rd=1.2 * RD))
    assert float(rows[0]["scale_length"]) == pytest.approx(RD, rel=0.03)
    assert ratio(rows, "scale_length") == pytest.approx(1.2, abs=0.03)
    assert code == 1


def test_a_30_percent_thicker_disc_fails_the_height_check(tmp_path):
    code, rows = run(tmp_path, disc(2, z0=1.3 * Z0))
    assert float(rows[0]["scale_height"]) == pytest.approx(Z0, rel=0.03)
    assert ratio(rows, "scale_height") == pytest.approx(1.3, abs=0.04)
    assert code == 1


def test_the_circular_velocity_comes_from_the_accelerations(tmp_path):
    code, rows = run(tmp_path, disc(2, vc_scale=1.08))
    vc_cols = [k for k in rows[0] if k.startswith("vc_")]
    r_mid = np.array([np.mean([float(x) for x in k[3:].split("_")]) for k in vc_cols])
    measured = np.array([float(rows[0][k]) for k in vc_cols])
    # annulus mean of V_c^2 against the law at the annulus centre: within 1 %
    assert measured == pytest.approx(vc_flat(r_mid), rel=0.01)
    assert np.array([float(rows[1][k]) for k in vc_cols]) / measured == pytest.approx(1.08, rel=1e-3)
    assert code == 1


def test_a_bar_of_known_amplitude_is_measured_and_fails(tmp_path):
    code, rows = run(tmp_path, disc(2, bar=0.15))
    assert float(rows[1]["bar_a2"]) == pytest.approx(0.15, abs=0.02)
    assert code == 1


def test_a_ring_fails_the_ring_check(tmp_path):
    pos, vel, acc = disc(2)
    R = np.hypot(pos[:, 0], pos[:, 1])
    # move a third of the stars between 5 and 7 kpc into a ring at 4 kpc
    rng = np.random.default_rng(3)
    pick = np.flatnonzero((R > 5) & (R < 7) & (rng.random(N) < 1 / 3))
    pos[pick, :2] *= (4.0 / R[pick])[:, None]
    code, rows = run(tmp_path, (pos, vel, acc))
    assert float(rows[1]["ring"]) > 0.3
    assert code == 1


def test_the_frame_is_found_for_a_tilted_moving_offset_disc(tmp_path):
    (tmp_path / "plain").mkdir()
    _, plain = run(tmp_path / "plain", disc(2, rd=1.1 * RD))
    (tmp_path / "tilted").mkdir()
    _, tilted = run(tmp_path / "tilted", tilt_and_shift(*disc(2, rd=1.1 * RD)), first=tilt_and_shift(*disc(1)))
    for key in ("scale_length", "scale_height", "bar_a2", "vc_5_6"):
        assert float(tilted[1][key]) == pytest.approx(float(plain[1][key]), rel=0.02, abs=2e-3), key


def test_a_folder_without_snapshots_is_a_clear_error(tmp_path, capsys):
    assert deq.main([str(tmp_path)]) == 2
    assert "at least two snapshots" in capsys.readouterr().err


def test_the_halo_mass_near_the_centre_and_the_discs_radial_drift_are_reported(tmp_path):
    # 10 halo particles of mass 2 at 3 kpc and 10 of mass 5 at 30 kpc from the disc centre;
    # the second snapshot's stars move outward at 12 km/s inside 4 kpc, inward at 7 beyond
    def write_with_halo(k, pos, vel, acc, time):
        u = np.random.default_rng(k).normal(size=(20, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        halo = u * np.r_[np.full(10, 3.0), np.full(10, 30.0)][:, None]
        fields = {2: {"Coordinates": pos, "Velocities": vel, "Acceleration": acc,
                      "Masses": np.full(N, 1.5e-4), "ParticleIDs": np.arange(1, N + 1, dtype=np.uint64)},
                  1: {"Coordinates": halo, "Velocities": np.zeros((20, 3)),
                      "Masses": np.r_[np.full(10, 2.0), np.full(10, 5.0)],
                      "ParticleIDs": np.arange(N + 1, N + 21, dtype=np.uint64)}}
        write_synthetic_snapshot(tmp_path / f"snapshot_{k:03d}.hdf5", n_gas=10, n_dm=20, n_star=0,
                                 fields=fields, time=time, code_units=True)

    write_with_halo(0, *disc(1), time=0.0)
    pos, vel, acc = disc(2)
    R = np.hypot(pos[:, 0], pos[:, 1])
    drift = np.where(R < 4.0, 12.0, -7.0)
    vel[:, :2] += drift[:, None] * pos[:, :2] / R[:, None]
    write_with_halo(1, pos, vel, acc, time=0.35795)
    deq.main([str(tmp_path), "--output", str(tmp_path / "deq")])
    with open(tmp_path / "deq.csv") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        assert float(r["halo_mass_10"]) == pytest.approx(20.0)
    # circular orbits: zero, up to the frame's bulk-velocity estimate from the sampled stars
    assert abs(float(rows[0]["vr_0_2"])) < 0.1 and abs(float(rows[0]["vr_8_10"])) < 0.1
    assert float(rows[1]["vr_0_2"]) == pytest.approx(12.0, abs=0.5)
    assert float(rows[1]["vr_8_10"]) == pytest.approx(-7.0, abs=0.5)
