"""S06 Figs 4, 5, 10, 11, 12 (mpsph.figure4/5/10/11/12, mpsph.suite) on synthetic runs
whose answers are fractions of small integers, powers of two or hand-placed radii.

Masses, velocities, potentials and metallicities are chosen so that every
particle is far from the bound/unbound threshold and the metal sums are exact;
each run's snapshots at other times hold different numbers, so that picking the
wrong snapshot changes the CSV.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from mpsph import figure4, figure5, figure10, figure11, figure12, suite
from mpsph.testing import ring, write_synthetic_snapshot

GYR_PER_CODE_TIME = 3.085678e16 / 3.15576e16   # h^-1 Gyr per code time unit (default units)
TIMES_CODE = (0.8, 0.87, 0.95)                   # 0.782, 0.851, 0.929 h^-1 Gyr: 0.85 picks the middle one


def write_params(run_dir, eps_c, n_gas=9000, hubble=0.7):
    run_dir.mkdir(parents=True, exist_ok=True)
    used = {"HubbleParam": str(hubble), "FeedbackOn": "0" if eps_c is None else "1",
            "FeedbackEpsilonC": "0.5" if eps_c is None else str(eps_c)}
    (run_dir / "parameters-usedvalues").write_text("".join(f"{k:<36}{v}\n" for k, v in used.items()))
    (run_dir / "info.txt").write_text(f"# mpsph run: particles: {n_gas} gas {n_gas} halo; modules: gravity\n")


def collapse_fields(scale, k_gas, j_star):
    """8 gas, 4 stars, 20 dark matter particles of mass ``scale`` (total 32 scale); k_gas of the
    gas and j_star of the stars (both even) unbound, moving at ±300 km/s along z in Φ = -10^4
    (½ w² = 4.5e4), so that the centre-of-mass velocity stays 0. Z: unbound gas 1/32, bound
    gas 1/128, stars 1/64."""
    def vel(n, k):
        v = np.zeros((n, 3))
        v[:k, 2] = [300.0 if i % 2 == 0 else -300.0 for i in range(k)]
        return v
    gas = {"Masses": np.full(8, float(scale)), "Velocities": vel(8, k_gas), "Potential": np.full(8, -1e4),
           "Density": np.full(8, 1e-2), "InternalEnergy": np.full(8, 100.0),
           "Metallicity": np.array([1 / 32] * k_gas + [1 / 128] * (8 - k_gas))}
    stars = {"Masses": np.full(4, float(scale)), "InitialMass": np.full(4, float(scale)),
             "Velocities": vel(4, j_star), "Potential": np.full(4, -1e4), "Metallicity": np.full(4, 1 / 64)}
    dm = {"Masses": np.full(20, float(scale)), "Velocities": np.zeros((20, 3)), "Potential": np.full(20, -1e5)}
    return {0: gas, 4: stars, 1: dm}


def make_collapse(root, name, eps_c, scale, k_gas, j_star, n_gas=9000, times=TIMES_CODE, pick=1):
    """A run whose snapshot nearest 0.85 h^-1 Gyr (index ``pick``) has k_gas/j_star unbound;
    the others have a different count."""
    run = root / name
    write_params(run, eps_c, n_gas)
    other = 0 if k_gas >= 4 else 8
    for i, t in enumerate(times):
        k, j = (k_gas, j_star) if i == pick else (other, 0)
        write_synthetic_snapshot(run / f"snapshot_{i:03d}.hdf5", time=t, code_units=True,
                                 fields=collapse_fields(scale, k, j))
    return run


# name: (eps_c, mass scale, unbound gas, unbound stars, initial gas count)
SUITE = {
    "D12": (None, 4.0, 0, 0, 9000),
    "F12-0.1": (0.1, 4.0, 2, 0, 9000),
    "F12-0.5": (0.5, 4.0, 4, 2, 9000),
    "F10-0.5": (0.5, 1 / 32, 6, 0, 9000),
    "F12-0.5-H": (0.5, 4.0, 8, 0, 40000),
    "F10-0.5-H": (0.5, 1 / 32, 2, 2, 40000),
}


def expected_collapse(scale, k, j):
    metals = 3 * k + 16  # ×128/scale: unbound gas 4k, bound gas 8-k, stars 8
    return {"log10_mtot_msun_h": math.log10(32 * scale * 1e10), "munbound_over_mbar": (k + j) / 12,
            "munbound_gas_over_mbar": k / 12, "munbound_gas_over_mgas": k / 8,
            "fmet_unbound_gas": 4 * k / metals, "fmet_stars": 8 / metals, "m_bar": 12 * scale}


@pytest.fixture(scope="module")
def collapse_suite(tmp_path_factory):
    root = tmp_path_factory.mktemp("suite")
    return root, [make_collapse(root, n, *v) for n, v in SUITE.items()]


def read_csv(path, key="label"):
    with Path(path).open(newline="") as f:
        return {r[key]: r for r in csv.DictReader(f)}


def test_runs_are_grouped_by_eps_c_and_resolution(collapse_suite):
    _, runs = collapse_suite
    measured = suite.measure_all(runs, 0.85)
    groups = suite.series(measured)
    assert list(groups) == [(None, False), (0.1, False), (0.5, False), (0.5, True)]
    assert {k: [r.label for r in v] for k, v in groups.items()} == {
        (None, False): ["D12"], (0.1, False): ["F12-0.1"], (0.5, False): ["F10-0.5", "F12-0.5"],
        (0.5, True): ["F10-0.5-H", "F12-0.5-H"]}
    masses = suite.by_mass(measured)
    assert list(masses) == [10.0, 12.1]
    assert [r.label for r in masses[12.1]] == ["D12", "F12-0.1", "F12-0.5", "F12-0.5-H"]
    assert [r.base_label for r in masses[10.0]] == ["F10-0.5", "F10-0.5"]


def test_figure11_csv_at_085_gyr(collapse_suite, tmp_path):
    _, runs = collapse_suite
    out = tmp_path / "f11.png"
    assert figure11.main([str(r) for r in runs] + ["--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = read_csv(tmp_path / "f11.csv")
    assert list(rows) == list(SUITE)
    for name, (eps, scale, k, j, n_gas) in SUITE.items():
        row, want = rows[name], expected_collapse(scale, k, j)
        assert row["snapshot"] == "snapshot_001.hdf5"
        assert float(row["t_gyr"]) == pytest.approx(0.87 * GYR_PER_CODE_TIME, rel=1e-12)
        assert row["eps_c"] == ("" if eps is None else repr(eps))
        assert row["high_res"] == str(int(name.endswith("-H"))) and int(row["n_gas_initial"]) == n_gas
        for col in ("log10_mtot_msun_h", "munbound_over_mbar", "munbound_gas_over_mbar", "munbound_gas_over_mgas",
                    "m_bar"):
            assert float(row[col]) == pytest.approx(want[col], rel=1e-9, abs=1e-12), (name, col)
    assert float(rows["F10-0.5"]["log10_mtot_msun_h"]) == pytest.approx(10.0, abs=1e-9)
    assert float(rows["F10-0.5"]["log10_mbar_msun_h"]) == pytest.approx(math.log10(12 / 32 * 1e10), abs=1e-9)
    # another time picks another snapshot: F12-0.5 then has no unbound mass
    figure11.main([str(runs[2]), "--out", str(tmp_path / "late.png"), "--time", "0.95"])
    late = read_csv(tmp_path / "late.csv")["F12-0.5"]
    assert late["snapshot"] == "snapshot_002.hdf5" and float(late["munbound_over_mbar"]) == 0


def test_figure12_csv_metal_fractions(collapse_suite, tmp_path):
    _, runs = collapse_suite
    out = tmp_path / "f12.png"
    assert figure12.main([str(r) for r in runs] + ["--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    rows = read_csv(tmp_path / "f12.csv")
    for name, (eps, scale, k, j, _) in SUITE.items():
        want = expected_collapse(scale, k, j)
        for col in ("fmet_unbound_gas", "fmet_stars", "log10_mtot_msun_h"):
            assert float(rows[name][col]) == pytest.approx(want[col], rel=1e-9, abs=1e-12), (name, col)
        assert float(rows[name]["m_metals"]) == pytest.approx((3 * k + 16) * scale / 128, rel=1e-9)
    assert float(rows["F12-0.5"]["fmet_unbound_gas"]) == pytest.approx(16 / 28, rel=1e-9)
    assert rows["F12-0.5-H"]["high_res"] == "1"


@pytest.mark.parametrize("module", [figure11, figure12])
def test_folder_without_snapshots_is_an_error_naming_it(tmp_path, module):
    empty = tmp_path / "F11-0.9"
    write_params(empty, 0.9)
    with pytest.raises(SystemExit, match="F11-0.9.*no snapshot"):
        module.main([str(empty), "--out", str(tmp_path / "x.png")])
    with pytest.raises(SystemExit, match="nowhere"):
        module.main([str(tmp_path / "nowhere"), "--out", str(tmp_path / "x.png")])
    assert not (tmp_path / "x.png").exists()


# --- Fig. 10: SFR / M_tot -------------------------------------------------------------------------------

SFR_HEADER = "# time sfr_internal sfr_msun_per_yr stellar_mass_formed stars_spawned\n"


def write_sfr(run, times_code, sfr, formed):
    cols = [np.asarray(a, float).tolist() for a in (times_code, sfr, formed)]
    (run / "sfr.txt").write_text(SFR_HEADER + "".join(f"{t!r} {s / 10.227!r} {s!r} {m!r} 0\n" for t, s, m in zip(*cols)))


def sfr_run(root, name, eps_c, scale, rate, n_gas=9000):
    """One snapshot (total mass 32 scale) and an sfr.txt with rows in the middle of 0.0025 h^-1 Gyr
    steps up to 0.8 h^-1 Gyr: ``rate`` Msun/yr before 0.5 h^-1 Gyr, nothing after."""
    run = make_collapse(root, name, eps_c, scale, 0, 0, n_gas=n_gas, times=(0.5,), pick=0)
    t_gyr = (np.arange(320) + 0.5) * 0.0025
    write_sfr(run, t_gyr / GYR_PER_CODE_TIME, np.where(t_gyr < 0.5, rate, 0.0), np.zeros(len(t_gyr)))
    return run


def test_figure10_normalises_the_binned_sfr_to_the_total_mass(tmp_path):
    runs = [sfr_run(tmp_path, "F12-0.5", 0.5, 4.0, 16.0), sfr_run(tmp_path, "D12", None, 4.0, 64.0),
            sfr_run(tmp_path, "F10-0.5", 0.5, 1 / 32, 0.5)]
    out = tmp_path / "f10.png"
    assert figure10.main([str(r) for r in runs] + ["--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    with (tmp_path / "f10.csv").open() as f:
        rows = list(csv.DictReader(f))
    # panels by mass (10 first), inside a panel D before the eps_c runs; 80 bins of 0.01 each
    assert [r["label"] for r in rows[::80]] == ["F10-0.5", "D12", "F12-0.5"]
    assert len(rows) == 240
    curve = {lab: [r for r in rows if r["label"] == lab] for lab in ("D12", "F12-0.5", "F10-0.5")}
    # per 10^9 h^-1 Msun: D12 64 / 1280, F12-0.5 16 / 1280, F10-0.5 0.5 / 10
    want = {"D12": (64.0, 0.05), "F12-0.5": (16.0, 0.0125), "F10-0.5": (0.5, 0.05)}
    for lab, (rate, norm) in want.items():
        c = curve[lab]
        assert float(c[0]["panel_log10_mtot"]) == (10.0 if lab == "F10-0.5" else 12.1)
        assert [float(r["t_gyr"]) for r in c[:3]] == pytest.approx([0.005, 0.015, 0.025], abs=1e-12)
        # the first bin holds three of its four steps (sfr.txt's first row has no step before it)
        assert float(c[0]["sfr_over_mtot_h_per_gyr"]) == pytest.approx(0.75 * norm, rel=1e-9)
        for r in c[1:50]:
            assert float(r["sfr_msun_per_yr"]) == pytest.approx(rate, rel=1e-9)
            assert float(r["sfr_over_mtot_h_per_gyr"]) == pytest.approx(norm, rel=1e-9)
        assert all(float(r["sfr_over_mtot_h_per_gyr"]) == 0 for r in c[50:])
    assert curve["D12"][0]["eps_c"] == "" and curve["F12-0.5"][0]["eps_c"] == "0.5"


def test_figure10_needs_sfr_and_snapshots(tmp_path):
    run = make_collapse(tmp_path, "F9-0.1", 0.1, 1.0, 0, 0, times=(0.5,), pick=0)
    with pytest.raises(SystemExit, match="F9-0.1: no sfr.txt"):
        figure10.main([str(run), "--out", str(tmp_path / "x.png")])
    empty = tmp_path / "F9-0.9"
    write_params(empty, 0.9)
    with pytest.raises(SystemExit, match="F9-0.9.*no snapshot"):
        figure10.main([str(empty), "--out", str(tmp_path / "x.png")])


# --- Fig. 5: 9000 vs 40000 particles ------------------------------------------------------------------------

def pair_run(root, name, scale, rate, formed_per_code_time):
    """Constant SFR ``rate`` Msun/yr on rows every 0.05 code times from 0 to 1.2 (past 1.0 h^-1 Gyr),
    stellar_mass_formed = formed_per_code_time × t (code mass)."""
    run = make_collapse(root, name, 0.5, scale, 0, 0, n_gas=40000 if name.endswith("-H") else 9000,
                        times=(0.95, 1.02, 1.1), pick=1)
    t = np.arange(25) * 0.05
    write_sfr(run, t, np.full(len(t), rate), formed_per_code_time * t)
    return run


def test_figure5_pairs_runs_by_name_and_compares_them(tmp_path):
    runs = [pair_run(tmp_path, "F10-0.5-H", 1 / 32, 0.25, 2.0**-7),
            pair_run(tmp_path, "F12-0.5", 4.0, 4.0, 0.25),
            pair_run(tmp_path, "F10-0.5", 1 / 32, 0.5, 2.0**-6), pair_run(tmp_path, "F12-0.5-H", 4.0, 6.0, 0.5)]
    out = tmp_path / "f5.png"
    assert figure5.main([str(r) for r in runs] + ["--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    rows = read_csv(tmp_path / "f5.csv", "pair")  # keyed by the pair's 9000-particle name
    assert list(rows) == ["F12-0.5", "F10-0.5"]  # by decreasing mass
    assert rows["F12-0.5"]["label_40000"] == "F12-0.5-H" and rows["F10-0.5"]["label_40000"] == "F10-0.5-H"
    t_end = 1.0 / GYR_PER_CODE_TIME  # code time of 1.0 h^-1 Gyr
    msun = 1e10 / 0.7
    want = {"F12-0.5": (4.0, 6.0, 0.25, 0.5), "F10-0.5": (0.5, 0.25, 2.0**-6, 2.0**-7)}
    for pair, (s_lo, s_hi, f_lo, f_hi) in want.items():
        r = rows[pair]
        assert float(r["mean_sfr_9000_msun_per_yr"]) == pytest.approx(s_lo, rel=1e-12)
        assert float(r["mean_sfr_40000_msun_per_yr"]) == pytest.approx(s_hi, rel=1e-12)
        assert float(r["mean_sfr_ratio"]) == pytest.approx(s_hi / s_lo, rel=1e-12)
        assert float(r["mstar_formed_9000_msun"]) == pytest.approx(f_lo * t_end * msun, rel=1e-12)
        assert float(r["mstar_formed_40000_msun"]) == pytest.approx(f_hi * t_end * msun, rel=1e-12)
        assert float(r["mstar_formed_ratio"]) == pytest.approx(f_hi / f_lo, rel=1e-12)
        assert r["mstar_source_9000"] == "stellar_mass_formed" and r["covered_40000"] == "1"
    assert float(rows["F12-0.5"]["mean_sfr_ratio"]) == 1.5 and float(rows["F12-0.5"]["mstar_formed_ratio"]) == 2


def test_figure5_run_without_its_twin_is_an_error_naming_it(tmp_path):
    lonely = pair_run(tmp_path, "F9-0.5-H", 1 / 32, 0.1, 0.001)
    with pytest.raises(SystemExit, match="F9-0.5-H: no run named F9-0.5 "):
        figure5.main([str(lonely), "--out", str(tmp_path / "x.png")])
    low = pair_run(tmp_path, "F10-0.5", 1 / 32, 0.1, 0.001)
    with pytest.raises(SystemExit, match="F10-0.5: no run named F10-0.5-H"):
        figure5.main([str(low), "--out", str(tmp_path / "x.png")])
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "x.csv").exists()


# --- Fig. 4: face-on maps ---------------------------------------------------------------------------------

def disc_scene(hot_radii=(100.0, 250.0, 500.0)):
    """Disc-frame particles (h^-1 kpc, code masses). Stars: 4 × 2 at R = 2, 8 × 1 at R = 5. Cold gas:
    8 × 1 at R = 10, 8 × 1 at R = 15, 4 × 2 at R = 40. Hot gas: 4 × 1 at R = hot_radii[0], 4 × 1 at
    R = hot_radii[1] with z = ±50 (pairs through the centre), 4 × 2 at R = hot_radii[2] (outside a
    ±300 map whatever its orientation: 500 > 300 √2). Everything point-symmetric about the origin."""
    stars = [ring(4, 2.0, v_rot=100.0), ring(8, 5.0, v_rot=120.0)]
    cold = [ring(8, 10.0, v_rot=150.0), ring(8, 15.0, v_rot=150.0), ring(4, 40.0, v_rot=150.0)]
    hot = [ring(4, hot_radii[0]), ring(4, hot_radii[1], z=[50.0, 50.0, -50.0, -50.0]), ring(4, hot_radii[2])]
    cat = lambda rings, k: np.concatenate([r[k] for r in rings])  # noqa: E731
    return {"stars": (cat(stars, 0), cat(stars, 1), np.r_[np.full(4, 2.0), np.ones(8)]),
            "cold": (cat(cold, 0), cat(cold, 1), np.r_[np.ones(16), np.full(4, 2.0)]),
            "hot": (cat(hot, 0), cat(hot, 1), np.r_[np.ones(8), np.full(4, 2.0)])}


def tilted_fields(scene):
    """The scene tilted by 50 degrees about x then 30 about z, moved to (60, -40, 25) h^-1 kpc and set
    moving at (30, -20, 10) km/s; hot gas A >> A_crit, cold gas A << A_crit."""
    cx, sx, cz, sz = np.cos(np.radians(50)), np.sin(np.radians(50)), np.cos(np.radians(30)), np.sin(np.radians(30))
    rot = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    offset, bulk = np.array([60.0, -40.0, 25.0]), np.array([30.0, -20.0, 10.0])
    move = lambda p, v: (p @ rot.T + offset, v @ rot.T + bulk)  # noqa: E731
    (pc, vc), (ph, vh), (ps, vs) = (move(*scene[k][:2]) for k in ("cold", "hot", "stars"))
    n_c, n_h = len(pc), len(ph)
    gas = {"Coordinates": np.concatenate([pc, ph]), "Velocities": np.concatenate([vc, vh]),
           "Masses": np.concatenate([scene["cold"][2], scene["hot"][2]]),
           "Density": np.r_[np.full(n_c, 1e-2), np.full(n_h, 1e-5)],
           "InternalEnergy": np.r_[np.full(n_c, 100.0), np.full(n_h, 1e5)]}
    stars = {"Coordinates": ps, "Velocities": vs, "Masses": scene["stars"][2], "InitialMass": scene["stars"][2]}
    dm_pos = np.array([[1000.0, 0, 0], [-1000, 0, 0], [0, 1000, 0], [0, -1000, 0], [0, 0, 1000], [0, 0, -1000]])
    dm = {"Coordinates": dm_pos + offset, "Velocities": np.tile(bulk, (6, 1)), "Masses": np.full(6, 10.0)}
    return {0: gas, 4: stars, 1: dm}


def test_figure4_maps_in_the_disc_frame_mass_and_enclosing_radii(tmp_path):
    run = tmp_path / "F12-0.5"
    write_params(run, 0.5)
    # 0.9 and 1.2273 code times = 0.880 and 1.200 h^-1 Gyr; the earlier one has its hot gas elsewhere
    write_synthetic_snapshot(run / "snapshot_000.hdf5", time=0.9, code_units=True,
                             fields=tilted_fields(disc_scene((30.0, 60.0, 90.0))))
    write_synthetic_snapshot(run / "snapshot_001.hdf5", time=1.2 / GYR_PER_CODE_TIME, code_units=True,
                             fields=tilted_fields(disc_scene()))
    out = tmp_path / "f4.png"
    assert figure4.main([str(run), "--out", str(out), "--pixels", "3"]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    rows = read_csv(tmp_path / "f4.csv", "component")
    assert list(rows) == ["hot gas", "cold gas", "stars"]
    assert all(r["snapshot"] == "snapshot_001.hdf5" and r["extent_kpc_h"] == "300.0" for r in rows.values())
    # component: (mass in map, total, r50/r90 of the projected mass in the map, r50/r90 in 3-D of all of it)
    want = {"hot gas": (8, 16, 100, 250, math.hypot(250, 50), 500), "cold gas": (24, 24, 15, 40, 15, 40),
            "stars": (16, 16, 2, 5, 2, 5)}
    cols = ("m_map_code", "m_total_code", "r50_map_kpc_h", "r90_map_kpc_h", "r50_all_kpc_h", "r90_all_kpc_h")
    for comp, values in want.items():
        for col, v in zip(cols, values):
            assert float(rows[comp][col]) == pytest.approx(v, rel=1e-6), (comp, col)  # float32 positions
    assert float(rows["stars"]["m_map_msun_h"]) == pytest.approx(16e10, rel=1e-9)
    # 3 pixels of 200 h^-1 kpc: the central one holds all stars (R <= 5) and all cold gas (R <= 40);
    # 16 × 10^10 h^-1 Msun over (2 × 10^5 h^-1 pc)^2 = 4 h Msun/pc^2
    assert float(rows["stars"]["sigma_max_h_msun_pc2"]) == pytest.approx(4.0, rel=1e-9)
    assert float(rows["cold gas"]["sigma_max_h_msun_pc2"]) == pytest.approx(6.0, rel=1e-9)
    # the hot split is table1's: same hot mass as Fractions.m_gas_hot
    assert suite.measure(run, 1.2).result.fractions.m_gas_hot == pytest.approx(16, rel=1e-9)
    # a smaller map and star map
    figure4.main([str(run), "--out", str(tmp_path / "small.png"), "--extent", "200", "--star-extent", "4"])
    small = read_csv(tmp_path / "small.csv", "component")
    assert float(small["hot gas"]["m_map_code"]) == pytest.approx(4, rel=1e-9)   # R = 100 only
    assert float(small["stars"]["m_map_code"]) == pytest.approx(8, rel=1e-9)     # R = 2 only
    assert float(small["stars"]["r90_all_kpc_h"]) == pytest.approx(5, rel=1e-9)


def test_figure4_map_sums_to_the_mass_in_it(tmp_path):
    comp = figure4.Component("x", np.array([[10.0, -20, 3], [-250, 100, 0], [299, 299, 0], [301, 0, 0]]),
                             np.array([1.0, 2.0, 4.0, 8.0]))
    from mpsph.units import GADGET_UNITS
    sigma, inside = figure4.surface_density(comp, 300.0, 60, GADGET_UNITS)
    assert inside.tolist() == [True, True, True, False]
    pixel_pc2 = (600e3 / 60) ** 2
    assert sigma.sum() * pixel_pc2 == pytest.approx(7e10, rel=1e-12)
    assert sigma[(-20 + 300) // 10, (10 + 300) // 10] == pytest.approx(1e10 / pixel_pc2, rel=1e-12)  # [y, x]
    assert figure4.enclosing_radius([3.0, 1.0, 2.0], [1.0, 1.0, 2.0], 0.5) == 2.0
    assert figure4.enclosing_radius([3.0, 1.0, 2.0], [1.0, 1.0, 2.0], 0.25) == 1.0
    assert figure4.enclosing_radius([], [], 0.5) is None


def test_figure4_folder_without_snapshots_is_an_error_naming_it(tmp_path):
    empty = tmp_path / "D12"
    write_params(empty, None)
    with pytest.raises(SystemExit, match="D12.*no snapshot"):
        figure4.main([str(empty), "--out", str(tmp_path / "x.png")])
