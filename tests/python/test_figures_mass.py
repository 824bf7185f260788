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

from mpsph import figure11, figure12, suite
from mpsph.testing import write_synthetic_snapshot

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


def read_csv(path):
    with Path(path).open(newline="") as f:
        return {r["label"]: r for r in csv.DictReader(f)}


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
