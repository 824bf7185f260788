"""A real star-forming run (a cold dense gas box, star formation and
enrichment on) writes snapshots that pass the format checker, whose stars
yt and pynbody load with formation times and metallicities in physical
units, and whose sfr.txt holds what mpsph.table1 reads."""

import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

from mpsph.snapcheck import check_snapshot

BIN = pathlib.Path(os.environ.get("MPSPH_BINARY_DIR", "build")).resolve()
MPSPH = BIN / "mpsph"
MPSPH_IC = BIN / "mpsph-ic"

pytestmark = pytest.mark.skipif(not MPSPH.exists(), reason="mpsph not built")

H = 0.7
UNIT_TIME_S = 3.085678e21 / 1e5


@pytest.fixture(scope="module")
def star_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("stars")
    # 10^3 gas particles at 10 rho* (h = 0.7) and 10^4 K, periodic, no gravity
    r = subprocess.run([str(MPSPH_IC), "lattice", "--n-per-side", "10", "--box", "10", "--density", "2.1101775e-3",
                        "--pressure", "0.29613", "--hubble", "0.7", "--output", str(d / "ics.hdf5")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (d / "run.param").write_text(
        f"InitCondFile {d / 'ics.hdf5'}\nOutputDir {d / 'out'}\nTimeMax 0.08\nTimeBetSnapshot 0.08\n"
        "GravityOn 0\nBoxSize 10\nHubbleParam 0.7\nSofteningComovingClass0 0.01\nMaxSizeTimestep 0.002\n"
        "StarFormationOn 1\nStarFormationConvergentFlow 0\nChemistryOn 1\nChemistrySNIaDelayMin 0.05\n"
        "ChemistrySNIaDelayMax 0.06\n")
    r = subprocess.run([str(MPSPH), "run", str(d / "run.param")], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return d / "out"


def test_snapshot_passes_the_format_checker(star_run):
    problems = check_snapshot(star_run / "snapshot_001.hdf5")
    assert problems == [], problems


def test_stars_carry_birth_time_metallicity_and_elements(star_run):
    with h5py.File(star_run / "snapshot_001.hdf5", "r") as f:
        s, g = f["PartType4"], f["PartType0"]
        n = len(s["Masses"])
        assert n > 100
        tform = s["StellarFormationTime"][:]
        # stored h-free (spec 1.1): code time / h, in U_t
        assert np.all((tform > 0) & (tform <= 0.08 / H + 1e-7))
        # Z = 1 - X - Y for gas and stars, and the nine core elements where yt looks for them
        for grp in (g, s):
            x = grp["ElementAbundance/Hydrogen"][:].astype(np.float64)
            y = grp["ElementAbundance/Helium"][:].astype(np.float64)
            np.testing.assert_allclose(grp["Metallicity"][:], 1 - x - y, atol=2e-7)
        assert set(f["PartType0/ElementAbundance"].keys()) == {
            "Hydrogen", "Helium", "Carbon", "Nitrogen", "Oxygen", "Neon", "Magnesium", "Silicon", "Iron"}
        assert set(f["PartType0/ElementAbundanceExtra"].keys()) == {"Sulphur", "Calcium", "Other"}
        # enrichment happened: gas holds iron, stars born late carry some
        assert g["ElementAbundance/Iron"][:].max() > 0
        assert f["Config"].attrs["STARFORMATION"].decode() == "stochastic-s06"
        assert f["Config"].attrs["CHEMISTRY"].decode() == "ww95-w7-12species"


def test_yt_loads_stars_with_physical_times_and_metallicity(star_run):
    yt = pytest.importorskip("yt")
    from mpsph.snapshot import load_yt
    yt.set_log_level(40)
    path = star_run / "snapshot_001.hdf5"
    ds = load_yt(path)
    ad = ds.all_data()
    with h5py.File(path, "r") as f:
        tform = f["PartType4/StellarFormationTime"][:].astype(np.float64)
        z = f["PartType4/Metallicity"][:].astype(np.float64)
        ids = f["PartType4/ParticleIDs"][:]
    order = np.argsort(ids)
    yt_order = np.argsort(ad["PartType4", "ParticleIDs"].d)
    np.testing.assert_allclose(ad["PartType4", "Metallicity"].d[yt_order], z[order], rtol=1e-6)
    fe = ad["PartType0", "Iron"].d
    assert fe.max() > 0
    # formation time: stored as h-free, yt reads it as it is
    t_yt = ad["PartType4", "StellarFormationTime"].d[yt_order]
    np.testing.assert_allclose(t_yt, tform[order], rtol=1e-6)
    assert float(ds.current_time.to("s")) == pytest.approx(0.08 * UNIT_TIME_S / H, rel=1e-6)


def test_pynbody_loads_stars_with_physical_tform_and_metals(star_run):
    pytest.importorskip("pynbody")
    from mpsph.snapshot import load_pynbody
    path = star_run / "snapshot_001.hdf5"
    s = load_pynbody(path)
    with h5py.File(path, "r") as f:
        tform = f["PartType4/StellarFormationTime"][:].astype(np.float64)
        z = f["PartType4/Metallicity"][:].astype(np.float64)
        ids = f["PartType4/ParticleIDs"][:]
    order = np.argsort(ids)
    p_order = np.argsort(np.asarray(s.s["iord"]))
    gyr = np.asarray(s.s["tform"].in_units("Gyr"))[p_order]
    # stored h-free (spec 1.1): stored x UnitTime_in_s is physical, as yt reads it
    want = tform[order] * UNIT_TIME_S / 3.15576e16
    np.testing.assert_allclose(gyr, want, rtol=1e-3)
    np.testing.assert_allclose(np.asarray(s.s["metals"])[p_order], z[order], rtol=1e-6)
    assert np.asarray(s.g["Fe"]).max() > 0


def test_sfr_log_has_the_columns_table1_reads(star_run):
    from mpsph.sfrlog import read_sfr
    cols = read_sfr(star_run / "sfr.txt")
    for c in ("time", "sfr_msun_per_yr", "stellar_mass_formed", "stars_spawned", "snii_events", "snia_events",
              "sn_energy_erg", "produced_Fe"):
        assert c in cols, c
    assert cols["stellar_mass_formed"][-1] > 0
    assert cols["snia_events"].sum() > 0
