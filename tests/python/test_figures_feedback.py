"""Figures 2 and 8 (feedback runs) on synthetic snapshots with known answers."""

import numpy as np
import pytest

from mpsph import figure2, figure8
from mpsph.analysis import u_from_temperature
from mpsph.snapshot import load
from mpsph.testing import write_synthetic_snapshot


def _tilt(theta):
    ct, st = np.cos(theta), np.sin(theta)
    return np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])


def outflow_scene():
    """A cold rotating disc of stars in a plane tilted by 40 degrees, offset and
    moving; promoted gas above and below it moving along the axis: 6 away at
    600 km/s (3 up from above, 3 down from below), 2 away at 200, 2 falling
    back at 300; 20 unpromoted gas particles at rest in the disc frame."""
    rng = np.random.default_rng(3)
    ang = rng.uniform(0, 2 * np.pi, 200)
    r = rng.uniform(1, 15, 200)
    stars = np.column_stack([r * np.cos(ang), r * np.sin(ang), np.zeros(200)])
    v_stars = np.column_stack([-stars[:, 1], stars[:, 0], np.zeros(200)]) * 10.0 / r[:, None]
    z = np.array([5.0, 6, 7, -5, -6, -7, 8, -8, 9, -9])
    vz = np.array([600.0, 600, 600, -600, -600, -600, 200, -200, -300, 300])
    gas = np.column_stack([np.full(10, 2.0), np.full(10, 1.0), z])
    v_gas = np.column_stack([np.zeros(10), np.zeros(10), vz])
    still = np.column_stack([rng.uniform(-10, 10, 20), rng.uniform(-10, 10, 20), np.zeros(20)])
    gas = np.concatenate([gas, still])
    v_gas = np.concatenate([v_gas, np.zeros((20, 3))])
    count = np.r_[np.ones(10, np.uint32), np.zeros(20, np.uint32)]
    rot = _tilt(np.radians(40.0))
    offset, bulk = np.array([30.0, -20.0, 10.0]), np.array([50.0, 20.0, -30.0])
    return {"stars": (stars @ rot.T + offset, v_stars @ rot.T + bulk),
            "gas": (gas @ rot.T + offset, v_gas @ rot.T + bulk), "count": count}


def _write_outflow(path):
    sc = outflow_scene()
    pos_g, vel_g = sc["gas"]
    pos_s, vel_s = sc["stars"]
    n = len(pos_g)
    snap = write_synthetic_snapshot(path, fields={
        0: {"Coordinates": pos_g, "Velocities": vel_g, "Masses": np.full(n, 2.0),
            "Density": np.full(n, 1e-6), "InternalEnergy": np.full(n, 1e5), "PromotionCount": sc["count"]},
        4: {"Coordinates": pos_s, "Velocities": vel_s, "Masses": np.full(len(pos_s), 1.0)}}, n_dm=10)
    return snap


def test_outflow_velocities_are_signed_along_the_disc_axis(tmp_path):
    snap = _write_outflow(tmp_path / "F12-x" / "snapshot_008.hdf5")
    o = figure8.outflow_velocities(load(snap.files[0]), "F12-x")
    assert len(o.v_out) == 10
    np.testing.assert_allclose(np.sort(o.v_out), np.sort([600.0] * 6 + [200.0] * 2 + [-300.0] * 2), atol=1e-3)
    assert o.fraction(o.v_out > 500) == pytest.approx(0.6)
    assert o.fraction(o.v_out < 0) == pytest.approx(0.2)
    assert o.promoted_fraction_of_gas == pytest.approx(10 / 30)
    edges, f = figure8.histogram(o, 100.0)
    assert f.sum() == pytest.approx(1.0)
    assert f[np.searchsorted(edges, 600.0, side="right") - 1] == pytest.approx(0.6)


def test_figure8_command_writes_table_and_png(tmp_path, capsys):
    _write_outflow(tmp_path / "F12-x" / "snapshot_008.hdf5")
    out = tmp_path / "fig8.png"
    assert figure8.main([str(tmp_path / "F12-x"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| F12-x |" in text and "| 10 | 0.333 | 0.60 | 0.20 | 600 |" in text
    assert out.stat().st_size > 0


def test_figure8_refuses_runs_without_promotion_fields(tmp_path):
    snap = write_synthetic_snapshot(tmp_path / "D12" / "snapshot_000.hdf5", model_fields=False)
    with pytest.raises(ValueError, match="PromotionCount"):
        figure8.outflow_velocities(load(snap.files[0]), "D12")


def test_promotions_between_pairs_particles_promoted_once_in_the_interval(tmp_path):
    n = 6
    ids = np.arange(1, n + 1, dtype=np.uint64)
    u_cold, u_hot = u_from_temperature(1e4), u_from_temperature(1e6)
    base = {"ParticleIDs": ids, "Masses": np.ones(n), "Coordinates": np.zeros((n, 3)) + np.arange(n)[:, None],
            "Velocities": np.zeros((n, 3))}
    a = write_synthetic_snapshot(tmp_path / "run" / "snapshot_000.hdf5", time=0.1, n_dm=5, n_star=0, fields={0: dict(
        base, Density=np.full(n, 1e-2), InternalEnergy=np.full(n, u_cold),
        PromotionCount=np.array([0, 0, 1, 0, 0, 0], np.uint32),
        LastPromotionTime=np.array([0, 0, 0.05, 0, 0, 0], np.float32))})
    # in (0.1, 0.2]: particle 1 promoted once, particle 3 a second time, particle 4 twice
    # in the interval (not a single before/after pair), particle 5 at 0.1 exactly (earlier interval)
    b = write_synthetic_snapshot(tmp_path / "run" / "snapshot_001.hdf5", time=0.2, n_dm=5, n_star=0, fields={0: dict(
        base, Density=np.array([1e-4, 1e-2, 1e-4, 1e-4, 1e-2, 1e-2]),
        InternalEnergy=np.array([u_hot, u_cold, u_hot, u_hot, u_cold, u_cold]),
        PromotionCount=np.array([1, 0, 2, 2, 1, 0], np.uint32),
        LastPromotionTime=np.array([0.15, 0, 0.18, 0.19, 0.1, 0], np.float32))})
    p = figure2.promotions_between(load(a.files[0]), load(b.files[0]))
    assert len(p.rho_before) == 2  # particles 1 and 3
    np.testing.assert_allclose(p.t_before, 1e4, rtol=1e-5)
    np.testing.assert_allclose(p.t_after, 1e6, rtol=1e-5)
    np.testing.assert_allclose(p.rho_after / p.rho_before, 1e-2, rtol=1e-5)
    out = tmp_path / "fig2.png"
    assert figure2.main([str(tmp_path / "run"), "--out", str(out)]) == 0
    assert out.stat().st_size > 0
