"""S06 Fig. 13 and the section-4 numbers (mpsph.kennicutt) on synthetic runs with known answers.

The gas disc is an exponential (R_d = 8 h^-1 kpc, truncated at 30) sampled at
the mass quantiles, in antipodal pairs (so the centre, momentum and disc axis
are exact), with a StarFormationRate field that makes the local Σ_SFR follow
the K98 law. Its annulus averages have a closed form (∫ e^(-R/s) R dR), so the
measured Σ_gas and Σ_SFR are checked against numbers computed without the
module; the quantile sampling leaves at most one pair per annulus edge off,
< 0.5 % here (tolerance 1 %). Everything else (stars with chosen birth times,
wind particles with chosen velocities, gas moved out of the disc or heated)
is placed by hand with antipodal partners, so the answers are sums of a few
masses.
"""

import csv
import math
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from mpsph import kennicutt
from mpsph.testing import write_synthetic_snapshot
from mpsph.units import GADGET_UNITS

REPO = Path(__file__).resolve().parents[2]
H = 0.7
GYR_PER_CODE_TIME = 3.085678e16 / 3.15576e16      # h^-1 Gyr per code time unit
YR_S = 3.155e7                                    # the code's year (StarFormationRate, sfr.txt)
MYR_CODE = 1e6 * YR_S * H / 3.085678e16           # one physical Myr in code time (h = 0.7)
RD, RMAX, N_PAIRS, M_DISC = 8.0, 30.0, 6000, 1.2  # h^-1 kpc, pairs, code mass
NORM = 1 - (1 + RMAX / RD) * math.exp(-RMAX / RD)
SIGMA0_PC = M_DISC / (2 * math.pi * RD**2 * NORM) * 1e4 * H  # central Σ, physical Msun/pc^2
M_GAS = M_DISC / (2 * N_PAIRS)
EDGES = np.arange(0.0, 30.1, 2.0)
COLD, HOT = (1e-2, 100.0), (1e-5, 1e5)            # (Density, InternalEnergy): A far below / above A_crit


def code_time(t_gyr):
    return t_gyr / GYR_PER_CODE_TIME


def disc_particles():
    """Positions, velocities (200 km/s rotation), radii; pair j = particles j and j + N_PAIRS."""
    r = np.linspace(0, RMAX, 300001)
    x = r / RD
    radius = np.interp((np.arange(N_PAIRS) + 0.5) / N_PAIRS, (1 - (1 + x) * np.exp(-x)) / NORM, r)
    phi = np.pi * (3 - math.sqrt(5)) * np.arange(N_PAIRS)
    p = np.column_stack([radius * np.cos(phi), radius * np.sin(phi), 0.05 * (-1.0) ** np.arange(N_PAIRS)])
    v = 200.0 * np.column_stack([-np.sin(phi), np.cos(phi), np.zeros(N_PAIRS)])
    return np.r_[p, -p], np.r_[v, -v], np.r_[radius, radius]


def k98_sfr_field(radius, mass):
    """Msun/yr per particle so that Σ_SFR = 2.5e-4 Σ_gas^1.4 locally: m × 2.5e-10 Σ_pc^0.4 per year."""
    return mass * 1e10 / H * 2.5e-10 * (SIGMA0_PC * np.exp(-radius / RD)) ** 0.4


def analytic_annuli(edges=EDGES):
    """Annulus averages of the disc: (Σ_gas [Msun/pc^2], Σ_SFR [Msun/yr/kpc^2])."""
    lo, hi = edges[:-1], edges[1:]

    def integral(s):  # ∫_lo^hi e^(-R/s) R dR
        return s**2 * ((1 + lo / s) * np.exp(-lo / s) - (1 + hi / s) * np.exp(-hi / s))

    return (SIGMA0_PC * 2 * integral(RD) / (hi**2 - lo**2),
            2.5e-4 * SIGMA0_PC**1.4 * 2 * integral(RD / 1.4) / (hi**2 - lo**2))


def pairs(points, vel=None):
    """Each point and its antipode, velocities likewise (point-symmetric, no net momentum)."""
    p = np.asarray(points, float)
    v = np.zeros_like(p) if vel is None else np.asarray(vel, float)
    return np.r_[p, -p], np.r_[v, -v]


def gas_fields(pos, vel, mass, hot, z_metal, potential, sfr):
    rho_u = np.where(np.asarray(hot)[:, None], HOT, COLD)
    return {"Coordinates": pos, "Velocities": vel, "Masses": mass, "Density": rho_u[:, 0],
            "InternalEnergy": rho_u[:, 1], "Metallicity": z_metal, "Potential": potential, "StarFormationRate": sfr}


DM = {"Coordinates": np.array([[1000.0, 0, 0], [-1000, 0, 0]]), "Velocities": np.zeros((2, 3)),
      "Masses": np.full(2, 10.0), "Potential": np.full(2, -1e5)}


def tilt(fields, angle_x=50.0, angle_z=30.0, offset=(60.0, -40.0, 25.0), bulk=(30.0, -20.0, 10.0)):
    """Every type rotated by angle_x about x then angle_z about z, moved and set moving."""
    cx, sx = math.cos(math.radians(angle_x)), math.sin(math.radians(angle_x))
    cz, sz = math.cos(math.radians(angle_z)), math.sin(math.radians(angle_z))
    rot = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    out = {}
    for t, d in fields.items():
        out[t] = dict(d, Coordinates=d["Coordinates"] @ rot.T + offset, Velocities=d["Velocities"] @ rot.T + bulk)
    return out


def write_used(run, efficiency=0.01):
    run.mkdir(parents=True, exist_ok=True)
    (run / "parameters-usedvalues").write_text(f"HubbleParam  {H}\nStarFormationOn  1\n"
                                               f"StarFormationEfficiency  {efficiency}\n")


# --- Fig. 13 on the analytic disc --------------------------------------------------------------------

STAR_AGES_MYR = (10.0, 49.0, 51.0, 200.0)
STAR_RADII = (5.0, 5.0, 13.0, 13.0)             # annuli [4, 6] and [12, 14]
STAR_INITIAL = (3e-4, 1e-4, 5e-4, 7e-4)         # code mass; the present Masses are half of it


def disc_snapshot_fields():
    pos, vel, radius = disc_particles()
    n = len(radius)
    mass = np.full(n, M_GAS)
    gas = gas_fields(pos, vel, mass, np.zeros(n, bool), np.zeros(n), np.full(n, -1e5),
                     k98_sfr_field(radius, mass))
    t = code_time(0.5)
    spos, _ = pairs([(r * math.cos(a), r * math.sin(a), 0.0) for r, a in zip(STAR_RADII, (0.3, 1.9, 0.7, 2.5))])
    initial = np.r_[STAR_INITIAL, STAR_INITIAL]
    stars = {"Coordinates": spos, "Velocities": np.zeros((8, 3)), "Masses": initial / 2, "InitialMass": initial,
             "Metallicity": np.zeros(8), "Potential": np.full(8, -1e5),
             "StellarFormationTime": t - MYR_CODE * np.r_[STAR_AGES_MYR, STAR_AGES_MYR]}
    return {0: gas, 4: stars, 1: DM}


def disc_run(root, name="disc", tilted=False, with_sfr=True):
    run = root / name
    write_used(run)
    fields = disc_snapshot_fields()
    path = run / "snapshot_000.hdf5"
    write_synthetic_snapshot(path, time=code_time(0.5), code_units=True, fields=tilt(fields) if tilted else fields)
    if not with_sfr:  # as written by a run without star formation
        with h5py.File(path, "r+") as f:
            del f["PartType0/StarFormationRate"]
    return run


def test_sigma_gas_and_sfr_of_an_exponential_disc_match_the_closed_form(tmp_path):
    run = kennicutt.measure_times(disc_run(tmp_path), (0.5,))
    a = run.times[0][1].annuli
    np.testing.assert_allclose(a.edges, EDGES)
    np.testing.assert_allclose(a.area_kpc2, np.pi * (EDGES[1:] ** 2 - EDGES[:-1] ** 2) / H**2, rtol=1e-12)
    sigma_gas, sigma_sfr = analytic_annuli()
    np.testing.assert_allclose(a.sigma_gas, sigma_gas, rtol=0.01)
    np.testing.assert_allclose(a.sigma_sfr("instantaneous"), sigma_sfr, rtol=0.01)
    # the whole disc is inside 30 h^-1 kpc: the annuli hold all its mass
    assert a.m_gas_msun.sum() == pytest.approx(M_DISC * 1e10 / H, rel=1e-6)
    assert a.sfr["instantaneous"].sum() == pytest.approx(
        k98_sfr_field(disc_particles()[2], np.full(2 * N_PAIRS, M_GAS)).sum(), rel=1e-6)


def test_a_tilted_moving_disc_comes_out_face_on_with_the_same_annuli(tmp_path):
    flat = kennicutt.measure_times(disc_run(tmp_path), (0.5,)).times[0][1].annuli
    tilted = kennicutt.measure_times(disc_run(tmp_path, "tilted", tilted=True), (0.5,)).times[0][1].annuli
    np.testing.assert_allclose(tilted.sigma_gas, flat.sigma_gas, rtol=1e-6)
    for est in kennicutt.ESTIMATORS:
        np.testing.assert_allclose(tilted.sigma_sfr(est), flat.sigma_sfr(est), rtol=1e-6)
    np.testing.assert_allclose(tilted.sigma_gas, analytic_annuli()[0], rtol=0.01)


def recent_expected(window_myr):
    """Σ_SFR of the stars born within window_myr, annuli [4, 6] and [12, 14], by hand (Msun/yr/kpc^2)."""
    out = {}
    for lo, hi in ((4, 6), (12, 14)):
        m = sum(2 * mi for mi, age, r in zip(STAR_INITIAL, STAR_AGES_MYR, STAR_RADII)
                if age < window_myr and lo < r < hi)
        out[lo] = m * 1e10 / H / (window_myr * 1e6) / (math.pi * (hi**2 - lo**2) / H**2)
    return out


@pytest.mark.parametrize("window", [50.0, 100.0])
def test_recent_estimator_counts_initial_mass_born_inside_the_window(tmp_path, window):
    settings = kennicutt.Settings(recent_myr=window)
    a = kennicutt.measure_times(disc_run(tmp_path), (0.5,), settings).times[0][1].annuli
    recent = a.sigma_sfr("recent")
    want = recent_expected(window)
    assert recent[2] == pytest.approx(want[4], rel=1e-6) and want[4] > 0
    assert recent[6] == pytest.approx(want[12], rel=1e-6)
    assert (want[12] > 0) == (window == 100.0)                   # the 51 Myr old pair
    assert np.all(np.delete(recent, [2, 6]) == 0)


def test_recent_rates_window_is_cut_at_the_start_of_the_run():
    rates, span = kennicutt.recent_star_rates([0.005, 0.02], [1.0, 1.0], 0.01, 0.0358, 0.0, GADGET_UNITS)
    assert span == 0.01
    assert rates.tolist() == pytest.approx([1.0 / 0.01 * 10.22466, 0.0], rel=1e-5)  # 0.02 is after t_now
    rates, span = kennicutt.recent_star_rates([0.0], [1.0], 0.0, 0.0358, 0.0, GADGET_UNITS)
    assert span == 0.0 and np.isnan(rates).all()


def test_unit_conversions_against_hand_numbers():
    # 1 code mass per (h^-1 kpc)^2 = 1e10/h Msun per (1e3/h pc)^2 = 1e4 h = 7000 Msun/pc^2 (physics.md §9)
    assert kennicutt.sigma_gas_msun_pc2(1.0, GADGET_UNITS, H) == pytest.approx(7000.0, rel=1e-12)
    # 1e10 Msun per 3.085678e16 s / 3.155e7 s = 10.2247 Msun/yr (physics.md: 10.227 with the Julian year)
    assert kennicutt.msun_per_yr(GADGET_UNITS) == pytest.approx(1e10 * 3.155e7 / 3.085678e16, rel=1e-12)
    assert kennicutt.msun_per_yr(GADGET_UNITS) == pytest.approx(10.227, rel=5e-4)
    assert kennicutt.recent_window_code(50.0, GADGET_UNITS, H) == pytest.approx(50e6 * 3.155e7 * 0.7 / 3.085678e16)
    assert kennicutt.k98(100.0) == pytest.approx(2.5e-4 * 100**1.4, rel=1e-12)
    assert kennicutt.k98(100.0) == pytest.approx(0.15774, rel=1e-4)


def test_empty_annuli_are_not_plotted_and_say_why():
    a = kennicutt.Annuli(edges=np.arange(5.0), area_kpc2=np.ones(4), m_gas_msun=np.array([1.0, 1.0, 0.0, 1.0]),
                         sigma_gas=np.array([10.0, 100.0, 0.0, 1.0]),
                         sfr={"instantaneous": np.array([1e-3, 0.0, 0.0, np.nan]), "recent": None})
    with np.errstate(all="raise"):
        lg, ls, notes = kennicutt.plotted_points(a, "instantaneous")
        _, ls_recent, notes_recent = kennicutt.plotted_points(a, "recent")
    assert lg[:2].tolist() == [1.0, 2.0] and np.isnan(lg[2]) and lg[3] == 0.0
    assert ls[0] == pytest.approx(-3.0) and np.isnan(ls[1:]).all() and np.isnan(ls_recent).all()
    assert notes == ["", "no star formation (Σ_SFR = 0): not plotted", "no gas: not plotted",
                     "SFR not measurable: not plotted"]
    assert notes_recent[0] == "SFR not measurable: not plotted"


# --- section 4: disc gas, hot metals, wind ---------------------------------------------------------------

TIMES = (0.5, 1.0, 1.5)
M_WIND = 4e-4
WIND_PAIRS = [(19.5, 0, 0), (0, 19.5, 0), (0, 0, 19.5)]     # v_r = +300 km/s, unbound (Φ = -1e4)
FAST_PAIR = [(0, 25.0, 0)]                                  # v_r = +500, outside the shell, unbound
INFLOW_PAIR = [(20.5 / math.sqrt(2), 0, 20.5 / math.sqrt(2))]  # v_r = -200 in the shell, bound (Φ = -1e5)
HALO_PAIR = [(50.0, 0, 0)]                                  # at rest, bound
RUNAWAY_PAIR = [(40.0, 0, 0)]                               # cold, v_r = +400, unbound, Z = 1/16
STAR_POINTS = [(5.0, 0, 0), (0, 5.0, 0), (0, 0, 0.5)]      # InitialMass 4e-4, Masses 2e-4, Z = 1/64


def radial(points, speed):
    p = np.asarray(points, float)
    return pairs(p, speed * p / np.linalg.norm(p, axis=1)[:, None])


def galaxy_fields(k, all_hot=False):
    """Snapshot k (0: initial). Disc pairs j with j % 20 < k heated (hot), j % 20 >= 20 - k lifted to
    |z| = 5: the cold disc keeps 1 - 2k/20 of its gas. From k = 1 on, wind, inflow, fast and runaway
    pairs and six stars; the halo pair always."""
    pos, vel, radius = disc_particles()
    n = len(radius)
    j = np.arange(n) % N_PAIRS % 20
    heated, lifted = (j < k) | all_hot, j >= 20 - k
    pos[lifted, 2] = 5.0 * np.sign(pos[lifted, 2])
    mass = np.full(n, M_GAS)
    sfr = np.where(heated, 0.0, k98_sfr_field(radius, mass))
    groups = [(pos, vel, mass, heated, np.zeros(n), np.full(n, -1e5), sfr)]

    def group(points, speed, z, phi, hot=True):
        p, v = radial(points, speed) if speed else pairs(points)
        m = len(p)
        groups.append((p, v, np.full(m, M_WIND), np.full(m, hot), np.full(m, z), np.full(m, phi), np.zeros(m)))

    group(HALO_PAIR, 0.0, 1 / 64, -1e5)
    fields = {1: DM}
    if k:
        group(WIND_PAIRS, 300.0, 1 / 32, -1e4)
        group(FAST_PAIR, 500.0, 1 / 32, -1e4)
        group(INFLOW_PAIR, -200.0, 0.0, -1e5)
        group(RUNAWAY_PAIR, 400.0, 1 / 16, -1e4, hot=False)
        spos, _ = pairs(STAR_POINTS)
        fields[4] = {"Coordinates": spos, "Velocities": np.zeros((6, 3)), "Masses": np.full(6, 2e-4),
                     "InitialMass": np.full(6, 4e-4), "Metallicity": np.full(6, 1 / 64),
                     "Potential": np.full(6, -1e5), "StellarFormationTime": np.full(6, code_time(TIMES[k - 1]) - 0.01)}
    fields[0] = gas_fields(*(np.concatenate(g) for g in zip(*groups)))
    return fields


def galaxy_run(root, name="MW-0.01", sfr_log=True, efficiency=0.01):
    run = root / name
    write_used(run, efficiency)
    for k, t in enumerate((0.0, *TIMES)):
        write_synthetic_snapshot(run / f"snapshot_{k:03d}.hdf5", time=code_time(t), code_units=True, n_star=0,
                                 fields=galaxy_fields(k))
    if sfr_log:  # 2 Msun/yr throughout
        t = np.linspace(0.0, code_time(1.6), 161)
        (run / "sfr.txt").write_text("time sfr_internal sfr_msun_per_yr stellar_mass_formed stars_spawned\n" + "".join(
            f"{x!r} {2 / 10.22466!r} 2.0 {x * 2 / 10.22466!r} 0\n" for x in t.tolist()))
    return run


def read_csv(path):
    return list(csv.DictReader(Path(path).read_text().splitlines()))


@pytest.fixture(scope="module")
def galaxy(tmp_path_factory):
    root = tmp_path_factory.mktemp("galaxy")
    out = root / "out" / "k13"
    out.parent.mkdir()
    run = galaxy_run(root)
    assert kennicutt.main([str(run), "--out", str(out)]) == 0
    return run, out


def test_disc_fraction_counts_cold_gas_left_in_the_disc(galaxy):
    rows = read_csv(galaxy[1].with_name("k13_s06.csv"))
    assert [r["snapshot"] for r in rows] == ["snapshot_001.hdf5", "snapshot_002.hdf5", "snapshot_003.hdf5"]
    assert {r["initial_snapshot"] for r in rows} == {"snapshot_000.hdf5"}
    assert [float(r["disc_fraction"]) for r in rows] == pytest.approx([0.9, 0.8, 0.7], rel=1e-6)
    assert float(rows[0]["m_disc_initial_msun"]) == pytest.approx(M_DISC * 1e10 / H, rel=1e-6)
    assert [float(r["s06_disc_fraction"]) for r in rows] == [0.81, 0.67, 0.54]
    # a thicker disc slab takes the lifted gas (|z| = 5) back in: only the heated gas has left
    kennicutt.main([str(galaxy[0]), "--out", str(galaxy[1].with_name("thick.png")), "--disc-zmax", "6",
                    "--times", "1.5"])
    (thick,) = read_csv(galaxy[1].with_name("thick_s06.csv"))
    assert float(thick["disc_fraction"]) == pytest.approx(0.85, rel=1e-6)


def test_hot_metals_their_unbound_share_and_the_wind(galaxy):
    final = read_csv(galaxy[1].with_name("k13_s06.csv"))[2]
    hot_metals = {"wind": 6 * M_WIND / 32, "fast": 2 * M_WIND / 32, "halo": 2 * M_WIND / 64}
    metals = sum(hot_metals.values()) + 2 * M_WIND / 16 + 6 * 2e-4 / 64   # + runaway cold gas + stars
    assert float(final["fmet_hot"]) == pytest.approx(sum(hot_metals.values()) / metals, rel=1e-6)
    assert float(final["hot_metals_unbound_fraction"]) == pytest.approx(
        (hot_metals["wind"] + hot_metals["fast"]) / sum(hot_metals.values()), rel=1e-6)
    m_hot = 3 / 20 * M_DISC + 12 * M_WIND                          # heated disc gas, wind, fast, inflow, halo
    assert float(final["hot_unbound_fraction"]) == pytest.approx(8 * M_WIND / m_hot, rel=1e-6)  # not the runaway
    assert float(final["m_hot_unbound_msun"]) == pytest.approx(8 * M_WIND * 1e10 / H, rel=1e-6)
    # flux through r = 20 ± 1: the six wind particles only, Σ m v_r / Δ in Msun/yr
    flux = 6 * M_WIND * 300.0 / 2.0 * 1.989e43 * 1e5 * YR_S / (3.085678e21 * 1.989e33)
    assert float(final["wind_flux_msun_yr"]) == pytest.approx(flux, rel=1e-6)
    # S06's estimate: the unbound hot mass (none at t = 0) over the time since
    years = code_time(1.5) * 3.085678e16 / H / YR_S
    assert float(final["wind_unbound_rate_msun_yr"]) == pytest.approx(8 * M_WIND * 1e10 / H / years, rel=1e-6)
    assert float(final["sfr_mean_msun_yr"]) == pytest.approx(2.0, rel=1e-9) and final["sfr_mean_source"] == "sfr.txt"
    pos, _, radius = disc_particles()
    kept = np.arange(2 * N_PAIRS) % N_PAIRS % 20 >= 3             # not heated in snapshot 3
    assert float(final["sfr_now_msun_yr"]) == pytest.approx(
        k98_sfr_field(radius, np.full(len(radius), M_GAS))[kept].sum(), rel=1e-5)
    assert (final["s06_fmet_hot"], final["s06_hot_unbound_fraction"], final["s06_wind_msun_yr"],
            final["s06_sfr_mean_msun_yr"]) == ("0.51", "0.99", "6.0", "2.0")
    assert read_csv(galaxy[1].with_name("k13_s06.csv"))[0]["s06_wind_msun_yr"] == ""  # only at 1.5


def test_without_sfr_log_the_mean_sfr_comes_from_the_stars(tmp_path):
    run = galaxy_run(tmp_path, "nolog", sfr_log=False, efficiency=0.1)
    assert kennicutt.main([str(run), "--out", str(tmp_path / "k.png"), "--times", "1.5"]) == 0
    (row,) = read_csv(tmp_path / "k_s06.csv")
    years = code_time(1.5) * 3.085678e16 / H / YR_S
    assert row["sfr_mean_source"] == "InitialMass"
    assert float(row["sfr_mean_msun_yr"]) == pytest.approx(6 * 4e-4 * 1e10 / H / years, rel=1e-6)
    assert float(row["s06_disc_fraction"]) == 0.11 and row["s06_fmet_hot"] == ""  # c = 0.1: only the disc number


def test_figure13_csv_rows_selection_and_png(galaxy):
    run, out = galaxy
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = out.with_suffix(".csv").read_text().splitlines()
    assert text[0] == ",".join(kennicutt.CSV_COLUMNS)
    rows = read_csv(out.with_suffix(".csv"))
    assert len(rows) == 3 * 15 and {r["estimator"] for r in rows} == {"instantaneous"}
    assert [float(r["t_request_gyr"]) for r in rows[::15]] == [0.5, 1.0, 1.5]
    for r in rows:
        plotted = float(r["sigma_sfr_msun_yr_kpc2"]) > 0
        assert r["plotted"] == str(int(plotted)) and (r["note"] == "") == plotted
        assert float(r["sigma_sfr_k98_msun_yr_kpc2"]) == pytest.approx(
            2.5e-4 * float(r["sigma_gas_msun_pc2"]) ** 1.4, rel=1e-12)
        if plotted:
            assert float(r["log10_sigma_sfr"]) == pytest.approx(math.log10(float(r["sigma_sfr_msun_yr_kpc2"])))
    # Σ m over the annuli = all gas with R < 30 in the disc frame (no |z| cut): disc, and of the hot pairs the
    # wind ones on x, y (R = 19.5) and z (R = 0), inflow (R = 14.5), fast (R = 25); not halo (50), runaway (40)
    final = rows[30:]
    total = sum(float(r["m_gas_msun"]) for r in final)
    assert total == pytest.approx((M_DISC + 10 * M_WIND) * 1e10 / H, rel=1e-6)
    # --gas cold drops the hot gas; --zmax 2 drops what is above the plane (the lifted disc gas too)
    kennicutt.main([str(run), "--out", str(out.with_name("cold.png")), "--gas", "cold", "--times", "1.5"])
    cold = sum(float(r["m_gas_msun"]) for r in read_csv(out.with_name("cold.csv")))
    assert cold == pytest.approx((M_DISC * 17 / 20) * 1e10 / H, rel=1e-6)
    kennicutt.main([str(run), "--out", str(out.with_name("slab.png")), "--zmax", "2", "--times", "1.5"])
    slab = sum(float(r["m_gas_msun"]) for r in read_csv(out.with_name("slab.csv")))
    assert slab == pytest.approx((M_DISC * 17 / 20 + 6 * M_WIND) * 1e10 / H, rel=1e-6)


def test_recent_estimator_is_chosen_and_empty_annuli_noted(galaxy, capsys):
    run, out = galaxy
    assert kennicutt.main([str(run), "--out", str(out.with_name("rec.png")), "--sfr-estimator", "recent",
                           "--times", "1.0"]) == 0
    rows = read_csv(out.with_name("rec.csv"))
    # stars born 0.01 code time (14 Myr) before the snapshot at R = 5 (annulus 2) and R = 0 (annulus 0)
    for r in rows:
        k = int(float(r["r_in_kpc_h"]) // 2)
        assert r["estimator"] == "recent" and r["plotted"] == ("1" if k in (0, 2) else "0")
        if k not in (0, 2):
            assert r["note"] == "no star formation (Σ_SFR = 0): not plotted" and r["log10_sigma_sfr"] == ""
    window_yr = 50e6
    first = rows[2]
    assert float(first["sigma_sfr_msun_yr_kpc2"]) == pytest.approx(
        4 * 4e-4 * 1e10 / H / window_yr / (math.pi * 20 / H**2), rel=1e-6)
    assert first["sigma_sfr_recent_msun_yr_kpc2"] == first["sigma_sfr_msun_yr_kpc2"]
    assert float(first["sigma_sfr_instantaneous_msun_yr_kpc2"]) > 0
    assert "## S06 section 4" in capsys.readouterr().out


# --- errors and the command line ----------------------------------------------------------------------------

def test_python_dash_m_with_an_output_prefix(tmp_path):
    run = disc_run(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(REPO / "scripts"))
    cmd = [sys.executable, "-m", "mpsph.kennicutt", str(run), "--output", str(tmp_path / "k13"), "--times", "0.5"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    for name in ("k13.png", "k13.csv", "k13_s06.csv"):
        assert (tmp_path / name).is_file()
    assert "| disc | 0.01 | 0.5 |" in out.stdout


def test_bad_folders_and_missing_fields_end_with_exit_2_naming_them(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        kennicutt.main([str(tmp_path / "nowhere"), "--out", str(tmp_path / "x.png")])
    assert e.value.code == 2 and f"{tmp_path / 'nowhere'}: not a directory" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SystemExit) as e:
        kennicutt.main([str(empty), "--out", str(tmp_path / "x.png")])
    assert e.value.code == 2 and f"{empty}: no snapshot_NNN.hdf5 or snapdir_NNN" in capsys.readouterr().err
    nosfr = disc_run(tmp_path, "nosfr", with_sfr=False)
    with pytest.raises(SystemExit) as e:
        kennicutt.main([str(nosfr), "--out", str(tmp_path / "x.png"), "--times", "0.5"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and f"{nosfr}: snapshot_000.hdf5: no StarFormationRate in the gas" in err
    assert not (tmp_path / "x.png").exists()
    assert kennicutt.main([str(nosfr), "--out", str(tmp_path / "x.png"), "--times", "0.5",
                           "--sfr-estimator", "recent"]) == 0
    assert read_csv(tmp_path / "x.csv")[0]["sfr_instantaneous_msun_yr"] == ""
    with pytest.raises(SystemExit):
        kennicutt.main([str(nosfr), str(nosfr), "--label", "one"])
    assert "--label given 1 labels for 2 run directories" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        kennicutt.main([str(nosfr), "--annulus", "0"])
    assert "--annulus must be positive" in capsys.readouterr().err


def test_a_run_without_an_initial_cold_disc_gets_no_disc_fraction_and_no_s06_numbers(tmp_path, capsys):
    # a collapse starts as a sphere: no cold disc in snapshot_000 (here: all of it heated)
    run = galaxy_run(tmp_path)
    write_synthetic_snapshot(run / "snapshot_000.hdf5", time=0.0, code_units=True, n_star=0,
                             fields=galaxy_fields(0, all_hot=True))
    out = tmp_path / "k13"
    assert kennicutt.main([str(run), "--out", str(out)]) == 0
    rows = read_csv(out.with_name("k13_s06.csv"))
    assert all(r["disc_fraction"] == "" and r["s06_disc_fraction"] == "" for r in rows)
    assert all(r["s06_fmet_hot"] == "" and r["s06_wind_msun_yr"] == "" for r in rows)
    assert float(rows[-1]["fmet_hot"]) > 0  # the other numbers are still measured
    assert "no initial cold disc" in capsys.readouterr().out
