"""S06 Table 1 (mpsph.table1) on hand-made snapshots whose answers are fractions of small integers.

All masses, velocities, potentials and metallicities are integers or powers of
two, exact in float32, so the sums the code forms are exact and the columns
must match to 1e-12. Each particle sits on a chosen side of a threshold (hot/
cold, bound/unbound) far from it, except the deliberately marginal ones.
"""

import csv
import os
import subprocess
import sys
from fractions import Fraction as F
from pathlib import Path

import numpy as np
import pytest

from mpsph import sfrlog, table1
from mpsph.analysis import unbound_mask
from mpsph.snapcheck import check_snapshot
from mpsph.testing import write_synthetic_snapshot

REPO = Path(__file__).resolve().parents[2]
GAMMA = 5.0 / 3.0
V_CM = np.array([100.0, 0.0, 0.0])  # the system's centre-of-mass velocity, km/s


def independent_a_crit(h=0.7, mu=4.0 / (3.0 + 5.0 * 0.76)):
    """physics.md §1 by hand: (γ-1) u(8e4 K) (0.1 ρ*)^(1-γ) in code units."""
    u = 1.3806e-16 * 8e4 / ((GAMMA - 1.0) * mu * 1.6726e-24) / 1e10  # (km/s)^2
    rho = 7e-27 / (1.989e43 / 3.085678e21**3 * h * h)
    return (GAMMA - 1.0) * u * rho ** (1.0 - GAMMA)


def _u_for_entropy(a, rho):
    return a * rho ** (GAMMA - 1.0) / (GAMMA - 1.0)


# Gas: (mass, phase, Z, w = v - V_CM, Φ). Phase "hot"/"cold" far from A_crit,
# "hot~"/"cold~" at 1.05 / 0.95 A_crit: the first is cold if A_crit were taken
# with h = 1 (×1.61), the second hot with μ_neutral (×0.48).
GAS = [
    (1, "cold", F(1, 64), (0, 300, 0), -40000),   # unbound in both frames
    (2, "hot", F(1, 32), (-200, 0, 0), -10000),   # unbound only in the CoM frame (lab v = (-100, 0, 0))
    (1, "hot", F(1, 16), (100, 0, 0), -10000),    # unbound only in the lab frame (lab v = (200, 0, 0))
    (4, "cold", F(0), (0, 0, 200), -20000),       # ½w² + Φ = 0 exactly: bound
    (1, "hot~", F(1, 128), (10, 0, 0), -100000),
    (1, "cold~", F(1, 128), (0, -10, 0), -100000),
]
# Stars: (mass, Z, w, Φ); InitialMass = 2 × mass, so using it instead of Masses shows.
STARS = [
    (1, F(1, 32), (0, 0, 300), -40000),           # unbound
    (2, F(1, 64), (-10, 0, 0), -100000),
]
# Dark matter: the unbound one must not count; the last one cancels the momentum
# of the others relative to V_CM (total mass 32, so v_cm is exact).
DM = [(16, (0, 0, 0), -100000), (2, (0, 400, 0), -1000)]

EXPECTED = {  # by hand from the tables above
    "mstar_over_mbar": F(3, 13),                  # stars 1 + 2 over baryons 10 + 3
    "munbound_over_mbar": F(1 + 2 + 1, 13),       # gas 0, gas 1, star 0
    "fmet_hot": F(8 + 8 + 1, 28),                 # (×128) gas metals 2+8+8+0+1+1, star metals 4+4
    "fmet_stars": F(4 + 4, 28),
}
LAB_FRAME_UNBOUND = F(1 + 1 + 4 + 1, 13)          # what a lab-frame criterion would give


def hand_made_fields(metals=True, potential=True):
    a_c = independent_a_crit()
    rho = {"cold": 1e-2, "hot": 1e-5, "hot~": 2e-5, "cold~": 2e-5}
    u = {"cold": 100.0, "hot": 1e5, "hot~": _u_for_entropy(1.05 * a_c, 2e-5),
         "cold~": _u_for_entropy(0.95 * a_c, 2e-5)}
    p = sum(np.multiply(m, w) for m, _, _, w, _ in GAS) + sum(np.multiply(m, w) for m, _, w, _ in STARS) \
        + sum(np.multiply(m, w) for m, w, _ in DM)
    dm = DM + [(1, tuple(-p), -1e7)]
    w_dm = np.array([w for _, w, _ in dm], float)
    assert sum(m for m, *_ in GAS) + sum(m for m, *_ in STARS) + sum(m for m, *_ in dm) == 32
    gas = {
        "Masses": np.array([m for m, *_ in GAS], float),
        "Velocities": V_CM + np.array([w for *_, w, _ in GAS], float),
        "Density": np.array([rho[ph] for _, ph, *_ in GAS]),
        "InternalEnergy": np.array([u[ph] for _, ph, *_ in GAS]),
        "Metallicity": np.array([float(z) if metals else 0.0 for _, _, z, _, _ in GAS]),
    }
    stars = {
        "Masses": np.array([m for m, *_ in STARS], float),
        "InitialMass": 2.0 * np.array([m for m, *_ in STARS], float),
        "Velocities": V_CM + np.array([w for _, _, w, _ in STARS], float),
        "Metallicity": np.array([float(z) if metals else 0.0 for _, z, _, _ in STARS]),
    }
    darkm = {"Masses": np.array([m for m, *_ in dm], float), "Velocities": V_CM + w_dm,
             "Potential": np.array([phi for *_, phi in dm], float)}
    if potential:
        gas["Potential"] = np.array([phi for *_, phi in GAS], float)
        stars["Potential"] = np.array([phi for *_, phi in STARS], float)
    return {0: gas, 4: stars, 1: darkm}


def make_run(run_dir, times=(1.03,), *, sfr=True, used=None, **kw):
    run_dir.mkdir(parents=True, exist_ok=True)
    # hand-made code (h-scaled) values, stored h-free as the C++ writer does (spec 1.1)
    snaps = [write_synthetic_snapshot(run_dir / f"snapshot_{i:03d}.hdf5", time=t, fields=hand_made_fields(**kw),
                                      code_units=True)
             for i, t in enumerate(times)]
    lines = used if used is not None else {"HubbleParam": "0.7", "DecouplingOn": "1", "DecouplingAlpha": "50",
                                           "FeedbackOn": "1", "FeedbackEpsilonC": "0.5"}
    (run_dir / "parameters-usedvalues").write_text(
        "".join(f"{k:<36}{v}\n" for k, v in lines.items()) + "% OutputListFilename                  (empty)\n")
    (run_dir / "info.txt").write_text("# mpsph run: particles: 9000 gas 9000 halo; modules: gravity (tree) sph "
                                      "isolated; time 0 -> 1.5 with 30 output segments; G = 43007.1\n")
    if sfr:
        (run_dir / "sfr.txt").write_text(SFR_TEXT)
    return snaps


# sfr.txt with shuffled and unknown columns; SFR = 2 + 4 t Msun/yr (t in code units),
# stellar_mass_formed = 0.3 t^2 at the rows.
SFR_ROWS = np.array([0.0, 0.25, 0.5, 0.75, 1.0, 1.25])
SFR_TEXT = "# stars_spawned time future_column sfr_msun_per_yr sfr_internal stellar_mass_formed\n" + "".join(
    f"{k} {t!r} 7.5 {2 + 4 * t!r} {(2 + 4 * t) / 10.227!r} {0.3 * t * t!r}\n" for k, t in enumerate(SFR_ROWS.tolist()))


def sfr_integral_msun(t_end, h=0.7):
    years_per_code_time = 3.085678e16 / h / 3.155e7
    return (2 * t_end + 2 * t_end**2) * years_per_code_time


def test_a_crit_is_the_codes_convention_with_the_runs_h(tmp_path):
    snap = make_run(tmp_path / "run")[0]
    fr = table1.snapshot_fractions(table1.load(snap.files[0]))
    assert fr.a_crit == pytest.approx(independent_a_crit(), rel=1e-12)
    assert fr.a_crit == pytest.approx(1.470e6, rel=1e-3)  # physics.md §1
    h1 = table1.snapshot_fractions(table1.load(snap.files[0]), hubble=1.0)
    assert h1.a_crit == pytest.approx(2.365e6, rel=1e-3)


def test_hand_made_snapshot_gives_the_four_columns(tmp_path):
    snap = make_run(tmp_path / "run")[0]
    assert check_snapshot(snap.files[0]) == []  # the test snapshot itself follows the spec
    fr = table1.snapshot_fractions(table1.load(snap.files[0]))
    np.testing.assert_array_equal(fr.v_frame, V_CM)
    assert fr.m_bar == 13 and fr.m_total == 32 and fr.m_star_initial == 6
    for name, value in EXPECTED.items():
        assert getattr(fr, name) == pytest.approx(float(value), rel=1e-12, abs=0), name
    assert fr.m_unbound_gas == 3
    assert fr.metals.total == pytest.approx(28 / 128, rel=1e-12)
    assert fr.notes == []


def test_hand_made_snapshot_gives_the_phases_and_metallicities_of_figs_6_9_12(tmp_path):
    snap = make_run(tmp_path / "run")[0]
    fr = table1.snapshot_fractions(table1.load(snap.files[0]))
    assert (fr.m_gas_hot, fr.m_gas_cold) == (4, 6)               # hot 2+1+1 (hot~ included), cold 1+4+1
    assert fr.fmet_unbound_gas == pytest.approx(10 / 28, rel=1e-12)  # (×128) gas 0: 2, gas 1: 8
    assert fr.mean_metallicity("cold") == pytest.approx(3 / 128 / 6, rel=1e-12)
    assert fr.mean_metallicity("hot") == pytest.approx(17 / 128 / 4, rel=1e-12)
    assert fr.mean_metallicity("stars") == pytest.approx(8 / 128 / 3, rel=1e-12)
    no_potential = table1.snapshot_fractions(table1.load(make_run(tmp_path / "np", potential=False)[0].files[0]))
    assert no_potential.fmet_unbound_gas is None and no_potential.m_gas_hot == 4


def test_unbound_is_strict_and_taken_in_the_centre_of_mass_frame():
    v = V_CM + np.array([w for *_, w, _ in GAS], float)
    phi = np.array([p for *_, p in GAS], float)
    m = np.array([g[0] for g in GAS], float)
    assert unbound_mask(v, phi, V_CM).tolist() == [True, True, False, False, False, False]
    lab = unbound_mask(v, phi, np.zeros(3))
    assert lab.tolist() == [True, False, True, True, False, False]
    assert (m[lab].sum() + 1) / 13 == float(LAB_FRAME_UNBOUND) != float(EXPECTED["munbound_over_mbar"])


def test_no_metals_print_na(tmp_path):
    make_run(tmp_path / "D12", metals=False)
    r = table1.measure_run(tmp_path / "D12", paper=table1.read_paper_table())
    assert r.fractions.metals.total == 0
    assert r.fractions.fmet_hot is None and r.fractions.fmet_stars is None
    assert r.fractions.mstar_over_mbar == pytest.approx(3 / 13, rel=1e-12)
    measured = [ln for ln in table1.markdown([r], 1.0).splitlines() if ln.startswith("| D12 | mpsph |")][0]
    assert measured.endswith("| 0.231 | 0.308 | n/a | n/a |")
    row = next(csv.DictReader(table1.csv_text([r]).splitlines()))
    assert row["fmet_hot"] == row["fmet_stars"] == "n/a" and row["paper_fmet_stars"] == "0.557"
    # the difference to the paper: 3/13 - 0.581 and 4/13 - 0.025 (row "mpsph − S06"), none for n/a
    diff = [ln for ln in table1.markdown([r], 1.0).splitlines() if ln.startswith("| D12 | mpsph − S06 |")][0]
    assert diff.endswith(f"| {3 / 13 - 0.581:+.3f} | {4 / 13 - 0.025:+.3f} | — | — |")
    assert float(row["diff_mstar_over_mbar"]) == pytest.approx(3 / 13 - 0.581, rel=1e-12)
    assert row["diff_fmet_hot"] == ""


def test_missing_potential_leaves_unbound_out_and_says_so(tmp_path):
    make_run(tmp_path / "run", potential=False)
    r = table1.measure_run(tmp_path / "run")
    assert r.fractions.m_unbound is None and r.fractions.munbound_over_mbar is None
    assert any("no Potential dataset in PartType0, PartType4" in n for n in r.notes)
    assert r.fractions.fmet_hot == pytest.approx(float(EXPECTED["fmet_hot"]), rel=1e-12)
    text = table1.markdown([r], 1.0)
    assert "| 0.231 | — | 0.607 | 0.286 |" in text and "M_unbound/M_bar not measured" in text
    assert next(csv.DictReader(table1.csv_text([r]).splitlines()))["munbound_over_mbar"] == ""


def test_paper_rows_match_by_directory_name_or_label(tmp_path):
    paper = table1.read_paper_table()
    assert len(paper) == 31 and "F9.5-0.9" in paper and paper["D12"].eps_c is None
    for name in ("F12-0.5", "F12-0.5-H", "myrun"):
        make_run(tmp_path / name, sfr=False)
    r = {n: table1.measure_run(tmp_path / n, paper=paper) for n in ("F12-0.5", "F12-0.5-H", "myrun")}
    assert r["F12-0.5"].paper.munbound_over_mbar == 0.309
    assert r["F12-0.5-H"].paper == table1.PaperRow("F12-0.5-H", 12.0, 40000, 0.5, 0.365, 0.386, 0.735, 0.204)
    assert r["myrun"].paper is None
    relabelled = table1.measure_run(tmp_path / "myrun", label="F10-0.5", paper=paper)
    assert relabelled.label == "F10-0.5" and relabelled.paper.fmet_hot == 0.848
    text = table1.markdown([r["F12-0.5-H"], r["myrun"]], 1.0)
    assert "| F12-0.5-H | S06 | 1.0 | 12 | 40000 | 40000 | 0.5 | 0.365 | 0.386 | 0.735 | 0.204 |" in text
    assert "| myrun | mpsph |" in text and "| myrun | S06 |" not in text and "no S06 row of this name" in text


def test_paper_table_is_read_from_the_repository():
    assert table1.PAPER_CSV == REPO / "data" / "paper" / "paper_table1.csv"
    assert (REPO / "data" / "paper" / "PROVENANCE.md").is_file()


def test_the_snapshot_nearest_in_gyr_is_used(tmp_path):
    # Code times 0.5, 1.0, 1.03 are 0.489, 0.978, 1.007 h^-1 Gyr: 1.0 h^-1 Gyr is nearest to 1.03.
    make_run(tmp_path / "run", times=(0.5, 1.0, 1.03), sfr=False)
    r = table1.measure_run(tmp_path / "run")
    assert r.snapshot.name == "snapshot_002.hdf5" and r.t_code == pytest.approx(1.03)
    assert r.t_gyr == pytest.approx(1.03 * 3.085678e16 / 3.15576e16, rel=1e-12)
    assert table1.measure_run(tmp_path / "run", t_gyr=0.5).snapshot.name == "snapshot_000.hdf5"
    assert any("nearest snapshot is" in n for n in table1.measure_run(tmp_path / "run", t_gyr=2.0).notes)


def test_sfr_log_by_column_name_and_the_mass_formed(tmp_path):
    path = tmp_path / "sfr.txt"
    path.write_text(SFR_TEXT)
    cols = sfrlog.read_sfr(path)
    assert "future_column" in cols and cols["time"].tolist() == SFR_ROWS.tolist()
    s = sfrlog.summarise(cols, 1.1, hubble=0.7)
    assert s.covered
    assert s.integral_msun == pytest.approx(sfr_integral_msun(1.1), rel=1e-12)  # trapezoid exact for linear SFR
    assert s.formed_code == pytest.approx(0.3 + 0.4 * (0.3 * 1.25**2 - 0.3), rel=1e-12)
    assert s.formed_msun == pytest.approx(s.formed_code * 1e10 / 0.7, rel=1e-12)
    # The same mass as ∫ sfr_internal dt_code in 10^10 h^-1 Msun (10.227 Msun/yr per code unit, physics.md §1)
    internal_code_mass = (2 * 1.1 + 2 * 1.1**2) / 10.227
    assert s.integral_msun == pytest.approx(internal_code_mass * 1e10 / 0.7, rel=1e-3)
    assert sfrlog.summarise(cols, 2.0, hubble=0.7).covered is False
    path.write_text(SFR_TEXT.lstrip("# "))  # header without '#'
    assert sfrlog.read_sfr(path)["sfr_msun_per_yr"][-1] == 7.0
    path.write_text("# time sfr_internal stellar_mass_formed\n0 0 0\n")
    with pytest.raises(ValueError, match="sfr_msun_per_yr"):
        sfrlog.read_sfr(path)


def test_command_writes_markdown_csv_and_png(tmp_path, capsys, monkeypatch):
    make_run(tmp_path / "F12-0.5", times=(0.5, 1.03))
    make_run(tmp_path / "other", times=(1.03,), sfr=False)
    prefix = tmp_path / "out" / "t1"
    prefix.parent.mkdir()
    assert table1.main([str(tmp_path / "F12-0.5"), str(tmp_path / "other"), "--out", str(prefix),
                        "--label", "-", "--label", "F12-0.9"]) == 0
    md = Path(f"{prefix}.md").read_text()
    assert md == capsys.readouterr().out
    assert md.startswith("## S06 Table 1 at t = 1 h^-1 Gyr\n\n| run | source | t (h^-1 Gyr) | log10 M_tot (h^-1 Msun) "
                         "| N_gas | N_dark | eps_c | M_star/M_bar | M_unbound/M_bar | f_met^hot | f_met^stars |\n")
    assert "| F12-0.9 | S06 |" in md and "| F12-0.5 | mpsph | 1.007 | 11.51 | 9000 | 3 | 0.5 | 0.231 | 0.308 |" in md
    lines = Path(f"{prefix}.csv").read_text().splitlines()
    assert lines[0] == ",".join(table1.CSV_COLUMNS)
    rows = list(csv.DictReader(lines))
    assert [r["label"] for r in rows] == ["F12-0.5", "F12-0.9"] and rows[1]["run"] == "other"
    for name, value in EXPECTED.items():
        assert float(rows[0][name]) == pytest.approx(float(value), rel=1e-12), name
    assert rows[0]["paper_mstar_over_mbar"] == "0.362" and rows[1]["paper_eps_c"] == "0.9"
    assert float(rows[0]["eps_c"]) == 0.5 and float(rows[0]["decoupling_alpha"]) == 50
    assert float(rows[0]["sfr_integral_msun"]) == pytest.approx(sfr_integral_msun(1.03), rel=1e-12)
    assert rows[1]["sfr_integral_msun"] == ""
    png = Path(f"{prefix}_sfr.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Without --out: Markdown on stdout and sfr.png in the working directory.
    monkeypatch.chdir(tmp_path)
    assert table1.main([str(tmp_path / "F12-0.5")]) == 0
    assert capsys.readouterr().out.startswith("## S06 Table 1")
    assert (tmp_path / "sfr.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(SystemExit):
        table1.main([str(tmp_path / "F12-0.5"), "--label", "a", "--label", "b"])


def test_python_dash_m_runs(tmp_path):
    make_run(tmp_path / "D12")
    env = dict(os.environ, PYTHONPATH=str(REPO / "scripts"))
    out = subprocess.run([sys.executable, "-m", "mpsph.table1", str(tmp_path / "D12"), "--out", str(tmp_path / "t")],
                         env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "t.md").is_file() and (tmp_path / "t_sfr.png").is_file()
    assert (tmp_path / "t.csv").read_text().splitlines()[0].startswith("run,label,snapshot,t_code,t_gyr,")
    assert "| D12 | S06 | 1.0 | 12 | 9000 | 9000 | – | 0.581 | 0.025 | 0.002 | 0.557 |" in out.stdout
    bad = subprocess.run([sys.executable, "-m", "mpsph.table1", str(tmp_path / "missing")], env=env,
                         capture_output=True, text=True, cwd=tmp_path)
    assert bad.returncode == 2 and "not a directory" in bad.stderr


def test_bin_sfr_gives_the_mass_formed_per_bin_over_its_width():
    from mpsph.sfrlog import bin_sfr
    # steps of 0.001 over [0, 0.1]; one step in each bin of 0.02 forms 2 units, the others none
    t = np.arange(1, 101) * 0.001
    sfr = np.zeros_like(t)
    sfr[[4, 24, 44, 64, 84]] = 2.0 / 0.001
    centres, rate = bin_sfr(t, sfr, 0.02)
    np.testing.assert_allclose(centres, [0.01, 0.03, 0.05, 0.07, 0.09])
    np.testing.assert_allclose(rate, np.full(5, 2.0 / 0.02), rtol=1e-12)


def test_eps_c_is_shown_only_with_feedback_on(tmp_path):
    # D12 writes FeedbackEpsilonC (its default) with FeedbackOn 0: no eps_c in the row.
    make_run(tmp_path / "D12", used={"HubbleParam": "0.7", "FeedbackOn": "0", "FeedbackEpsilonC": "0.5"})
    r = table1.measure_run(tmp_path / "D12", label="D12")
    assert r.eps_c is None
