"""sn_energy on synthetic feedback.txt files whose energy fate is known by construction."""

import csv

import numpy as np
import pytest

from mpsph import sn_energy as sn

# feedback.txt's columns as the feedback module writes them (src/feedback/module.cpp).
NAMES = ("time n_snii n_snia E_snii E_snia E_radiated E_hot E_to_reservoirs E_lost_no_gas E_promoted "
         "E_promotion_heating E_noise E_sf_passed E_sf_lost E_reservoir_total promotions promoted_mass E_sn_erg").split()


def _write(path, **last):
    """Two rows: all zero, then `last` (cumulative totals; E_reservoir_total is what is held now)."""
    rows = np.zeros((2, len(NAMES)))
    rows[1, 0] = 1.0
    for k, v in last.items():
        rows[1, NAMES.index(k)] = v
    np.savetxt(path, rows, header=" ".join(NAMES), comments="# ")
    return path


# E_SN = 80 + 20 = 100: 10 radiated, 40 hot, 48 to reservoirs, 2 kept for want of gas; of the 48,
# 20 promoted, 6 noise, 4 lost at star formation, 18 still held.
CLOSED = dict(E_snii=80.0, E_snia=20.0, E_radiated=10.0, E_hot=40.0, E_to_reservoirs=48.0, E_lost_no_gas=2.0,
              E_promoted=20.0, E_noise=6.0, E_sf_lost=4.0, E_reservoir_total=18.0, E_sf_passed=7.0)


def test_fractions_of_the_supernova_energy(tmp_path):
    r = sn.sn_energy(sn.read_last_row(_write(tmp_path / "feedback.txt", **CLOSED)), run="x")
    assert r.e_sn == pytest.approx(100.0)
    assert (r.radiated, r.hot, r.reservoirs, r.no_gas) == pytest.approx((0.10, 0.40, 0.48, 0.02))
    assert (r.promoted, r.noise, r.sf_lost, r.held) == pytest.approx((0.20, 0.06, 0.04, 0.18))
    assert r.split_gap == pytest.approx(0.0, abs=1e-12)
    assert r.reservoir_gap == pytest.approx(0.0, abs=1e-12)


def test_an_unbooked_reservoir_flow_is_reported(tmp_path, capsys):
    leaky = dict(CLOSED, E_reservoir_total=15.0)  # 3 of 100 leave the reservoirs unbooked
    d = tmp_path / "leaky"
    d.mkdir()
    _write(d / "feedback.txt", **leaky)
    r = sn.sn_energy(sn.read_last_row(d / "feedback.txt"))
    assert r.reservoir_gap == pytest.approx(0.03)
    assert sn.main([str(d), "--out", str(tmp_path / "out")]) == 0
    assert "do not close" in capsys.readouterr().out


def test_cli_writes_table_csv_and_plot(tmp_path):
    dirs = []
    for name, e_noise in (("a", 6.0), ("b", 0.0)):
        d = tmp_path / name
        d.mkdir()
        # b: the 6 of noise still held instead
        _write(d / "feedback.txt", **dict(CLOSED, E_noise=e_noise, E_reservoir_total=18.0 + 6.0 - e_noise))
        dirs.append(str(d))
    stem = str(tmp_path / "sn")
    assert sn.main(dirs + ["--out", stem]) == 0
    with open(stem + ".csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["run"] for r in rows] == ["a", "b"]
    assert float(rows[0]["noise"]) == pytest.approx(0.06) and float(rows[1]["noise"]) == 0.0
    assert float(rows[1]["held"]) == pytest.approx(0.24)
    assert "| a |" in open(stem + ".md").read()
    assert (tmp_path / "sn.png").stat().st_size > 1000


def test_a_run_without_supernovae_is_refused(tmp_path):
    d = tmp_path / "early"
    d.mkdir()
    _write(d / "feedback.txt")
    with pytest.raises(SystemExit):
        sn.main([str(d), "--out", str(tmp_path / "o")])
    with pytest.raises(SystemExit):
        sn.main([str(tmp_path / "missing"), "--out", str(tmp_path / "o")])


def test_a_file_without_the_needed_columns_is_refused_by_name(tmp_path, capsys):
    d = tmp_path / "old"
    d.mkdir()
    (d / "feedback.txt").write_text("# time E_snii E_snia\n1 2 3\n")
    with pytest.raises(ValueError, match="E_hot"):
        sn.read_last_row(d / "feedback.txt")
    with pytest.raises(SystemExit):
        sn.main([str(d), "--out", str(tmp_path / "o")])
    assert "lacks the column" in capsys.readouterr().err
