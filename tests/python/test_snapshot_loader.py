"""mpsph.snapshot.load (h5py only) returns what the synthetic writer put on disk, in code
units: comoving files as stored, spec-1.1 non-comoving (h-free) files times h^-hexp."""

import numpy as np
import pytest

from mpsph.snapshot import load, snapshot_pieces, yt_bounding_box, yt_unit_base
from mpsph.testing import write_synthetic_snapshot


@pytest.fixture(scope="module")
def one(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("ld1") / "snapshot_000.hdf5")


@pytest.fixture(scope="module")
def three(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("ld3") / "snapshot_004.hdf5", nfiles=3,
                                    comoving=True)


# h-exponents of the code (h-scaled) values, as in docs/snapshot-format.md section 8
CODE_HEXP = {"Coordinates": -1, "Masses": -1, "SmoothingLength": -1, "Density": 2,
             "Entropy": -4 / 3, "HotPhaseReservoirEnergy": -1, "InitialMass": -1,
             "StellarFormationTime": -1, "LastPromotionTime": -1}


def test_single_file_arrays_and_groups(one):
    s = load(one.files[0])
    h = 0.7
    assert s.hubble == h and not s.comoving and s.h_free
    assert s.time == pytest.approx(0.5 * h, rel=1e-15)   # code time = stored time x h
    assert s.header["Time"] == 0.5
    for t, fields in one.particles.items():
        for name, arr in fields.items():
            assert s[t][name].dtype == arr.dtype
            p = CODE_HEXP.get(name, 0)
            want = arr if p == 0 else arr * arr.dtype.type(h ** -p)
            if name.endswith("Time"):
                want = np.where(arr < 0, arr, want)   # "never" markers stay -1
            np.testing.assert_array_equal(s[t][name], want, err_msg=name)
    assert s.parameters["SnapshotFileBase"] == "snapshot"
    assert s.config["SPH_KERNEL"] == "cubic"
    assert s.header["NumPart_ThisFile"].tolist() == [200, 300, 0, 0, 50, 0]
    assert s.units.length_cm == 3.085678e21
    np.testing.assert_allclose(s.dm["Masses"], np.full(300, 1e-3 * h), rtol=1e-15)  # MassTable


def test_all_pieces_from_any_entry_point(three):
    prefix = three.files[0].parent / "snapshot_004"
    for entry in (three.files[2], three.files[0].parent, prefix):
        assert snapshot_pieces(entry) == three.files
    s = load(three.files[1])
    assert s.comoving
    for t, fields in three.particles.items():
        np.testing.assert_array_equal(s[t]["ParticleIDs"], fields["ParticleIDs"])
        np.testing.assert_array_equal(s[t]["Coordinates"], fields["Coordinates"])


def test_physical_conversion_uses_exponents(one, three):
    """physical() of the code-unit arrays is the stored h-free number x CGSConversionFactor."""
    s = load(one.files[0])
    np.testing.assert_allclose(s.physical(0, "Coordinates"),
                               one.particles[0]["Coordinates"] * 3.085678e21, rtol=1e-15)
    np.testing.assert_allclose(s.physical(0, "Density"),
                               one.particles[0]["Density"].astype(np.float64) * 1.989e43 / 3.085678e21**3,
                               rtol=1e-6)
    np.testing.assert_allclose(s.physical(1, "Masses"), 1e-3 * 1.989e43, rtol=1e-15)
    c = load(three.files[0])
    np.testing.assert_allclose(c.physical(0, "Coordinates"),
                               three.particles[0]["Coordinates"] * 3.085678e21 * 0.5 / 0.7, rtol=1e-15)
    np.testing.assert_allclose(c.physical(1, "Masses"), 1e-3 * 1.989e43 / 0.7, rtol=1e-15)


def test_yt_helper_arguments(one, three):
    s = load(one.files[0])
    ub = yt_unit_base(s)
    assert ub["length"] == (3.085678e21, "cm")   # h-free file: /Units as they are
    assert ub["mass"] == (1.989e43, "g")
    assert ub["UnitEnergy_in_cgs"] == pytest.approx(1.989e53, rel=1e-15)
    box = np.array(yt_bounding_box(s))   # in the stored (h-free) length unit
    for fields in one.particles.values():
        assert np.all(fields["Coordinates"] > box[:, 0]) and np.all(fields["Coordinates"] < box[:, 1])
    c = load(three.files[0])
    assert yt_bounding_box(c) is None
    assert yt_unit_base(c)["UnitLength_in_cm"] == 3.085678e21
