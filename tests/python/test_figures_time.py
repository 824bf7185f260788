"""S06 Figs 6, 7 and 9 (time series of a run) on hand-made runs with exact answers.

A run is three snapshots at code times 0.25, 0.5 and 1.0. Masses are powers of
two (exact through the h-free float32 storage), metallicities powers of two,
velocities and potentials integers, so every sum the code forms is exact. Gas
is far from the hot/cold threshold (A ≈ 1.4e3 or 1.4e8 against A_crit =
1.47e6) and from the bound/unbound one (½w² + Φ = -5e3 or +5e3). Baryons are
conserved (M_bar = 16 in every snapshot), metals grow, and one star has lost
half of its initial mass, so current and initial stellar mass differ.
"""

import csv
import os
import subprocess
import sys
from fractions import Fraction as F
from pathlib import Path

import h5py
import numpy as np
import pytest

from mpsph import figure6, figure7, figure9, table1, timeseries
from mpsph.testing import write_synthetic_snapshot

REPO = Path(__file__).resolve().parents[2]
GYR_PER_CODE_TIME = 3.085678e16 / 3.15576e16   # kpc/(km/s) in Julian Gyr: h^-1 Gyr per code time unit
Z_SUN = 0.02                                   # SD93 solar metallicity
V_CM = np.array([100.0, 0.0, 0.0])             # the system's centre-of-mass velocity, km/s
RHO = {"cold": 1e-2, "hot": 1e-5}
U = {"cold": 100.0, "hot": 1e5}
ENERGY = {False: ((0, 0, 100), -10000), True: ((0, 300, 0), -40000)}  # bound / unbound: (w = v - V_CM, Φ)

TIMES = (0.25, 0.5, 1.0)
# gas (mass, phase, Z, unbound), stars (mass, initial mass, Z, unbound)
SNAPS = [
    ([(8, "cold", F(0), False), (4, "cold", F(1, 64), False), (4, "hot", F(0), False)], []),
    ([(4, "cold", F(1, 32), False), (4, "hot", F(1, 64), True), (4, "hot", F(0), False)],
     [(4, 4, F(1, 32), False)]),
    ([(2, "cold", F(1, 16), False), (4, "hot", F(1, 32), True), (2, "hot", F(1, 16), True), (2, "hot", F(0), False)],
     [(4, 4, F(1, 32), False), (2, 4, F(1, 16), True)]),
]
# By hand from SNAPS, per snapshot. Metal masses Z m; mean Z = metals / mass (None: no such mass).
EXPECTED = [
    dict(m_bar=16, m_gas_cold=12, m_gas_hot=4, m_unbound_gas=0, m_unbound=0, m_star=0, m_star_initial=0,
         metals_cold=F(1, 16), metals_hot=F(0), metals_stars=F(0), metals_total=F(1, 16),
         z_cold=F(1, 192), z_hot=F(0), z_stars=None),
    dict(m_bar=16, m_gas_cold=4, m_gas_hot=8, m_unbound_gas=4, m_unbound=4, m_star=4, m_star_initial=4,
         metals_cold=F(1, 8), metals_hot=F(1, 16), metals_stars=F(1, 8), metals_total=F(5, 16),
         z_cold=F(1, 32), z_hot=F(1, 128), z_stars=F(1, 32)),
    dict(m_bar=16, m_gas_cold=2, m_gas_hot=8, m_unbound_gas=6, m_unbound=8, m_star=6, m_star_initial=8,
         metals_cold=F(1, 8), metals_hot=F(1, 4), metals_stars=F(1, 4), metals_total=F(5, 8),
         z_cold=F(1, 16), z_hot=F(1, 32), z_stars=F(1, 24)),
]
# Fig. 6 fractions of M_bar
FIG6 = [dict(cold_over_mbar=F(3, 4), hot_over_mbar=F(1, 4), unbound_gas_over_mbar=F(0), unbound_over_mbar=F(0)),
        dict(cold_over_mbar=F(1, 4), hot_over_mbar=F(1, 2), unbound_gas_over_mbar=F(1, 4), unbound_over_mbar=F(1, 4)),
        dict(cold_over_mbar=F(1, 8), hot_over_mbar=F(1, 2), unbound_gas_over_mbar=F(3, 8), unbound_over_mbar=F(1, 2))]
# Fig. 7: current and initial stellar mass over M_bar; sfr.txt's stellar_mass_formed at the snapshots
FIG7 = [dict(mstar_over_mbar=F(0), mstar_initial_over_mbar=F(0), stellar_mass_formed=0, formed_over_mbar_initial=F(0)),
        dict(mstar_over_mbar=F(1, 4), mstar_initial_over_mbar=F(1, 4), stellar_mass_formed=4,
             formed_over_mbar_initial=F(1, 4)),
        dict(mstar_over_mbar=F(3, 8), mstar_initial_over_mbar=F(1, 2), stellar_mass_formed=8,
             formed_over_mbar_initial=F(1, 2))]
# Fig. 9 metal fractions, over the final (snapshot 2) metal mass 5/8
FIG9 = [dict(fmet_cold=F(1, 10), fmet_hot=F(0), fmet_stars=F(0)),
        dict(fmet_cold=F(1, 5), fmet_hot=F(1, 10), fmet_stars=F(1, 5)),
        dict(fmet_cold=F(1, 5), fmet_hot=F(2, 5), fmet_stars=F(2, 5))]
# ... and over snapshot 1's 5/16 (--final-time 0.49 h^-1 Gyr)
FIG9_AT_1 = [dict(fmet_cold=F(1, 5), fmet_hot=F(0), fmet_stars=F(0)),
             dict(fmet_cold=F(2, 5), fmet_hot=F(1, 5), fmet_stars=F(2, 5))]


def snapshot_fields(gas, stars, *, metals=True, potential=True):
    w_gas = [ENERGY[u][0] for *_, u in gas]
    w_star = [ENERGY[u][0] for *_, u in stars]
    p = sum(np.multiply(g[0], w) for g, w in zip(gas, w_gas)) + sum(np.multiply(s[0], w) for s, w in zip(stars, w_star))
    dm_w = np.array([(0, 0, 0), -np.asarray(p)], float)  # the second cancels the baryons' momentum about V_CM
    out = {0: {"Masses": np.array([g[0] for g in gas], float),
               "Velocities": V_CM + np.array(w_gas, float),
               "Density": np.array([RHO[g[1]] for g in gas]),
               "InternalEnergy": np.array([U[g[1]] for g in gas]),
               "Metallicity": np.array([float(g[2]) if metals else 0.0 for g in gas])},
           1: {"Masses": np.array([16.0, 1.0]), "Velocities": V_CM + dm_w, "Potential": np.array([-1e5, -1e7])}}
    if potential:
        out[0]["Potential"] = np.array([ENERGY[u][1] for *_, u in gas], float)
    if stars:
        out[4] = {"Masses": np.array([s[0] for s in stars], float),
                  "InitialMass": np.array([s[1] for s in stars], float),
                  "Velocities": V_CM + np.array(w_star, float),
                  "Metallicity": np.array([float(s[2]) if metals else 0.0 for s in stars])}
        if potential:
            out[4]["Potential"] = np.array([ENERGY[u][1] for *_, u in stars], float)
    return out


def gyr_to_code(t_gyr):
    return t_gyr / GYR_PER_CODE_TIME


def sfr_text(formed_scale=1.0):
    """sfr.txt: rows every 0.001 h^-1 Gyr, 0.0005 off the 0.01 h^-1 Gyr bin edges, plus rows at t = 0 and at
    the snapshot times; the rate is k Msun/yr in bin k = (0.01k, 0.01(k+1)], so the bin means are exactly k.
    stellar_mass_formed (code mass) is 0 up to t = 0.25, then linear to 4 at 0.5 and to 8 at 1.0, then flat."""
    t_code = sorted({0.0, *TIMES, *(gyr_to_code(0.0005 + 0.001 * j) for j in range(1000))})

    def formed(t):
        return 0.0 if t <= 0.25 else 16 * (t - 0.25) if t <= 0.5 else 4 + 8 * (t - 0.5) if t <= 1.0 else 8.0

    lines = ["# time sfr_internal sfr_msun_per_yr stellar_mass_formed stars_spawned\n",
             "# units: time=code_time sfr_internal=mass/time sfr_msun_per_yr=Msun/yr stellar_mass_formed=mass\n"]
    for t in t_code:
        rate = float(np.floor(t * GYR_PER_CODE_TIME / 0.01)) if t > 0 else 0.0
        lines.append(f"{t!r} {rate / 10.227!r} {rate!r} {formed_scale * formed(t)!r} 0\n")
    return "".join(lines)


def make_run(run_dir, *, metals=True, potential=True, sfr=True, times=TIMES, snaps=SNAPS):
    run_dir.mkdir(parents=True)
    for i, (t, (gas, stars)) in enumerate(zip(times, snaps)):
        write_synthetic_snapshot(run_dir / f"snapshot_{i:03d}.hdf5", time=t, n_star=0, code_units=True,
                                 fields=snapshot_fields(gas, stars, metals=metals, potential=potential))
    (run_dir / "parameters-usedvalues").write_text("HubbleParam                         0.7\n"
                                                   "SnapshotFileBase                    snapshot\n")
    if sfr:
        (run_dir / "sfr.txt").write_text(sfr_text())
    return run_dir


def read_csv(path):
    return list(csv.DictReader(Path(path).read_text().splitlines()))


def check(row, expected):
    """Every expected column of a CSV row: exact fractions to 1e-12; None = empty cell."""
    for name, value in expected.items():
        if value is None:
            assert row[name] == "", name
        else:
            assert float(row[name]) == pytest.approx(float(value), rel=1e-12, abs=1e-12), name


SNAPSHOT_COLUMNS = ("run", "label", "snapshot", "t_code", "t_gyr")  # checked by check_snapshot_columns


def check_snapshot_columns(rows, run, label, n=3):
    assert [(r["run"], r["label"], r["snapshot"]) for r in rows] == [(run, label, f"snapshot_{k:03d}.hdf5")
                                                                     for k in range(n)]
    for r, t in zip(rows, TIMES):
        assert float(r["t_code"]) == pytest.approx(t, rel=1e-12)
        assert float(r["t_gyr"]) == pytest.approx(t * GYR_PER_CODE_TIME, rel=1e-12)


def is_png(path):
    return Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# --- the series ------------------------------------------------------------------------------------

def test_series_reads_each_snapshot_once_and_gives_the_hand_values(tmp_path, monkeypatch):
    run = make_run(tmp_path / "F12-0.5")
    calls = []
    real_load = timeseries.load
    monkeypatch.setattr(timeseries, "load", lambda p: calls.append(Path(p).name) or real_load(p))
    s = timeseries.read_series(run)
    assert calls == ["snapshot_000.hdf5", "snapshot_001.hdf5", "snapshot_002.hdf5"]
    assert s.label == "F12-0.5" and s.hubble == 0.7 and s.notes == []
    np.testing.assert_allclose(s.t_code, TIMES, rtol=1e-12)
    np.testing.assert_allclose(s.t_gyr, np.array(TIMES) * GYR_PER_CODE_TIME, rtol=1e-12)
    assert s.t_gyr[2] == pytest.approx(0.97779, abs=1e-5)  # physics.md §1: 0.9778 h^-1 Gyr per code unit
    for name in ("m_bar", "m_gas_cold", "m_gas_hot", "m_unbound_gas", "m_unbound", "m_star", "m_star_initial",
                 "metals_cold", "metals_hot", "metals_stars", "metals_total"):
        np.testing.assert_allclose(getattr(s, name), [float(e[name]) for e in EXPECTED], rtol=1e-12, atol=0,
                                   err_msg=name)
    for comp in ("cold", "hot", "stars"):
        want = [np.nan if e[f"z_{comp}"] is None else float(e[f"z_{comp}"]) for e in EXPECTED]
        np.testing.assert_allclose(s.mean_metallicity(comp), want, rtol=1e-12, atol=0, err_msg=comp)
        np.testing.assert_allclose(s.mean_metallicity_solar(comp), np.array(want) / Z_SUN, rtol=1e-12, atol=0)
    assert s.missing("Potential") == s.missing("Metallicity") == []
    assert [f.a_crit for f in s.fractions] == pytest.approx([1.470e6] * 3, rel=1e-3)  # h = 0.7 (h = 1: 2.365e6)
    assert timeseries.read_series(run, "F12-x").label == "F12-x"


def test_series_says_which_snapshots_lack_a_dataset(tmp_path):
    s = timeseries.read_series(make_run(tmp_path / "np", potential=False))
    assert s.missing("Potential") == ["snapshot_000.hdf5", "snapshot_001.hdf5", "snapshot_002.hdf5"]
    assert np.isnan(s.m_unbound_gas).all() and s.missing("Metallicity") == []
    with pytest.raises(ValueError, match=r"np: no Potential dataset in the gas or stars of snapshot_000.hdf5, "
                                         r"snapshot_001.hdf5, snapshot_002.hdf5 \(needed for Fig. 6\)"):
        s.require("Potential", "Fig. 6")


# --- Figure 6 -----------------------------------------------------------------------------------------

def test_figure6_csv_has_every_column_by_hand_and_the_png(tmp_path, capsys):
    make_run(tmp_path / "F12-0.5")
    make_run(tmp_path / "D12", metals=False)
    out = tmp_path / "figs" / "f6.png"
    out.parent.mkdir()
    assert figure6.main([str(tmp_path / "F12-0.5"), str(tmp_path / "D12"), "--out", str(out),
                         "--label", "-", "--label", "D12 (no feedback)"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert is_png(out)
    lines = (tmp_path / "figs" / "f6.csv").read_text().splitlines()
    assert lines[0] == ",".join(figure6.CSV_COLUMNS)
    rows = read_csv(tmp_path / "figs" / "f6.csv")
    assert len(rows) == 6
    check_snapshot_columns(rows[:3], "F12-0.5", "F12-0.5")
    check_snapshot_columns(rows[3:], "D12", "D12 (no feedback)")
    for r, e, f in zip(rows, EXPECTED * 2, FIG6 * 2):
        masses = {k: e[k] for k in ("m_bar", "m_gas_cold", "m_gas_hot", "m_unbound_gas", "m_unbound")}
        check(r, masses)
        check(r, f)
        assert {*SNAPSHOT_COLUMNS, *masses, *f} == set(figure6.CSV_COLUMNS)  # every column checked


def test_figure6_refuses_a_run_without_potential(tmp_path, capsys):
    make_run(tmp_path / "nopot", potential=False)
    with pytest.raises(SystemExit) as e:
        figure6.main([str(tmp_path / "nopot"), "--out", str(tmp_path / "f6.png")])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'nopot'}: no Potential dataset" in err and "unbound gas of Fig. 6" in err
    assert not (tmp_path / "f6.png").exists() and not (tmp_path / "f6.csv").exists()
    # Fig. 9 does not need it
    assert figure9.main([str(tmp_path / "nopot"), "--out", str(tmp_path / "f9.png")]) == 0


def test_a_snapshot_whose_potential_was_not_computed_is_not_all_unbound(tmp_path, capsys):
    # The runs' snapshot_000 (t = 0) is written before the first force computation: Potential = 0 everywhere,
    # which table1 reads as "every moving particle is unbound".
    run = make_run(tmp_path / "F12-0.5")
    with h5py.File(run / "snapshot_001.hdf5", "r+") as f:
        for t in (0, 4):
            f[f"PartType{t}/Potential"][...] = 0.0
    raw = table1.snapshot_fractions(table1.load(run / "snapshot_001.hdf5"))
    assert raw.m_unbound_gas == raw.m_gas == 12
    assert figure6.main([str(run), "--out", str(tmp_path / "f6.png")]) == 0
    assert ("note: F12-0.5: snapshot_001.hdf5: Potential is 0 for every gas and star particle (not computed when "
            "it was written): unbound masses not measured") in capsys.readouterr().out
    rows = read_csv(tmp_path / "f6.csv")
    assert rows[1]["m_unbound_gas"] == rows[1]["m_unbound"] == rows[1]["unbound_gas_over_mbar"] == ""
    assert rows[1]["unbound_over_mbar"] == ""
    check(rows[1], {k: FIG6[1][k] for k in ("cold_over_mbar", "hot_over_mbar")})
    for k in (0, 2):
        check(rows[k], FIG6[k])


# --- Figure 7 -----------------------------------------------------------------------------------------

def test_figure7_stellar_fraction_from_snapshots_and_sfr_log_agree(tmp_path, capsys):
    make_run(tmp_path / "F12-0.5")
    out = tmp_path / "f7.png"
    assert figure7.main([str(tmp_path / "F12-0.5"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "note:" not in text  # sfr.txt's stellar_mass_formed equals the stars' InitialMass at every snapshot
    assert is_png(out)
    assert (tmp_path / "f7.csv").read_text().splitlines()[0] == ",".join(figure7.CSV_COLUMNS)
    rows = read_csv(tmp_path / "f7.csv")
    check_snapshot_columns(rows, "F12-0.5", "F12-0.5")
    for r, e, f in zip(rows, EXPECTED, FIG7):
        masses = {k: e[k] for k in ("m_bar", "m_star", "m_star_initial")}
        check(r, masses)
        check(r, f)
        assert {*SNAPSHOT_COLUMNS, *masses, *f} == set(figure7.CSV_COLUMNS)  # every column checked
        assert float(r["formed_over_mbar_initial"]) == pytest.approx(float(r["mstar_initial_over_mbar"]), abs=1e-12)
    # The current stellar mass (plotted, Table 1's M_star/M_bar) is below the mass formed once stars lose mass.
    assert float(rows[2]["mstar_over_mbar"]) < float(rows[2]["formed_over_mbar_initial"])


def test_figure7_sfr_is_binned_in_hundredths_of_a_gyr(tmp_path):
    make_run(tmp_path / "F12-0.5")
    figure7.main([str(tmp_path / "F12-0.5"), "--out", str(tmp_path / "f7.png")])
    lines = (tmp_path / "f7_sfr.csv").read_text().splitlines()
    assert lines[0] == "run,label,t_gyr,bin_gyr,sfr_msun_per_yr"
    rows = read_csv(tmp_path / "f7_sfr.csv")
    assert len(rows) == 100 and {r["run"] for r in rows} == {"F12-0.5"} and {r["bin_gyr"] for r in rows} == {"0.01"}
    np.testing.assert_allclose([float(r["t_gyr"]) for r in rows], 0.005 + 0.01 * np.arange(100), rtol=1e-12)
    np.testing.assert_allclose([float(r["sfr_msun_per_yr"]) for r in rows], np.arange(100.0), rtol=1e-9, atol=1e-9)
    # --bin 0.02: the mean of two neighbouring bins, 2k + 1/2
    figure7.main([str(tmp_path / "F12-0.5"), "--out", str(tmp_path / "g.png"), "--bin", "0.02"])
    rates = [float(r["sfr_msun_per_yr"]) for r in read_csv(tmp_path / "g_sfr.csv")]
    np.testing.assert_allclose(rates, 2 * np.arange(50) + 0.5, rtol=1e-9)


def test_figure7_notes_a_log_that_disagrees_with_the_stars(tmp_path, capsys):
    run = make_run(tmp_path / "restarted")
    (run / "sfr.txt").write_text(sfr_text(formed_scale=0.5))
    assert figure7.main([str(run), "--out", str(tmp_path / "f7.png")]) == 0
    text = capsys.readouterr().out
    assert "note: restarted: snapshot_001.hdf5: sfr.txt stellar_mass_formed 2 but the stars' InitialMass sums to 4" \
        in text and "snapshot_000" not in text
    assert float(read_csv(tmp_path / "f7.csv")[2]["formed_over_mbar_initial"]) == pytest.approx(0.25, rel=1e-12)


def test_figure7_refuses_a_run_without_sfr_log(tmp_path, capsys):
    make_run(tmp_path / "nosfr", sfr=False)
    with pytest.raises(SystemExit):
        figure7.main([str(tmp_path / "nosfr"), "--out", str(tmp_path / "f7.png")])
    assert f"{tmp_path / 'nosfr'}: no sfr.txt" in capsys.readouterr().err


# --- Figure 9 -----------------------------------------------------------------------------------------

def test_figure9_normalises_to_the_final_metal_mass(tmp_path, capsys):
    make_run(tmp_path / "F12-0.5")
    make_run(tmp_path / "D12", metals=False)
    out = tmp_path / "f9.png"
    assert figure9.main([str(tmp_path / "F12-0.5"), str(tmp_path / "D12"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "note: D12: no metals in gas or stars at snapshot_002.hdf5" in text and "note: F12-0.5" not in text
    assert is_png(out)
    assert (tmp_path / "f9.csv").read_text().splitlines()[0] == ",".join(figure9.CSV_COLUMNS)
    rows = read_csv(tmp_path / "f9.csv")
    assert len(rows) == 6
    check_snapshot_columns(rows[:3], "F12-0.5", "F12-0.5")
    check_snapshot_columns(rows[3:], "D12", "D12")
    for r, e, f in zip(rows[:3], EXPECTED, FIG9):
        assert r["final_snapshot"] == "snapshot_002.hdf5"
        masses = {"metals_final": F(5, 8), **{k: e[k] for k in ("metals_cold", "metals_hot", "metals_stars",
                                                                 "metals_total", "m_gas_cold", "m_gas_hot", "m_star")}}
        z = {f"z_{k}_solar": None if e[f"z_{k}"] is None else e[f"z_{k}"] / F(1, 50) for k in ("cold", "hot", "stars")}
        check(r, masses)
        check(r, f)
        check(r, z)
        assert {*SNAPSHOT_COLUMNS, "final_snapshot", *masses, *f, *z} == set(figure9.CSV_COLUMNS)
    sums = [sum(float(r[f"fmet_{k}"]) for k in ("cold", "hot", "stars")) for r in rows[:3]]
    assert sums == pytest.approx([0.1, 0.5, 1.0], rel=1e-12)  # M_Z(t) / M_Z(final): the metal mass grows
    for r, e in zip(rows[3:], EXPECTED):  # no metals: fractions n/a, metallicities 0 where there is mass
        assert r["fmet_cold"] == r["fmet_hot"] == r["fmet_stars"] == "" and float(r["metals_final"]) == 0
        assert float(r["z_cold_solar"]) == 0 and r["z_stars_solar"] == ("" if e["z_stars"] is None else "0.0")


def test_figure9_final_time_normalises_and_stops_there(tmp_path, capsys):
    make_run(tmp_path / "F12-0.5")
    out = tmp_path / "f9.png"
    assert figure9.main([str(tmp_path / "F12-0.5"), "--out", str(out), "--final-time", "0.49"]) == 0
    assert "note:" not in capsys.readouterr().out  # snapshot 1 is at 0.4889 h^-1 Gyr
    rows = read_csv(tmp_path / "f9.csv")
    check_snapshot_columns(rows, "F12-0.5", "F12-0.5", n=2)
    for r, f in zip(rows, FIG9_AT_1):
        assert r["final_snapshot"] == "snapshot_001.hdf5"
        check(r, {"metals_final": F(5, 16), **f})
    # 0.74 h^-1 Gyr is nearer to snapshot 2 (0.978) than to 1 (0.489); in code time (0.5, 1.0) it would not be
    figure9.main([str(tmp_path / "F12-0.5"), "--out", str(out), "--final-time", "0.74"])
    assert "final snapshot snapshot_002.hdf5 is at 0.978 h^-1 Gyr, not 0.74" in capsys.readouterr().out
    assert [r["final_snapshot"] for r in read_csv(tmp_path / "f9.csv")] == ["snapshot_002.hdf5"] * 3


def test_figure9_refuses_a_run_without_metallicity(tmp_path, capsys):
    run = make_run(tmp_path / "nomet")
    with h5py.File(run / "snapshot_001.hdf5", "r+") as f:
        del f["PartType4/Metallicity"]
    with pytest.raises(SystemExit):
        figure9.main([str(run), "--out", str(tmp_path / "f9.png")])
    err = capsys.readouterr().err
    assert f"{run}: no Metallicity dataset in the gas or stars of snapshot_001.hdf5" in err
    assert figure6.main([str(run), "--out", str(tmp_path / "f6.png")]) == 0  # Fig. 6 does not need it


# --- errors and the command line ------------------------------------------------------------------

@pytest.mark.parametrize("module", [figure6, figure7, figure9])
def test_a_folder_without_snapshots_or_a_dataset_ends_with_its_name(module, tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "sfr.txt").write_text(sfr_text())
    with pytest.raises(SystemExit) as e:
        module.main([str(empty), "--out", str(tmp_path / "x.png")])
    assert e.value.code == 2
    assert f"{empty}: no snapshot_NNN.hdf5 or snapdir_NNN" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        module.main([str(tmp_path / "missing"), "--out", str(tmp_path / "x.png")])
    assert f"{tmp_path / 'missing'}: not a directory" in capsys.readouterr().err
    run = make_run(tmp_path / "broken")
    with h5py.File(run / "snapshot_002.hdf5", "r+") as f:
        del f["PartType0/InternalEnergy"]
    with pytest.raises(SystemExit):
        module.main([str(run), "--out", str(tmp_path / "x.png")])
    assert f"{run}: snapshot_002.hdf5: dataset or attribute 'InternalEnergy' missing" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        module.main([str(run), str(run), "--label", "one"])
    assert "--label given 1 labels for 2 run directories" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


def test_python_dash_m_runs_the_three_commands(tmp_path):
    make_run(tmp_path / "F12-0.5")
    env = dict(os.environ, PYTHONPATH=str(REPO / "scripts"))
    for n in (6, 7, 9):
        out = subprocess.run([sys.executable, "-m", f"mpsph.figure{n}", str(tmp_path / "F12-0.5")], env=env,
                             capture_output=True, text=True, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        assert is_png(tmp_path / f"fig{n}.png") and (tmp_path / f"fig{n}.csv").is_file()
        assert f"wrote fig{n}.png, fig{n}.csv" in out.stdout
    assert (tmp_path / "fig7_sfr.csv").is_file()
