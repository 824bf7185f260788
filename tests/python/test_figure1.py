"""Figure 1 machinery on synthetic discs with known surface densities and hot fractions."""

import h5py
import numpy as np
import pytest

from mpsph import figure1
from mpsph.analysis import annulus_areas
from mpsph.testing import overwrite_with_code_values, write_synthetic_snapshot

EDGES = np.linspace(0.0, 30.0, 16)  # the default bins, 2 h^-1 kpc wide
MID = 0.5 * (EDGES[1:] + EDGES[:-1])
A_CRIT = 1.0
M_COLD, M_HOT = 2.0, 0.5


def _ring(radius, n, z=0.0):
    ang = 2 * np.pi * np.arange(n) / n  # n even: the ring is point-symmetric
    return np.column_stack([radius * np.cos(ang), radius * np.sin(ang), np.full(n, z)])


def _tilt(theta):
    ct, st = np.cos(theta), np.sin(theta)
    return np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])


def synthetic_disc():
    """Cold rotating rings inside R < 12, hot rings out to R < 26 in the plane and
    hot rings at |z| = 5 (outside the |z| < 2 slab), tilted by 35 degrees, offset and moving.
    Returns arrays plus the expected Σ_cold, Σ_hot, hot fraction per bin and inside 20."""
    n_cold = {k: 40 + 8 * k for k in range(6)}        # bins 0..5 (R < 12)
    n_hot = {k: 12 + 2 * (k % 3) for k in range(13)}  # bins 0..12 (R < 26)
    pos, vel, mass, ent = [], [], [], []
    for k, n in n_cold.items():
        p = _ring(MID[k], n)
        pos.append(p)
        vel.append(np.column_stack([-p[:, 1], p[:, 0], np.zeros(n)]) * 5.0)  # rigid rotation about +z
        mass.append(np.full(n, M_COLD))
        ent.append(np.full(n, 1e-3 * A_CRIT))
    for k, n in n_hot.items():
        for z in (0.0, 5.0, -5.0):
            p = _ring(MID[k], n, z)
            pos.append(p)
            vel.append(np.zeros((n, 3)))
            mass.append(np.full(n, M_HOT))
            ent.append(np.full(n, 1e3 * A_CRIT))
    pos, vel = np.concatenate(pos), np.concatenate(vel)
    rot = _tilt(np.radians(35.0))
    offset, bulk = np.array([40.0, -25.0, 60.0]), np.array([30.0, -10.0, 5.0])
    pos = pos @ rot.T + offset
    vel = vel @ rot.T + bulk
    area = annulus_areas(EDGES)
    sig_cold = np.array([n_cold.get(k, 0) * M_COLD for k in range(15)]) / area
    sig_hot = np.array([n_hot.get(k, 0) * M_HOT for k in range(15)]) / area
    with np.errstate(invalid="ignore"):
        frac = np.where(sig_cold + sig_hot > 0, sig_hot / (sig_cold + sig_hot), np.nan)
    inside = MID < 20
    frac20 = (sig_hot * area)[inside].sum() / ((sig_hot + sig_cold) * area)[inside].sum()
    return (pos, vel, np.concatenate(mass), np.concatenate(ent)), (sig_cold, sig_hot, frac, frac20)


def test_profiles_recover_known_surface_densities_and_hot_fraction():
    (pos, vel, mass, ent), (sig_cold, sig_hot, frac, frac20) = synthetic_disc()
    p = figure1.profiles_from_arrays(pos, vel, mass, ent, A_CRIT, edges=EDGES)
    np.testing.assert_allclose(p.r_mid, MID)
    np.testing.assert_allclose(p.sigma_cold, sig_cold, rtol=1e-12, atol=1e-15)
    # Hot rings at |z| = 5 are outside the disc plane and must not count.
    np.testing.assert_allclose(p.sigma_hot, sig_hot, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(p.hot_fraction, frac, rtol=1e-12)
    assert p.hot_fraction_inside == pytest.approx(frac20, rel=1e-12)
    np.testing.assert_allclose(p.cold_mass_inside, np.cumsum(sig_cold * annulus_areas(EDGES)), rtol=1e-12)
    assert p.cold_mass_inside[-1] == pytest.approx(sum(40 + 8 * k for k in range(6)) * M_COLD, rel=1e-12)


def test_stars_count_as_baryons_in_the_hot_fraction():
    (pos, vel, mass, ent), (sig_cold, sig_hot, _, _) = synthetic_disc()
    # One star of mass 3 at the centre's position in bin 0 (a 4-star cross keeps the symmetry).
    rot = _tilt(np.radians(35.0))
    star = _ring(MID[0], 4) @ rot.T + np.array([40.0, -25.0, 60.0])
    p = figure1.profiles_from_arrays(pos, vel, mass, ent, A_CRIT, pos_stars=star,
                                     vel_stars=np.tile([30.0, -10.0, 5.0], (4, 1)), mass_stars=np.full(4, 3.0),
                                     edges=EDGES)
    area0 = annulus_areas(EDGES)[0]
    hot0, cold0 = sig_hot[0] * area0, sig_cold[0] * area0
    assert p.hot_fraction[0] == pytest.approx(hot0 / (hot0 + cold0 + 12.0), rel=1e-12)


def test_alpha_table_reports_each_run_and_the_spread():
    mk = lambda f: figure1.Profiles(MID, MID, MID, MID, f, 0.92)  # noqa: E731
    text = figure1.alpha_table([("alpha5", mk(0.30)), ("alpha50", mk(0.33)), ("alpha100", mk(0.31))])
    assert "| alpha50 | 0.92 | 1 | 0.3300 | 0.0000 |" in text
    assert "largest relative difference: 0.100" in text


def _write(path, arrays, seed):
    pos, vel, mass, ent = arrays
    snap = write_synthetic_snapshot(path, n_gas=len(pos), n_dm=10, n_star=0, seed=seed)
    # code (h-scaled) values; the file stores them h-free (spec 1.1)
    overwrite_with_code_values(snap.files[0], 0, {"Coordinates": pos, "Velocities": vel, "Masses": mass,
                                                  "Entropy": ent})
    return snap


def test_command_writes_the_png_and_the_table(tmp_path, capsys):
    (pos, vel, mass, ent), (sig_cold, sig_hot, _, frac20) = synthetic_disc()
    snap = _write(tmp_path / "std" / "snapshot_000.hdf5", (pos, vel, mass, ent), 1)
    from mpsph.analysis import a_crit
    a_c = a_crit(units=snap.units, h=snap.hubble)
    # The decoupled run: the same disc with every hot particle's mass in the plane doubled.
    mass2 = mass.copy()
    mass2[ent > 1.0] *= 2.0
    _write(tmp_path / "dec" / "snapshot_000.hdf5", (pos, vel, mass2, ent), 2)
    # Rescale entropies to the snapshot's A_crit so that the split is the one the test intends.
    for d in ("std", "dec"):
        overwrite_with_code_values(tmp_path / d / "snapshot_000.hdf5", 0, {"Entropy": ent * a_c})
    out = tmp_path / "fig1.png"
    assert figure1.main([str(tmp_path / "std" / "snapshot_000.hdf5"), str(tmp_path / "dec" / "snapshot_000.hdf5"),
                         "--out", str(out), "--table", f"again={tmp_path / 'std' / 'snapshot_000.hdf5'}"]) == 0
    assert out.exists() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = capsys.readouterr().out
    assert "| standard | " in text and f"{frac20:.4f}" in text
    std = figure1.snapshot_profiles(figure1.load(tmp_path / "std" / "snapshot_000.hdf5"))
    dec = figure1.snapshot_profiles(figure1.load(tmp_path / "dec" / "snapshot_000.hdf5"))
    np.testing.assert_allclose(std.sigma_cold, sig_cold, rtol=1e-5, atol=1e-12)
    # Non-comoving time in h^-1 Gyr: code time x U_L / U_V (code time = stored time x h).
    assert std.time_gyr == pytest.approx(snap.time * snap.hubble * snap.units.length_cm / snap.units.velocity_cm_s
                                         / 3.15576e16)
    np.testing.assert_allclose(dec.sigma_hot, 2 * sig_hot, rtol=1e-5, atol=1e-12)
    assert dec.hot_fraction_inside > std.hot_fraction_inside
    # A comma-separated list is one run's snapshots, averaged.
    both = f"{tmp_path / 'std' / 'snapshot_000.hdf5'},{tmp_path / 'dec' / 'snapshot_000.hdf5'}"
    assert figure1.main([both, str(tmp_path / "dec" / "snapshot_000.hdf5"), "--out", str(out)]) == 0
    row = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("| standard |")][0]
    assert f"| 2 | {0.5 * (std.hot_fraction_inside + dec.hot_fraction_inside):.4f} |" in row


def test_averaging_snapshots_gives_the_mean_curves_and_the_scatter():
    a = figure1.Profiles(MID, MID * 1.0, MID * 2.0, MID * 0.1, 0.30, 0.90)
    b = figure1.Profiles(MID, MID * 3.0, MID * 4.0, MID * 0.3, 0.40, 0.94)
    m = figure1.average_profiles([a, b])
    assert np.allclose(m.sigma_hot, MID * 2.0) and np.allclose(m.sigma_cold, MID * 3.0)
    assert np.allclose(m.hot_fraction, MID * 0.2)
    assert m.hot_fraction_inside == pytest.approx(0.35) and m.time == pytest.approx(0.92)
    assert m.hot_fraction_inside_scatter == pytest.approx(np.std([0.30, 0.40], ddof=1))
    assert m.n_snapshots == 2
    assert m.cold_mass_inside is None  # not every profile carries it
    a.cold_mass_inside, b.cold_mass_inside = MID * 1.0, MID * 5.0
    assert np.allclose(figure1.average_profiles([a, b]).cold_mass_inside, MID * 3.0)
    with pytest.raises(ValueError):
        figure1.average_profiles([a, figure1.Profiles(MID[:-1], MID[:-1], MID[:-1], MID[:-1], 0.3, 0.9)])
