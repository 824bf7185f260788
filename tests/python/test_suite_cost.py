"""The suite's cost and stability table (mpsph.suite_cost, scripts/plot_suite_cost.py)
on hand-made run folders whose answers are known."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mpsph import suite_cost
from mpsph.energy_budget import COLUMNS as ENERGY_COLUMNS
from mpsph.testing import write_synthetic_snapshot

REPO = Path(__file__).resolve().parents[2]
T_TABLE = 1.02247  # code time of 1.0 h^-1 Gyr


def make_run(root, name, *, star_mass, wall, updates, bins_lines, finished=True, resumed=False, since=None,
             e_end=-99.0):
    """A run folder: one snapshot at 1.0 h^-1 Gyr with gas mass 8 (cold, bound, metal-free)
    and stars of the given mass (Z = 1/64, bound); timings, log, energy, parameters."""
    d = root / name
    d.mkdir()
    n_gas, n_star = 8, 4
    gas = {"Masses": np.ones(n_gas), "Velocities": np.zeros((n_gas, 3)), "Potential": np.full(n_gas, -1e4),
           "Density": np.full(n_gas, 1e-2), "InternalEnergy": np.full(n_gas, 100.0),
           "Metallicity": np.zeros(n_gas)}
    stars = {"Masses": np.full(n_star, star_mass / n_star), "Velocities": np.zeros((n_star, 3)),
             "Potential": np.full(n_star, -1e4), "Metallicity": np.full(n_star, 1 / 64)}
    dm = {"Masses": np.ones(4), "Velocities": np.zeros((4, 3)), "Potential": np.full(4, -1e4)}
    write_synthetic_snapshot(d / "snapshot_000.hdf5", time=T_TABLE, fields={0: gas, 4: stars, 1: dm}, code_units=True)
    (d / "parameters-usedvalues").write_text("HubbleParam 0.7\nTimeBetStatistics 0.05\nFeedbackOn 1\n"
                                             "FeedbackEpsilonC 0.5\n")
    (d / "info.txt").write_text("# mpsph run: particles: 9000 gas 9000 halo; modules: gravity\n")
    half = wall / 2
    (d / "timings.txt").write_text(f"# step time tree gravity\n1 0.1 {half} {half}\n"
                                   f"# cumulative: tree={half:.3f} gravity={half:.3f} steps=100 "
                                   f"updates={updates} gas_updates={updates // 2}\n")
    rows = [[0.0] + [0.0] * (len(ENERGY_COLUMNS) - 1), [1.0] + [0.0] * (len(ENERGY_COLUMNS) - 1)]
    for r, e in zip(rows, (-100.0, e_end)):
        r[ENERGY_COLUMNS.index("total")] = r[ENERGY_COLUMNS.index("total+radiated")] = e
    (d / "energy.txt").write_text("# " + " ".join(ENERGY_COLUMNS) + "\n# units: ...\n"
                                  + "".join(" ".join(map(repr, r)) + "\n" for r in rows))
    log = ["mpsph: run"] + (["resumed from restart.3.0 at step 40"] if resumed else [])
    log += [f"step {k}  t = 0.1 / 1.02  active 5  dt = 1e-4  wall 1 s  ETA 1 s  bins {b}" for k, b in enumerate(bins_lines)]
    if finished:
        resume = "" if since is None else f" ({since:f} s since the resume)"
        log.append(f"finished at t = 1.022470 after 100 steps, {wall:f} s wall{resume}, {updates} particle updates (1 gas)")
    d.with_name(name + ".log").write_text("\n".join(log) + "\n")
    return d


@pytest.fixture
def suite(tmp_path):
    lo = make_run(tmp_path, "F12-0.5", star_mass=8.0, wall=50.0, updates=5000,
                  bins_lines=["25:10 24:3 21:1", "25:5 19:2* 23:1"])
    hi = make_run(tmp_path, "F12-0.5-H", star_mass=24.0, wall=200.0, updates=40000,
                  bins_lines=["25:7 22:1"], resumed=True, since=70.0, e_end=-98.0)
    return lo, hi


def test_each_run_gives_its_cost_bins_energy_and_table_columns(suite):
    lo = suite_cost.measure(suite[0])
    assert (lo.finished, lo.resumed, lo.wall_s, lo.steps, lo.updates, lo.gas_updates) == (True, False, 50.0, 100, 5000, 2500)
    assert lo.us_per_update == pytest.approx(1e4)
    assert lo.min_bin == 19 and lo.dt_min == pytest.approx(0.05 * 2.0 ** (19 - 28))
    assert lo.drift == pytest.approx(0.01) and lo.residual == pytest.approx(0.01)
    assert lo.table["mstar_over_mbar"] == pytest.approx(0.5, rel=1e-6)      # 8 / (8 + 8)
    assert lo.table["munbound_over_mbar"] == 0 and lo.table["fmet_stars"] == pytest.approx(1.0)
    hi = suite_cost.measure(suite[1])
    assert hi.resumed and hi.min_bin == 22 and hi.drift == pytest.approx(0.02)
    assert hi.table["mstar_over_mbar"] == pytest.approx(0.75, rel=1e-6)     # 24 / 32
    assert hi.wall_s == 200.0 and hi.whole_wall and not any("last process" in n for n in hi.notes)


def test_a_resumed_run_of_a_build_without_the_whole_wall_time_gets_a_note(tmp_path):
    old = make_run(tmp_path, "F9-0.5-H", star_mass=8.0, wall=60.0, updates=900, bins_lines=["25:7"], resumed=True)
    r = suite_cost.measure(old)
    assert r.resumed and r.wall_s == 60.0 and not r.whole_wall
    assert any("wall time of the last process only" in n for n in r.notes)
    twin = make_run(tmp_path, "F9-0.5", star_mass=8.0, wall=30.0, updates=300, bins_lines=["25:7"])
    (p,) = suite_cost.pairs([suite_cost.measure(twin), r])
    assert not p.whole_wall and p.update_ratio == pytest.approx(3.0)


def test_pairs_give_the_change_of_each_column_against_the_cost_ratio(suite):
    runs = [suite_cost.measure(d) for d in suite]
    (p,) = suite_cost.pairs(runs)
    assert (p.low.name, p.high.name) == ("F12-0.5", "F12-0.5-H")
    assert p.cost_ratio == pytest.approx(4.0) and p.update_ratio == pytest.approx(8.0)
    assert p.change("mstar_over_mbar") == pytest.approx(0.25, rel=1e-5)
    assert p.change("fmet_hot") == pytest.approx(0.0, abs=1e-12)
    assert suite_cost.pairs(runs[:1]) == [] and suite_cost.pairs(runs[1:]) == []


def test_without_a_log_the_wall_time_is_the_timings_sum_and_says_so(suite):
    suite[0].with_name("F12-0.5.log").unlink()
    r = suite_cost.measure(suite[0])
    assert not r.finished and r.wall_s == pytest.approx(50.0) and r.min_bin is None
    assert any("sum of timings.txt" in n for n in r.notes)


def test_the_script_writes_table_csvs_and_plot(suite, tmp_path):
    out = tmp_path / "cost"
    r = subprocess.run([sys.executable, str(REPO / "scripts/plot_suite_cost.py"), *map(str, suite), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "cost.md").read_text()
    assert "| F12-0.5-H | 9000 | yes (resumed) | 200 | 100 | 40000 | 5000.0 | 22 (" in md
    assert "| F12-0.5-H / F12-0.5 | 4.00 | 8.00 | +0.250 |" in md
    rows = list(csv.DictReader((tmp_path / "cost.csv").open()))
    assert [row["run"] for row in rows] == ["F12-0.5", "F12-0.5-H"] and rows[0]["min_bin"] == "19"
    pairs = list(csv.DictReader((tmp_path / "cost_pairs.csv").open()))
    assert float(pairs[0]["wall_ratio"]) == 4.0
    assert (tmp_path / "cost.png").stat().st_size > 1000


def test_a_missing_folder_is_named(tmp_path):
    with pytest.raises(SystemExit, match="nowhere: not a directory"):
        suite_cost.measure(tmp_path / "nowhere")
