"""yt reads our snapshots as GadgetHDF5Dataset with the physical values /Units imply
(snapshot-format.md sections 10 and 11.2): through load_yt, and as plain ``yt.load(path)``.
Non-comoving files (spec 1.1) store h-free numbers: physical = stored x U; comoving files
GADGET's h-scaled comoving numbers: physical = stored x U x a / h."""

import numpy as np
import pytest

yt = pytest.importorskip("yt")
from yt.frontends.gadget.data_structures import GadgetHDF5Dataset  # noqa: E402

from mpsph.snapshot import load_yt  # noqa: E402
from mpsph.testing import write_synthetic_snapshot  # noqa: E402

yt.set_log_level(40)


@pytest.fixture(scope="module")
def iso(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("yt_iso") / "snapshot_000.hdf5",
                                    hubble=0.7)


@pytest.fixture(scope="module")
def cosmo(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("yt_cos") / "snapshot_001.hdf5",
                                    comoving=True, hubble=0.7)


@pytest.fixture(scope="module")
def two(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("yt_two") / "snapshot_002.hdf5",
                                    nfiles=2, hubble=0.7)


def by_id(ad, ptype, field, units):
    order = np.argsort(ad[ptype, "ParticleIDs"].d)
    return ad[ptype, field].to(units).d[order]


def truth_by_id(s, t, name):
    d = s.particles[t]
    return d[name][np.argsort(d["ParticleIDs"])].astype(np.float64)


def test_isolated_snapshot_is_gadget_hdf5(iso):
    ds = load_yt(iso.yt_path)
    assert type(ds) is GadgetHDF5Dataset
    assert ds.cosmological_simulation == 0
    assert ds.kernel_name == "cubic"


def test_isolated_mass_and_position_match_units_group(iso):
    ds = load_yt(iso.yt_path)
    ad = ds.all_data()
    u, h = iso.units, iso.hubble
    msun_g = float(ds.quan(1.0, "Msun").to("g"))
    kpc_cm = float(ds.quan(1.0, "kpc").to("cm"))
    assert h == 0.7   # and no h anywhere below: the file is h-free
    want_m = truth_by_id(iso, 0, "Masses") * u.mass_g / msun_g
    np.testing.assert_allclose(by_id(ad, "PartType0", "Masses", "Msun"), want_m, rtol=1e-6)
    want_x = truth_by_id(iso, 0, "Coordinates") * u.length_cm / kpc_cm
    np.testing.assert_allclose(by_id(ad, "PartType0", "Coordinates", "kpc"), want_x, rtol=1e-12)
    # dark matter masses come from MassTable
    np.testing.assert_allclose(ad["PartType1", "Masses"].to("g").d,
                               iso.mass_table[1] * u.mass_g, rtol=1e-12)
    assert float(ds.current_time.to("s")) == pytest.approx(iso.time * u.time_s, rel=1e-12)


def test_isolated_thermodynamic_fields(iso):
    ad = load_yt(iso.yt_path).all_data()
    u, h = iso.units, iso.hubble
    np.testing.assert_allclose(by_id(ad, "PartType0", "InternalEnergy", "cm**2/s**2"),
                               truth_by_id(iso, 0, "InternalEnergy") * u.velocity_cm_s**2, rtol=1e-6)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Density", "g/cm**3"),
                               truth_by_id(iso, 0, "Density") * u.density_cgs, rtol=1e-6)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Temperature", "K"),
                               truth_by_id(iso, 0, "Temperature"), rtol=1e-7)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Velocities", "cm/s"),
                               truth_by_id(iso, 0, "Velocities") * u.velocity_cm_s, rtol=1e-6)


def test_element_abundances_readable(iso):
    ds = load_yt(iso.yt_path, species=True)
    ad = ds.all_data()
    np.testing.assert_array_equal(by_id(ad, "PartType0", "Hydrogen", ""),
                                  truth_by_id(iso, 0, "ElementAbundance/Hydrogen"))
    np.testing.assert_array_equal(by_id(ad, "PartType4", "Iron", ""),
                                  truth_by_id(iso, 4, "ElementAbundance/Iron"))
    np.testing.assert_array_equal(by_id(ad, "PartType0", "H_fraction", ""),
                                  truth_by_id(iso, 0, "ElementAbundance/Hydrogen"))


def test_bounding_box_contains_all_particles(iso):
    ds = load_yt(iso.yt_path)
    lo, hi = ds.domain_left_edge.d, ds.domain_right_edge.d
    for t in (0, 1, 4):
        x = iso.particles[t]["Coordinates"]
        assert np.all(x > lo) and np.all(x < hi)
    assert ds.all_data()["all", "ParticleIDs"].size == 550


def test_comoving_factors_applied_by_yt(cosmo):
    ds = load_yt(cosmo.yt_path)
    assert type(ds) is GadgetHDF5Dataset
    assert ds.cosmological_simulation == 1
    assert ds.current_redshift == pytest.approx(1.0)
    ad = ds.all_data()
    u, h, a = cosmo.units, cosmo.hubble, cosmo.time
    np.testing.assert_allclose(by_id(ad, "PartType0", "Coordinates", "cm"),
                               truth_by_id(cosmo, 0, "Coordinates") * u.length_cm * a / h, rtol=1e-12)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Masses", "g"),
                               truth_by_id(cosmo, 0, "Masses") * u.mass_g / h, rtol=1e-6)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Velocities", "cm/s"),
                               truth_by_id(cosmo, 0, "Velocities") * u.velocity_cm_s * np.sqrt(a),
                               rtol=1e-6)
    assert float(ds.domain_width[0].to("cm")) == pytest.approx(100.0 * u.length_cm * a / h, rel=1e-12)


def test_two_file_snapshot_loads_all_pieces(two):
    ds = load_yt(two.yt_path)
    assert type(ds) is GadgetHDF5Dataset
    ad = ds.all_data()
    ids = np.sort(ad["PartType0", "ParticleIDs"].d.astype(np.uint64))
    np.testing.assert_array_equal(ids, np.sort(two.particles[0]["ParticleIDs"]))
    np.testing.assert_allclose(by_id(ad, "PartType4", "Masses", "g"),
                               truth_by_id(two, 4, "Masses") * two.units.mass_g, rtol=1e-6)


# --- as a new user: yt.load(path), nothing else ------------------------------------------

def yt_msun_ratio(u):
    """yt's default mass unit (1e10 of its Msun) over the file's U_M."""
    return 1e10 * float(yt.YTQuantity(1.0, "Msun").to("g")) / u.mass_g


def test_raw_yt_load_isolated(iso):
    ds = yt.load(str(iso.yt_path))
    assert type(ds) is GadgetHDF5Dataset and ds.cosmological_simulation == 0
    ad = ds.all_data()
    u, r = iso.units, yt_msun_ratio(iso.units)
    assert r == pytest.approx(0.99970631, abs=1e-8)   # the only difference from the file
    for t in (0, 4):
        p = f"PartType{t}"
        np.testing.assert_allclose(by_id(ad, p, "Masses", "g"), truth_by_id(iso, t, "Masses") * u.mass_g * r,
                                   rtol=1e-6)
        np.testing.assert_allclose(by_id(ad, p, "Coordinates", "cm"),
                                   truth_by_id(iso, t, "Coordinates") * u.length_cm, rtol=3e-7)
    np.testing.assert_allclose(ad["PartType1", "Masses"].to("g").d, iso.mass_table[1] * u.mass_g * r,
                               rtol=1e-12)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Density", "g/cm**3"),
                               truth_by_id(iso, 0, "Density") * u.density_cgs * r, rtol=1e-6)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Temperature", "K"),
                               truth_by_id(iso, 0, "Temperature"), rtol=1e-7)
    assert float(ds.current_time.to("s")) == pytest.approx(iso.time * u.time_s, rel=3e-7)


def test_raw_yt_load_comoving(cosmo):
    """Comoving files keep GADGET's h-scaled comoving numbers, which yt converts itself."""
    ds = yt.load(str(cosmo.yt_path))
    assert ds.cosmological_simulation == 1
    ad = ds.all_data()
    u, h, a = cosmo.units, cosmo.hubble, cosmo.time
    np.testing.assert_allclose(by_id(ad, "PartType0", "Coordinates", "cm"),
                               truth_by_id(cosmo, 0, "Coordinates") * u.length_cm * a / h, rtol=3e-7)
    np.testing.assert_allclose(by_id(ad, "PartType0", "Masses", "g"),
                               truth_by_id(cosmo, 0, "Masses") * u.mass_g / h * yt_msun_ratio(u), rtol=1e-6)
