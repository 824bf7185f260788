"""energy_budget on a synthetic energy.txt whose budget is known by construction."""

import numpy as np
import pytest

from mpsph import energy_budget as eb
from mpsph.testing import write_synthetic_snapshot


def _write_energy(path, *, e0=-10.0, drift=-0.3, radiated=2.0, unbalanced=0.05, renewal=-0.4, dp=(0.0, 3.0, 4.0),
                  exchange=None):
    t = np.linspace(0.0, 1.0, 11)
    s = t  # every booked quantity grows linearly from 0 to its final value
    rad = radiated * s
    total = e0 + drift * s - rad  # total + radiated then changes by `drift`
    rows = np.column_stack([
        t, np.full_like(t, 1.0), np.full_like(t, 2.0), total - 3.0, total,
        dp[0] * s, dp[1] * np.sin(np.pi * s), dp[2] * np.sin(np.pi * s),  # |dp| peaks mid-run at 5
        np.zeros_like(t), np.zeros_like(t), np.ones_like(t),
        rad, total + rad, unbalanced * s, renewal * s])
    names = list(eb.COLUMNS)
    if exchange is not None:  # the later columns: injected (none here) and the mass exchange
        rows = np.column_stack([rows, np.zeros_like(t), total + rad, exchange * s])
        names += ["injected", "total+radiated-injected", "mass_exchange"]
    header = "# " + " ".join(names)
    np.savetxt(path, rows, header=header, comments="")
    return path


def test_budget_fractions_and_residual(tmp_path):
    e = eb.read_energy(_write_energy(tmp_path / "energy.txt"))
    b = eb.budget(e, run="synthetic")
    assert b.e0 == pytest.approx(-10.0)
    assert b.drift == pytest.approx(-0.03)
    assert b.radiated == pytest.approx(0.2)
    assert b.unbalanced == pytest.approx(0.005)
    assert b.renewal == pytest.approx(-0.04)
    assert b.residual == pytest.approx(-0.03 - 0.005 + 0.04)
    assert b.dp_max == pytest.approx(5.0)
    assert b.dp_rel is None


def test_the_mass_exchange_column_is_a_booked_term(tmp_path):
    b = eb.budget(eb.read_energy(_write_energy(tmp_path / "energy.txt", exchange=0.2)), run="synthetic")
    assert b.mass_exchange == pytest.approx(0.02)
    assert b.residual == pytest.approx(-0.03 - 0.005 + 0.04 - 0.02)


def test_wrong_columns_are_refused(tmp_path):
    path = tmp_path / "energy.txt"
    path.write_text("# time kinetic thermal\n0 1 2\n1 1 2\n")
    with pytest.raises(ValueError, match="unexpected columns"):
        eb.read_energy(path)


def test_cli_reports_momentum_against_the_last_snapshot(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    _write_energy(run / "energy.txt")
    write_synthetic_snapshot(run / "snapshot_000.hdf5", n_gas=50, n_dm=50, n_star=0)
    scale = eb.momentum_scale(run)
    assert scale is not None and scale > 0
    assert eb.main([str(run)]) == 0
    out = capsys.readouterr().out
    assert "| run |" in out and f"{5.0 / scale:.2e}" in out
    assert "-3.00 %" in out and "+0.50 %" in out
