"""S06 Figure 3 (mpsph.figure3) on a hand-made run with known answers.

The scene, in the disc frame: a heavy rotating star disc in z = 0 (it alone fixes the
centre and the axis: all gas is hot), five recently promoted gas particles with chosen
velocities, one promoted just before the 0.2 h^-1 Gyr window, one long before it, one never
promoted, and unpromoted gas in the disc plane and the halo. The whole scene is tilted,
moved and set moving before it is written, so the numbers only come out right in the disc
frame. Gas masses are powers of two, small against the stars, so the stars' centre and
velocity hold to ~1e-6 (the tolerances); metallicities are powers of two, so the metal
sums are exact fractions.
"""

import csv
from fractions import Fraction as F

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from mpsph import figure3
from mpsph.testing import ring, write_synthetic_snapshot
from mpsph.units import GADGET_UNITS, Units

M0 = 2.0 ** -10          # gas mass unit (code)
T_SNAP_GYR = 0.5         # h^-1 Gyr
TILT = Rotation.from_euler("xz", [35.0, 20.0], degrees=True).as_matrix()
OFFSET, BULK = np.array([40.0, -25.0, 15.0]), np.array([60.0, -30.0, 20.0])  # h^-1 kpc, km/s

# name: (disc-frame position [h^-1 kpc], velocity [km/s], mass / M0, Z, age at T_SNAP [h^-1 Gyr] or None = never)
PROMOTED = {
    "A": ((0, 0, 30), (0, 0, 600), 1, F(1, 32), 0.10),
    "B": ((0, 0, 45), (0, 0, 800), 1, F(1, 32), 0.198),     # just inside the window (0.2025 code time)
    "C": ((0, 5, -40), (0, 0, -1000), 2, F(1, 64), 0.01),
    "D": ((10, 0, 15), (300, 0, 400), 1, F(1, 128), 0.05),   # |v| = 500, |v_z|/|v| = 0.8
    "E": ((0, 0, 10), (0, 0, -200), 1, F(1, 128), 0.0),      # promoted at the snapshot, falling back
}
OLDER = {
    "F": ((0, 0, 70), (0, 0, 5000), 1, F(1, 32), 0.205),     # just outside the window
    "G": ((0, 0, -70), (0, 0, -3000), 1, F(1, 32), None),    # never promoted
    "H": ((20, 0, -25), (0, 0, -100), 1, F(1, 64), 0.44),
}
# By hand from PROMOTED (mass 6 M0): speeds 600, 800, 1000 (×2), 500, 200
WANT = {"n_recent": 5, "m_recent_code": 6 * M0, "v_mean_kms": 4100 / 6, "v_max_kms": 1000.0,
        "vz_over_v_mean": 5.8 / 6, "f_outward": 5 / 6, "f_above": 4 / 6, "f_below": 2 / 6}
# All gas: the slab |z| <= 20 holds D, E and the disc ring (16 × 4 M0 at Z = 1/1024); outside it
# A, B, C, F, G, H and the halo (8 × 2 M0 at Z = 1/64, z = ±60).
Z_SLAB = (F(1, 128) * 2 + F(64, 1024)) / 66        # = 5/4224
Z_OUTSIDE = F(27, 64) / 23                         # (2+2+2+2+2+1+16)/64 over 23 M0
FMET_OUTSIDE = F(27, 32)


def scene_fields(units=GADGET_UNITS, t_gyr=T_SNAP_GYR, promoted=True):
    """The scene in code units of ``units``; promoted=False: nobody was ever promoted."""
    code_time = 1.0 / units.time_in_gyr(1.0)            # code time per h^-1 Gyr
    kms = units.velocity_cm_s / 1e5                      # km/s per code velocity
    gas = []
    for pos, vel, m, z, age in (*PROMOTED.values(), *OLDER.values()):
        last = -1.0 if age is None or not promoted else (t_gyr - age) * code_time
        gas.append((pos, vel, m, float(z), last, 0 if last < 0 else 1))
    disc, _ = ring(16, 12.0)
    halo = np.array([(sx * 30.0, 0.0, sz * 60.0) for sx in (-1, 1) for sz in (-1, 1)] * 2)
    halo[4:, 1] = 30.0
    gas += [(p, (0, 0, 0), 4, 1 / 1024, -1.0, 0) for p in disc]
    gas += [(p, (0, 0, 0), 2, 1 / 64, -1.0, 0) for p in halo]
    pos, vel, mass, z, last, count = (np.array(col, dtype=float) for col in zip(*gas))
    s_in, v_in = ring(40, 3.0, v_rot=150.0)
    s_out, v_out = ring(40, 6.0, v_rot=200.0)
    stars_pos, stars_vel = np.concatenate([s_in, s_out]), np.concatenate([v_in, v_out])
    n = len(mass)
    world = lambda p, v: (p @ TILT.T + OFFSET, (v @ TILT.T + BULK) / kms)  # noqa: E731
    gx, gv = world(pos, vel)
    sx, sv = world(stars_pos, stars_vel)
    return {0: {"Coordinates": gx, "Velocities": gv, "Masses": mass * M0, "Metallicity": z,
                "Density": np.full(n, 1e-6), "InternalEnergy": np.full(n, 1e5 / kms ** 2),
                "LastPromotionTime": last, "PromotionCount": count.astype(np.uint32),
                "SmoothingLength": np.full(n, 8.0)},
            4: {"Coordinates": sx, "Velocities": sv, "Masses": np.full(len(sx), 16.0)}}


def write_run(root, units=GADGET_UNITS, name="F12-0.5"):
    """snapshot_000 at 0.25 h^-1 Gyr (nobody promoted yet), snapshot_001 at 0.5 (the scene)."""
    run = root / name
    for i, (t, promoted) in enumerate(((0.25, False), (T_SNAP_GYR, True))):
        write_synthetic_snapshot(run / f"snapshot_{i:03d}.hdf5", time=t / units.time_in_gyr(1.0), units=units,
                                 code_units=True, n_dm=10, fields=scene_fields(units, t, promoted))
    return run


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_panel(row):
    for col, want in WANT.items():
        assert float(row[col]) == pytest.approx(want, rel=1e-5), col
    assert float(row["z_gas_slab"]) == pytest.approx(float(Z_SLAB), rel=1e-6)
    assert float(row["z_gas_outside"]) == pytest.approx(float(Z_OUTSIDE), rel=1e-6)
    assert float(row["fmet_gas_outside"]) == pytest.approx(float(FMET_OUTSIDE), rel=1e-6)


def test_figure3_command_numbers_png_and_csv(tmp_path, capsys):
    run = write_run(tmp_path)
    out = tmp_path / "f3.png"
    assert figure3.main([str(run), "--times", "0.5", "0.3", "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    err = capsys.readouterr().err
    assert "t = 0.5 h^-1 Gyr: snapshot_001.hdf5" in err and "t = 0.3 h^-1 Gyr: snapshot_000.hdf5" in err
    now, before = read_rows(tmp_path / "f3.csv")
    assert (now["snapshot"], before["snapshot"]) == ("snapshot_001.hdf5", "snapshot_000.hdf5")
    assert float(now["t_gyr"]) == pytest.approx(0.5, rel=1e-9) and now["window_gyr"] == "0.2"
    check_panel(now)
    assert float(now["m_recent_msun_h"]) == pytest.approx(6 * M0 * 1e10, rel=1e-5)
    # 90 % of the promoted mass is reached with B at max(|x|, |z|) = 45 h^-1 kpc: a ±50 panel holding all five
    assert now["extent_kpc_h"] == "50.0" and now["n_in_map"] == "5"
    # no promotions yet: nothing to average, the fallback extent; the gas is the same
    assert before["n_recent"] == "0" and before["v_mean_kms"] == "" and before["f_outward"] == ""
    assert before["extent_kpc_h"] == "200.0"
    assert float(before["z_gas_slab"]) == pytest.approx(float(Z_SLAB), rel=1e-6)


def test_speeds_are_km_s_whatever_the_velocity_unit(tmp_path):
    # U_V = 10 km/s (so the time unit is 10 times shorter): same scene, same km/s and h^-1 Gyr answers
    units = Units(velocity_cm_s=1e6)
    run = write_run(tmp_path, units)
    out = tmp_path / "f3.png"
    figure3.main([str(run), "--times", "0.5", "--extent", "100", "--no-smoothing", "--out", str(out)])
    (row,) = read_rows(tmp_path / "f3.csv")
    check_panel(row)
    assert float(row["t_code"]) == pytest.approx(10 * T_SNAP_GYR / GADGET_UNITS.time_in_gyr(1.0), rel=1e-9)
    assert row["extent_kpc_h"] == "100.0"


def test_window_selection(tmp_path):
    run = write_run(tmp_path)
    out = tmp_path / "f3.png"
    # 0.21 h^-1 Gyr takes in F (promoted 0.205 ago); 0.19 drops B (0.198); 2 takes in H (0.44) but never G
    # (-1: 1.5 code times before the snapshot, 2 h^-1 Gyr = 2.05)
    for window, n, vmax in (("0.21", 6, 5000.0), ("0.19", 4, 1000.0), ("2", 7, 5000.0)):
        figure3.main([str(run), "--times", "0.5", "--window", window, "--out", str(out)])
        (row,) = read_rows(tmp_path / "f3.csv")
        assert (row["n_recent"], float(row["v_max_kms"])) == (str(n), pytest.approx(vmax, rel=1e-5)), window


def test_recently_promoted_bounds():
    last = np.array([-1.0, 0.0, 0.3, 0.49, 0.5, 0.51])
    assert figure3.recently_promoted(last, 0.5, 0.2).tolist() == [False, False, True, True, True, True]
    # a window reaching back past t = -1 still leaves out the never-promoted
    assert figure3.recently_promoted(last, 0.5, 10.0).tolist() == [False, True, True, True, True, True]


def test_outflow_numbers_and_metallicity_split_by_hand():
    pos = np.array([(0, 0, 5.0), (0, 3, -5), (4, 0, 0.0)])
    vel = np.array([(0, 0, 100.0), (0, 0, 300), (-300, 0, 400)])   # in, in (v·r < 0), in; speeds 100, 300, 500
    m = np.array([1.0, 1, 2])
    got = figure3.outflow_numbers(pos, vel, m)
    assert got["v_mean_kms"] == pytest.approx(350.0) and got["v_max_kms"] == 500.0
    assert got["vz_over_v_mean"] == pytest.approx((1 + 1 + 2 * 0.8) / 4)
    assert got["f_outward"] == pytest.approx(0.25)            # only the first: 5 × 100 > 0
    assert (got["f_above"], got["f_below"]) == (pytest.approx(0.25), pytest.approx(0.25))  # z = 0 is neither
    split = figure3.metallicity_split([0.0, 20.0, -20.5, 100.0], [1.0, 1, 2, 4], [0.01, 0.03, 0.02, 0.005])
    assert split["z_gas_slab"] == pytest.approx(0.02)         # |z| = 20 is inside
    assert split["z_gas_outside"] == pytest.approx((0.04 + 0.02) / 6)
    assert split["fmet_gas_outside"] == pytest.approx(0.06 / 0.10)


def test_maps_and_arrow_cells():
    pos = np.array([(1.0, 50.0, 1.0), (1.5, -80.0, 1.2), (-7.0, 0.0, -7.0)])  # y is projected away
    m, z = np.array([1.0, 3.0, 1.0]), np.array([0.01, 0.03, 0.5])
    zmap = figure3.metallicity_map(pos, m, z, 10.0, 10)             # 2 h^-1 kpc pixels, [z, x]
    assert zmap[5, 5] == pytest.approx(0.025) and zmap[1, 1] == pytest.approx(0.5)
    assert np.isnan(zmap).sum() == 98
    x, zc, vx, vz = figure3.cell_velocities(pos, np.array([(100.0, 0, 0), (500, 0, -40), (0, 0, 0)]), m, 10.0, 5)
    # 4 h^-1 kpc cells centred on -8, -4, 0, 4, 8: the first two share the central cell
    assert sorted(zip(x.tolist(), zc.tolist())) == [(-8.0, -8.0), (0.0, 0.0)]
    k = int(np.flatnonzero(x == 0.0)[0])
    assert (vx[k], vz[k]) == (pytest.approx(400.0), pytest.approx(-30.0))


def test_smoothed_map_keeps_mass_and_a_uniform_metallicity():
    q = np.linspace(0, 1, 20001)
    assert np.trapezoid(figure3._cubic_spline_2d(q) * 2 * np.pi * q, q) == pytest.approx(1.0, rel=1e-6)
    pos = np.array([(0.1, 0, 0.3), (3.0, 0, -2.0), (-4.0, 0, 5.0)])
    (mass,) = figure3._smoothed_sums(pos[:1], [2.0], [np.array([1.0])], 10.0, 50)
    assert mass.sum() == pytest.approx(1.0, rel=0.01)          # kernel of 5 pixels' radius, well inside
    zmap = figure3.metallicity_map(pos, [1.0, 2.0, 4.0], [0.02] * 3, 10.0, 50, support=[2.0, 0.1, 6.0])
    assert np.nanmax(np.abs(zmap - 0.02)) < 1e-12
    assert np.isnan(zmap[0, 49])   # the corner (x, z) = (10, -10) is beyond every kernel
    # two metallicities, kernels of 2 h^-1 kpc 3.7 apart: each particle's own pixel has its Z,
    # the pixels between them a mass-weighted mixture
    mixed = figure3.metallicity_map(pos[:2], [1.0, 1.0], [0.01, 0.03], 10.0, 50, support=[2.0, 2.0])
    pixel = lambda x, z: (int((z + 10) / 0.4), int((x + 10) / 0.4))  # noqa: E731
    assert mixed[pixel(0.1, 0.3)] == pytest.approx(0.01) and mixed[pixel(3.0, -2.0)] == pytest.approx(0.03)
    assert 0.012 < mixed[pixel(1.55, -0.85)] < 0.028
    assert np.nanmin(mixed) >= 0.01 - 1e-12 and np.nanmax(mixed) <= 0.03 + 1e-12


def test_auto_extent():
    pos = np.array([(3.0, 500, 0), (0, 0, -7.0), (12.0, 0, 1), (0, 0, 40.0)])
    assert figure3.auto_extent(pos, [1.0, 1, 1, 1]) == 50.0
    assert figure3.auto_extent(pos, [1.0, 1, 8, 0.5]) == 20.0   # 90 % reached at 12
    assert figure3.auto_extent(np.zeros((0, 3)), []) == figure3.FALLBACK_EXTENT_KPC


def test_errors_name_the_folder_and_the_problem(tmp_path):
    with pytest.raises(SystemExit, match="nowhere"):
        figure3.main([str(tmp_path / "nowhere"), "--out", str(tmp_path / "x.png")])
    (tmp_path / "empty").mkdir()
    with pytest.raises(SystemExit, match="empty.*no snapshot"):
        figure3.main([str(tmp_path / "empty"), "--out", str(tmp_path / "x.png")])
    write_synthetic_snapshot(tmp_path / "D12" / "snapshot_000.hdf5", model_fields=False)
    with pytest.raises(SystemExit, match="D12.*snapshot_000.hdf5 has no LastPromotionTime"):
        figure3.main([str(tmp_path / "D12"), "--times", "0.5", "--out", str(tmp_path / "x.png")])
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "x.csv").exists()
    run = write_run(tmp_path)
    with pytest.raises(SystemExit):  # argparse: two extents for three times
        figure3.main([str(run), "--times", "0.3", "0.4", "0.5", "--extent", "10", "20"])
