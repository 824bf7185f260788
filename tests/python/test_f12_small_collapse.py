"""The suite's F12-0.5 row at 2000 + 2000 particles to 0.3 h^-1 Gyr (issue 15, item 7).

One real run with the parameters of params/paper/F12-0.5.param (only the IC,
the output folder and the end time differ): stars form, supernova energy goes
half to the hot phase and half to cold reservoirs, reservoirs are promoted,
metals reach the hot phase, and the mass, metal and energy budgets close.
About 10 s on one core, so it runs with the quick tests; the full suite is
scripts/paper-suite (docs/validation.md).
"""

import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

from mpsph import table1
from mpsph.energy_budget import budget, read_energy
from mpsph.sfrlog import read_sfr

REPO = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("MPSPH_BINARY_DIR", "build")).resolve()
MPSPH, MPSPH_IC = BIN / "mpsph", BIN / "mpsph-ic"
pytestmark = pytest.mark.skipif(not MPSPH.exists(), reason="mpsph not built")

T_END_GYR = 0.3
TIME_UNIT_GYR = 0.97803  # code time unit in h^-1 Gyr (make_paper_series.py)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("f12")
    r = subprocess.run([str(MPSPH_IC), "collapse", "--mass", "1e12", "--ngas", "2000", "--seed", "1",
                        "--output", str(d / "ics.hdf5")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    t_end = T_END_GYR / TIME_UNIT_GYR
    lines = []
    for line in (REPO / "params/paper/F12-0.5.param").read_text().splitlines():
        key = line.split()[0] if line.strip() and not line.startswith("%") else None
        replace = {"InitCondFile": d / "ics.hdf5", "OutputDir": d / "out", "TimeMax": t_end,
                   "TimeBetSnapshot": t_end / 3}
        lines.append(f"{key} {replace[key]}" if key in replace else line)
    (d / "f12.param").write_text("\n".join(lines) + "\n")
    r = subprocess.run([str(MPSPH), "run", str(d / "f12.param")], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    return d / "out"


def last_row(path):
    names = path.read_text().splitlines()[0].lstrip("#").split()
    return dict(zip(names, np.loadtxt(path, ndmin=2, comments="#")[-1]))


def last_snapshot(out):
    return sorted(out.glob("snapshot_*.hdf5"))[-1]


def test_stars_formed_and_the_snapshot_holds_what_sfr_txt_says(run):
    sfr = read_sfr(run / "sfr.txt")
    formed = sfr["stellar_mass_formed"][-1]
    with h5py.File(last_snapshot(run), "r") as f:
        h = f["Header"].attrs["HubbleParam"]
        initial = f["PartType4/InitialMass"][:].astype(np.float64).sum() * h  # stored h-free
        n_star = len(f["PartType4/InitialMass"])
    assert formed > 0 and n_star == sfr["stars_spawned"].sum() > 10  # (stars_spawned is per step)
    assert initial == pytest.approx(formed, rel=1e-6)


def test_half_the_supernova_energy_goes_hot_and_the_reservoirs_balance(run):
    fb = last_row(run / "feedback.txt")
    e_sn = fb["E_snii"] + fb["E_snia"]
    assert e_sn > 0 and fb["E_lost_no_gas"] == 0
    # eps_c = 0.5, eps_r = 0: half into hot gas, half into cold reservoirs, except
    # that a phase with no neighbour of the star passes its share to the other
    assert fb["E_hot"] + fb["E_to_reservoirs"] == pytest.approx(e_sn, rel=1e-12)
    assert 0.25 * e_sn < fb["E_hot"] < 0.75 * e_sn
    # every unit put into a reservoir is still held, was promoted, or is booked as lost or noise
    out = fb["E_promoted"] + fb["E_reservoir_total"] + fb["E_noise"] + fb["E_sf_lost"]
    assert out == pytest.approx(fb["E_to_reservoirs"], rel=1e-9)
    assert fb["promotions"] >= 1 and fb["E_promoted"] > 0
    with h5py.File(last_snapshot(run), "r") as f:
        counts = f["PartType0/PromotionCount"][:]
    assert 1 <= np.count_nonzero(counts) and counts.sum() <= fb["promotions"]


def test_metals_reach_the_hot_phase(run):
    fr = table1.snapshot_fractions(table1.load(last_snapshot(run)))
    # without energy feedback (D12) f_met^hot stays ~0.002 (docs/validation.md)
    assert fr.fmet_hot > 0.1
    assert 0 < fr.mstar_over_mbar < 0.2


def test_mass_and_metal_budgets_close(run):
    sfr = last_row(run / "sfr.txt")
    produced = {k[len("produced_"):]: v for k, v in sfr.items() if k.startswith("produced_")}
    metals_produced = sum(v for k, v in produced.items() if k not in ("H", "He"))
    with h5py.File(sorted(run.glob("snapshot_*.hdf5"))[0], "r") as f:
        h = f["Header"].attrs["HubbleParam"]
        m0 = f["PartType0/Masses"][:].astype(np.float64).sum() * h
        z0 = (f["PartType0/Masses"][:].astype(np.float64) * f["PartType0/Metallicity"][:]).sum() * h
    with h5py.File(last_snapshot(run), "r") as f:
        parts = [f[p] for p in ("PartType0", "PartType4")]
        mass = sum(p["Masses"][:].astype(np.float64).sum() for p in parts) * h
        metals = sum((p["Masses"][:].astype(np.float64) * p["Metallicity"][:]).sum() for p in parts) * h
    assert mass == pytest.approx(m0, rel=1e-6)                  # baryons neither made nor lost
    assert sum(produced.values()) == pytest.approx(0, abs=1e-9 * m0)  # mass return only reshuffles species
    assert metals_produced > 0
    assert metals == pytest.approx(z0 + metals_produced, rel=1e-5)


def test_energy_budget_closes_within_the_integration_error(run):
    b = budget(read_energy(run / "energy.txt"), run="F12-0.5 2000")
    assert b.injected > 0.005 and b.radiated > 0.005
    # total + radiated - injected changes by the decoupling terms energy.txt
    # books (density renewal, docs/model.md) and the integrator's error. Seeds
    # 1-4 (binary of dbe2188): drift -0.52 .. +0.46 %, residual +0.28 .. +0.38 %,
    # injected 1.38 .. 1.57 %; a lost or doubled injection would exceed both bounds.
    assert abs(b.drift) < b.injected
    assert abs(b.residual) < 0.5 * b.injected


def test_every_snapshot_holds_the_potential_of_its_own_time(run):
    # energy.txt's potential energy is 1/2 sum m Phi at the same time; a
    # snapshot written before the potentials were computed holds the previous
    # statistics time's (t = 0: zeros) and fails this
    energy = read_energy(run / "energy.txt")
    for path in sorted(run.glob("snapshot_*.hdf5")):
        with h5py.File(path, "r") as f:
            h, t = f["Header"].attrs["HubbleParam"], f["Header"].attrs["Time"] * f["Header"].attrs["HubbleParam"]
            e_pot = sum(0.5 * (f[p]["Masses"][:].astype(np.float64) * h * f[p]["Potential"][:]).sum()
                        for p in ("PartType0", "PartType1", "PartType4") if p in f)
        row = int(np.argmin(np.abs(energy["time"] - t)))
        assert abs(energy["time"][row] - t) < 1e-6
        assert e_pot == pytest.approx(energy["potential"][row], rel=1e-5), path.name
