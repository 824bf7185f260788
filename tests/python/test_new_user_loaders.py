"""yt and pynbody "right out of the box" (issue 21 item 5): a new user's plain
``yt.load(path)`` and ``pynbody.load(path)``, no unit_base, no helper, on what
the code itself writes (an IC from ``mpsph-ic collapse`` and the snapshots of
a short adiabatic run at HubbleParam 0.7), give the physical masses, lengths,
densities, temperatures, softenings and times that the file's own unit
attributes imply. The reference numbers are computed here with h5py from the
stored numbers and ``/Units`` (spec 1.1, docs/snapshot-format.md section 6:
physical = stored x CGSConversionFactor in non-comoving files).

The one difference allowed is yt's solar mass: without unit_base yt takes the
mass unit as 1e10 of its own Msun (1.98841586e33 g) where the file says
UnitMass_in_g = 1.989e43 g; the tests pin that ratio exactly, so an h error
(a factor 0.7) or any other unit error fails them.
"""

import os
import pathlib
import subprocess
import warnings

import h5py
import numpy as np
import pytest

yt = pytest.importorskip("yt")
pynbody = pytest.importorskip("pynbody")

from mpsph.snapcheck import check_snapshot  # noqa: E402
from mpsph.snapshot import load_pynbody, load_yt  # noqa: E402

yt.set_log_level(40)

BIN = pathlib.Path(os.environ.get("MPSPH_BINARY_DIR", "build")).resolve()
MPSPH = BIN / "mpsph"
MPSPH_IC = BIN / "mpsph-ic"
pytestmark = pytest.mark.skipif(not MPSPH.exists(), reason="mpsph not built")

H = 0.7
GYR_S = 3.15576e16          # Julian Gyr, pynbody's Gyr
PYNBODY_MSOL_G = 1.98842e33


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """mpsph-ic collapse (default --hubble 0.7) and two steps of the adiabatic collapse."""
    d = tmp_path_factory.mktemp("newuser")
    r = subprocess.run([str(MPSPH_IC), "collapse", "--ngas", "500", "--output", str(d / "ics.hdf5")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (d / "run.param").write_text(
        f"InitCondFile {d / 'ics.hdf5'}\nOutputDir {d / 'out'}\nTimeMax 0.02\nTimeBetSnapshot 0.02\n"
        "HubbleParam 0.7\nSofteningComovingClass0 0.75\nSofteningComovingClass1 1.5\nDesNumNgb 32\n"
        "MaxNumNgbDeviation 2\n")
    r = subprocess.run([str(MPSPH), "run", str(d / "run.param")], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return d


def truth(path):
    """The file's own numbers: stored values x its /Units, per type, sorted by ID."""
    with h5py.File(path, "r") as f:
        u = {k: float(v) for k, v in f["Units"].attrs.items()}
        hdr = dict(f["Header"].attrs)
        par = dict(f["Parameters"].attrs)
        out = {"units": u, "header": hdr, "parameters": par}
        for t in (0, 1):
            g = f[f"PartType{t}"]
            k = np.argsort(g["ParticleIDs"][:])
            d = {"ids": g["ParticleIDs"][:][k],
                 "mass_g": g["Masses"][:][k].astype(np.float64) * g["Masses"].attrs["CGSConversionFactor"],
                 "pos_cm": g["Coordinates"][:][k] * g["Coordinates"].attrs["CGSConversionFactor"],
                 "vel_cm_s": g["Velocities"][:][k].astype(np.float64) * u["UnitVelocity_in_cm_per_s"]}
            for name in ("Masses", "Coordinates"):
                assert g[name].attrs["h-scale-exponent"] == 0.0 and g[name].attrs["aexp-scale-exponent"] == 0.0
            if t == 0:
                if "Density" in g:          # not in ICs
                    d["rho_cgs"] = g["Density"][:][k].astype(np.float64) * g["Density"].attrs["CGSConversionFactor"]
                d["temp_k"] = g["Temperature"][:][k].astype(np.float64)
                d["u_cgs"] = g["InternalEnergy"][:][k].astype(np.float64) * u["UnitVelocity_in_cm_per_s"] ** 2
            out[t] = d
        out["time_s"] = float(hdr["Time"]) * u["UnitTime_in_s"]
    return out


def yt_msun_ratio(units):
    """yt's raw mass unit over the file's: 1e10 yt-Msun / UnitMass_in_g (0.99970631 for 1.989e43 g)."""
    return 1e10 * float(yt.YTQuantity(1.0, "Msun").to("g")) / units["UnitMass_in_g"]


def yt_by_id(ad, ptype, field, unit):
    order = np.argsort(ad[ptype, "ParticleIDs"].d)
    return ad[ptype, field].to(unit).d[order]


SNAPSHOTS = ["out/snapshot_000.hdf5", "out/snapshot_001.hdf5", "ics.hdf5"]


@pytest.mark.parametrize("name", SNAPSHOTS)
def test_raw_yt_load_gives_the_files_physical_values(run, name):
    path = run / name
    want = truth(path)
    ds = yt.load(str(path))                  # exactly as a new user would
    assert type(ds).__name__ == "GadgetHDF5Dataset"
    assert ds.cosmological_simulation == 0
    ad = ds.all_data()
    r = yt_msun_ratio(want["units"])
    assert r == pytest.approx(0.9997063, abs=1e-7)
    for t in (0, 1):
        p = f"PartType{t}"
        np.testing.assert_allclose(yt_by_id(ad, p, "Masses", "g"), want[t]["mass_g"] * r, rtol=1e-6)
        # yt's kpc is 3.0856775814913673e21 cm, the file's 3.085678e21: 1.4e-7 apart
        np.testing.assert_allclose(yt_by_id(ad, p, "Coordinates", "cm"), want[t]["pos_cm"], rtol=3e-7)
        np.testing.assert_allclose(yt_by_id(ad, p, "Velocities", "cm/s"), want[t]["vel_cm_s"], rtol=1e-6)
    if "rho_cgs" in want[0]:
        np.testing.assert_allclose(yt_by_id(ad, "PartType0", "Density", "g/cm**3"),
                                   want[0]["rho_cgs"] * r, rtol=1e-6)
    np.testing.assert_allclose(yt_by_id(ad, "PartType0", "Temperature", "K"), want[0]["temp_k"], rtol=1e-6)
    np.testing.assert_allclose(yt_by_id(ad, "PartType0", "InternalEnergy", "cm**2/s**2"),
                               want[0]["u_cgs"], rtol=1e-6)
    if name != "ics.hdf5":                   # Header/Time of ICs is not used (spec section 9)
        assert float(ds.current_time.to("s")) == pytest.approx(want["time_s"], rel=3e-7)


@pytest.mark.parametrize("name", SNAPSHOTS)
def test_raw_pynbody_load_gives_the_files_physical_values(run, name):
    path = run / name
    want = truth(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = pynbody.load(str(path))          # exactly as a new user would
        total = s.gas["mass"].sum().in_units("Msol")
        temp = np.asarray(s.gas["temp"])
        pos = s.gas["pos"].in_units("kpc")
    assert not [str(w.message) for w in caught if "unit" in str(w.message).lower()]
    assert type(s).__name__ == "GadgetHDFSnap"
    assert s.properties["h"] == pytest.approx(H)
    assert float(total) == pytest.approx(want[0]["mass_g"].sum() / PYNBODY_MSOL_G, rel=1e-6)
    order = np.argsort(np.asarray(s.gas["iord"]))
    np.testing.assert_allclose(np.asarray(pos)[order], want[0]["pos_cm"] / 3.0856775814913673e21, rtol=3e-7)
    if "rho_cgs" in want[0]:
        np.testing.assert_allclose(np.asarray(s.gas["rho"].in_units("g cm**-3"))[order], want[0]["rho_cgs"],
                                   rtol=1e-6)
    np.testing.assert_allclose(temp[order], want[0]["temp_k"], rtol=1e-7)
    np.testing.assert_allclose(np.asarray(s.dm["mass"].in_units("g")), np.sort(want[1]["mass_g"]), rtol=1e-6)
    if name != "ics.hdf5":
        assert float(s.properties["time"].in_units("s")) == pytest.approx(want["time_s"], rel=1e-12)
        # eps from the softening parameters: the run's 0.75 and 1.5 h^-1 kpc, physical
        par = want["parameters"]
        assert par["SofteningComovingClass0"] == pytest.approx(0.75 / H, rel=1e-15)
        assert par["SofteningMaxPhysClass0"] == par["SofteningComovingClass0"]
        np.testing.assert_allclose(np.asarray(s.gas["eps"].in_units("cm")),
                                   0.75 / H * want["units"]["UnitLength_in_cm"], rtol=1e-12)
        np.testing.assert_allclose(np.asarray(s.dm["eps"].in_units("cm")),
                                   1.5 / H * want["units"]["UnitLength_in_cm"], rtol=1e-12)


def test_ic_and_first_snapshot_hold_the_same_particles(run):
    """ics.hdf5 carries the run's HubbleParam, so the same particles keep their mass and size."""
    ic, s0 = truth(run / "ics.hdf5"), truth(run / "out/snapshot_000.hdf5")
    assert ic["header"]["HubbleParam"] == s0["header"]["HubbleParam"] == pytest.approx(H)
    for t in (0, 1):
        np.testing.assert_array_equal(ic[t]["ids"], s0[t]["ids"])
        np.testing.assert_allclose(s0[t]["mass_g"], ic[t]["mass_g"], rtol=1e-6)
        np.testing.assert_allclose(s0[t]["pos_cm"], ic[t]["pos_cm"], rtol=1e-12)
    # and the collapse's own numbers: 1e12 h^-1 Msun in all, R = 100 h^-1 kpc
    m_total = ic[0]["mass_g"].sum() + ic[1]["mass_g"].sum()
    assert m_total == pytest.approx(1e12 * 1.989e33 / H, rel=1e-6)
    r_max = max(np.linalg.norm(ic[t]["pos_cm"], axis=1).max() for t in (0, 1))
    assert r_max == pytest.approx(100 * 3.085678e21 / H, rel=0.02)


def test_adiabatic_run_has_temperature_from_the_code_convention(run):
    """No cooling module, still a Temperature for gas: T(u) of core/units.hpp gas_temperature
    (mu_ionised = 0.588 above 1e4 K)."""
    want = truth(run / "out/snapshot_001.hdf5")
    from mpsph import constants as c
    t_ionised = want[0]["u_cgs"] * (c.GAMMA - 1) * c.MU_IONISED * c.PROTON_MASS_G / c.BOLTZMANN_CGS
    assert np.all(t_ionised > 1e4)
    np.testing.assert_allclose(want[0]["temp_k"], t_ionised, rtol=1e-6)


def test_helpers_agree_with_the_raw_loaders(run):
    """load_yt/load_pynbody add only what the readers cannot take from the file; time, lengths
    and (up to yt's Msun) masses are the raw loaders' numbers, and the two helpers agree on time."""
    path = run / "out/snapshot_001.hdf5"
    raw, ds = yt.load(str(path)), load_yt(path)
    # the helper passes the file's exact U_L and U_M; raw yt uses its kpc (1.4e-7 off) and Msun
    kpc = 3.085678e21 / float(yt.YTQuantity(1.0, "kpc").to("cm"))
    assert float(ds.current_time.to("s")) == pytest.approx(float(raw.current_time.to("s")) * kpc, rel=1e-12)
    a, b = ds.all_data(), raw.all_data()
    np.testing.assert_allclose(yt_by_id(a, "PartType0", "Coordinates", "cm"),
                               yt_by_id(b, "PartType0", "Coordinates", "cm") * kpc, rtol=1e-12)
    r = yt_msun_ratio(truth(path)["units"])
    np.testing.assert_allclose(yt_by_id(a, "PartType0", "Masses", "g") * r,
                               yt_by_id(b, "PartType0", "Masses", "g"), rtol=1e-12)
    assert ds.periodicity == (False, False, False)       # the helper's bounding box
    s, sraw = load_pynbody(path), pynbody.load(str(path))
    t_pn = float(s.properties["time"].in_units("s"))
    assert t_pn == pytest.approx(float(sraw.properties["time"].in_units("s")), rel=1e-12)
    assert t_pn == pytest.approx(float(ds.current_time.to("s")), rel=3e-7)
    np.testing.assert_allclose(np.asarray(s.gas["smooth"]) * 2, np.asarray(sraw.gas["smooth"]), rtol=1e-7)


def test_raw_yt_isolated_domain_after_index(run):
    """What yt 4.4.3 cannot take from any GADGET HDF5 file: it hard-codes periodicity
    (GadgetDataset._parse_parameter_file) and, with BoxSize = 0, knows the domain only once the
    index is built (particle extent x 1.05). Pinned here so a yt change shows up; load_yt passes
    a bounding_box, which makes the domain known at once and non-periodic."""
    path = run / "out/snapshot_001.hdf5"
    ds = yt.load(str(path))
    assert ds.periodicity == (True, True, True)
    ds.index
    want = truth(path)
    lo = ds.domain_left_edge.to("cm").d
    hi = ds.domain_right_edge.to("cm").d
    for t in (0, 1):
        assert np.all(want[t]["pos_cm"] >= lo) and np.all(want[t]["pos_cm"] <= hi)
    helper = load_yt(path)
    assert helper.periodicity == (False, False, False)
    for t in (0, 1):
        assert np.all(want[t]["pos_cm"] > helper.domain_left_edge.to("cm").d)
        assert np.all(want[t]["pos_cm"] < helper.domain_right_edge.to("cm").d)


def test_ic_with_another_hubble_param_is_refused(run, tmp_path):
    """Same numbers, other h: the run stops with a message instead of rescaling silently."""
    r = subprocess.run([str(MPSPH_IC), "collapse", "--ngas", "500", "--hubble", "1",
                        "--output", str(tmp_path / "ics.hdf5")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (tmp_path / "run.param").write_text(
        f"InitCondFile {tmp_path / 'ics.hdf5'}\nOutputDir {tmp_path / 'out'}\nTimeMax 0.01\n"
        "HubbleParam 0.7\nSofteningComovingClass0 0.75\nSofteningComovingClass1 1.5\n")
    r = subprocess.run([str(MPSPH), "run", str(tmp_path / "run.param")], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode != 0
    assert "HubbleParam 1 differs from the run's 0.7" in r.stderr
    assert "mpsph-ic --hubble 0.7" in r.stderr


def test_milkyway_ic_with_its_model_group_loads_unchanged(tmp_path):
    # mpsph-ic milkyway writes /ICModel (spec section 9); the checker accepts it
    # in ICs and both readers load the file's four particle types as they are.
    path = tmp_path / "mw.hdf5"
    r = subprocess.run([str(MPSPH_IC), "milkyway", "--scale-particles", "0.05", "--output", str(path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert check_snapshot(path, ic=True) == []
    with h5py.File(path, "r") as f:
        assert "ICModel" in f and len(f["ICModel"].attrs) > 0
        u = float(f["Units"].attrs["UnitMass_in_g"])
        want = {t: f[f"PartType{t}/Masses"][:].astype(np.float64).sum() * u for t in (0, 1, 2, 3)}
    ad = yt.load(str(path)).all_data()
    r = yt_msun_ratio({"UnitMass_in_g": u})
    for t, m in want.items():
        assert float(ad[f"PartType{t}", "Masses"].sum().to("g")) == pytest.approx(m * r, rel=1e-6)
    s = pynbody.load(str(path))
    assert float(s.gas["mass"].sum().in_units("g")) == pytest.approx(want[0], rel=1e-5)
    # pynbody's default [gadgethdf-type-mapping] counts PartType2/3 (old disc and
    # bulge stars) as dm (docs/ics.md says how to map them to stars)
    assert float(s.dm["mass"].sum().in_units("g")) == pytest.approx(want[1] + want[2] + want[3], rel=1e-5)
