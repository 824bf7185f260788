"""pynbody reads our snapshots as GadgetHDFSnap with the units of snapshot-format.md
section 10 and without unit warnings (section 11.3)."""

import warnings

import numpy as np
import pytest

pynbody = pytest.importorskip("pynbody")
from pynbody import units as U  # noqa: E402
from pynbody.snapshot.gadgethdf import GadgetHDFSnap  # noqa: E402

from mpsph.snapshot import load_pynbody  # noqa: E402
from mpsph.testing import write_synthetic_snapshot  # noqa: E402


@pytest.fixture(scope="module")
def iso(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("pn_iso") / "snapshot_000.hdf5",
                                    hubble=0.7)


@pytest.fixture(scope="module")
def cosmo(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("pn_cos") / "snapshot_001.hdf5",
                                    comoving=True, hubble=0.7)


@pytest.fixture(scope="module")
def two(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("pn_two") / "snapshot_002.hdf5",
                                    nfiles=2, hubble=0.7)


def same_unit(actual, expected: str) -> bool:
    """True if the units agree including their a and h powers."""
    try:
        return abs((actual / U.Unit(expected)).dimensionless_constant() - 1.0) < 1e-10
    except U.UnitsException:
        return False


def by_id(fam, name, units=None):
    arr = fam[name] if units is None else fam[name].in_units(units)
    return np.asarray(arr, dtype=np.float64)[np.argsort(np.asarray(fam["iord"]))]


def truth_by_id(s, t, name):
    d = s.particles[t]
    return d[name][np.argsort(d["ParticleIDs"])].astype(np.float64)


def load_everything(path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        snap = load_pynbody(path)
        for fam in snap.families():
            for key in snap[fam].loadable_keys():
                snap[fam][key]
    return snap, [str(w.message) for w in caught]


def test_loads_as_gadgethdf_without_unit_warnings(iso):
    snap, msgs = load_everything(iso.pynbody_path)
    assert type(snap) is GadgetHDFSnap
    assert not [m for m in msgs if "Unable to infer units" in m], msgs
    assert not [m for m in msgs if "unit" in m.lower() and "dimensionless" not in m.lower()], msgs


def test_units_of_standard_arrays(iso):
    """Non-comoving run (spec 1.1): h-free, so no h and no a in any unit."""
    s = load_pynbody(iso.pynbody_path)
    u = iso.units
    assert same_unit(s["pos"].units, f"{u.length_cm!r} cm")
    assert same_unit(s["vel"].units, f"{u.velocity_cm_s!r} cm s**-1")
    assert same_unit(s["mass"].units, f"{u.mass_g!r} g")
    assert same_unit(s.g["rho"].units, f"{u.density_cgs!r} g cm**-3")
    assert same_unit(s.g["u"].units, f"{u.velocity_cm_s**2!r} cm**2 s**-2")
    assert same_unit(s.g["StarFormationRate"].units, "Msol yr**-1")
    assert same_unit(s.g["Entropy"].units,
                     f"{u.mass_g ** (-2 / 3) * u.length_cm**2 * u.velocity_cm_s**2!r} "
                     "g**-2/3 cm**4 s**-2")
    assert same_unit(s.g["HotPhaseReservoirEnergy"].units, f"{u.energy_cgs!r} erg")
    assert same_unit(s.s["InitialMass"].units, f"{u.mass_g!r} g")
    assert same_unit(s.g["temp"].units, "K")


def test_physical_values_from_units_group(iso):
    s = load_pynbody(iso.pynbody_path)
    u, h = iso.units, iso.hubble
    assert s.properties["h"] == pytest.approx(0.7)
    np.testing.assert_allclose(by_id(s.g, "pos", "cm"),
                               truth_by_id(iso, 0, "Coordinates") * u.length_cm, rtol=1e-12)
    np.testing.assert_allclose(by_id(s.g, "mass", "g"),
                               truth_by_id(iso, 0, "Masses") * u.mass_g, rtol=1e-6)
    np.testing.assert_allclose(np.asarray(s.dm["mass"].in_units("g")),
                               iso.mass_table[1] * u.mass_g, rtol=1e-6)
    np.testing.assert_allclose(by_id(s.g, "rho", "g cm**-3"),
                               truth_by_id(iso, 0, "Density") * u.density_cgs, rtol=1e-6)


def test_time_tform_and_smooth_helpers(iso):
    s = load_pynbody(iso.pynbody_path)
    u = iso.units
    assert float(s.properties["time"].in_units("s")) == pytest.approx(iso.time * u.time_s, rel=1e-12)
    np.testing.assert_allclose(by_id(s.s, "tform", "s"),
                               truth_by_id(iso, 4, "StellarFormationTime") * u.time_s, rtol=1e-6)
    np.testing.assert_allclose(by_id(s.g, "smooth"),
                               truth_by_id(iso, 0, "SmoothingLength") / 2, rtol=1e-7)


def test_feh_computable(iso):
    s = load_pynbody(iso.pynbody_path)
    feh = by_id(s.s, "feh")
    fe = truth_by_id(iso, 4, "ElementAbundance/Iron")
    hyd = truth_by_id(iso, 4, "ElementAbundance/Hydrogen")
    assert np.all(np.isfinite(feh))
    # pynbody's solar normalisation cancels in differences
    np.testing.assert_allclose(feh - feh[0], np.log10(fe / hyd) - np.log10(fe[0] / hyd[0]), atol=1e-5)


def test_comoving_snapshot_factors(cosmo):
    snap, msgs = load_everything(cosmo.pynbody_path)
    assert type(snap) is GadgetHDFSnap
    assert not [m for m in msgs if "Unable to infer units" in m], msgs
    u, h, a = cosmo.units, cosmo.hubble, cosmo.time
    assert snap.properties["a"] == pytest.approx(a)
    assert same_unit(snap["pos"].units, f"{u.length_cm!r} cm a h**-1")
    assert same_unit(snap["vel"].units, f"{u.velocity_cm_s!r} cm s**-1 a**1/2")
    assert same_unit(snap["mass"].units, f"{u.mass_g!r} g h**-1")
    assert same_unit(snap.g["rho"].units, f"{u.density_cgs!r} g cm**-3 h**2 a**-3")
    assert same_unit(snap.g["StarFormationRate"].units, "Msol yr**-1")
    assert same_unit(snap.g["Entropy"].units,
                     f"{u.mass_g ** (-2 / 3) * u.length_cm**2 * u.velocity_cm_s**2!r} "
                     "g**-2/3 cm**4 s**-2 h**-4/3")
    assert same_unit(snap.g["u"].units, f"{u.velocity_cm_s**2!r} cm**2 s**-2")
    np.testing.assert_allclose(by_id(snap.g, "pos", "cm"),
                               truth_by_id(cosmo, 0, "Coordinates") * u.length_cm * a / h, rtol=1e-12)
    np.testing.assert_allclose(by_id(snap.g, "vel", "cm s**-1"),
                               truth_by_id(cosmo, 0, "Velocities") * u.velocity_cm_s * np.sqrt(a),
                               rtol=1e-6)
    np.testing.assert_allclose(by_id(snap.s, "aform"), truth_by_id(cosmo, 4, "StellarFormationTime"))


def test_two_file_snapshot_loads_all_pieces(two):
    for path in (two.pynbody_path, two.files[0]):
        s = load_pynbody(path)
        assert type(s) is GadgetHDFSnap
        assert len(s.g) == 200 and len(s.dm) == 300 and len(s.s) == 50
        np.testing.assert_array_equal(np.sort(np.asarray(s["iord"])),
                                      np.arange(1, 551, dtype=np.uint64))
        np.testing.assert_allclose(by_id(s.s, "mass", "g"),
                                   truth_by_id(two, 4, "Masses") * two.units.mass_g, rtol=1e-6)


def test_raw_pynbody_load_as_a_new_user(iso):
    """pynbody.load(path) and nothing else: the arrays the issue names work and hold the
    physical values of the stored numbers and /Units."""
    u = iso.units
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = pynbody.load(str(iso.pynbody_path))
        total = float(s.gas["mass"].sum().in_units("Msol"))
        eps_gas = np.asarray(s.gas["eps"].in_units("kpc"))
        eps_dm = np.asarray(s.dm["eps"].in_units("kpc"))
        temp = by_id(s.gas, "temp")
        t_gyr = float(s.properties["time"].in_units("Gyr"))
    assert not [str(w.message) for w in caught if "unit" in str(w.message).lower()]
    assert total == pytest.approx(iso.particles[0]["Masses"].astype(np.float64).sum() * u.mass_g
                                  / float(U.Msol.in_units("g")), rel=1e-6)
    kpc = float(U.kpc.in_units("cm"))
    np.testing.assert_allclose(eps_gas, 0.5 * u.length_cm / kpc, rtol=1e-12)   # SofteningComovingClass0
    np.testing.assert_allclose(eps_dm, 1.0 * u.length_cm / kpc, rtol=1e-12)
    np.testing.assert_allclose(temp, truth_by_id(iso, 0, "Temperature"), rtol=1e-7)
    assert t_gyr == pytest.approx(iso.time * u.time_s / 3.15576e16, rel=1e-12)
    np.testing.assert_allclose(by_id(s.g, "pos", "kpc"), truth_by_id(iso, 0, "Coordinates") * u.length_cm / kpc,
                               rtol=1e-12)
    np.testing.assert_allclose(by_id(s.g, "rho", "g cm**-3"),
                               truth_by_id(iso, 0, "Density") * u.density_cgs, rtol=1e-6)


def test_warning_detection_is_live(tmp_path):
    """Without VarDescription pynbody does warn: the no-warning test above can fail."""
    import h5py
    s = write_synthetic_snapshot(tmp_path / "snapshot_009.hdf5")
    with h5py.File(s.files[0], "r+") as f:
        del f["PartType0/Entropy"].attrs["VarDescription"]
    _, msgs = load_everything(s.pynbody_path)
    assert any("Unable to infer units" in m for m in msgs)
