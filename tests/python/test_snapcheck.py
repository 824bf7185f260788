"""The conformance checker accepts spec-conforming files and rejects each rule violation.

Each test damages one thing in a synthetic snapshot and asserts that the
checker reports that rule (by a distinctive fragment of the message).
"""

import dataclasses
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from mpsph import h5attrs, spec
from mpsph.snapcheck import check_snapshot
from mpsph.testing import write_synthetic_snapshot

REPO = Path(__file__).resolve().parents[2]


def _fresh_copy(template, dest):
    """Copy a pristine synthetic snapshot so that each test damages its own files."""
    root = template.files[0].parents[1] if len(template.files) > 1 else template.files[0].parent
    files = []
    for fp in template.files:
        target = dest / fp.relative_to(root)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(fp, target)
        files.append(target)
    return dataclasses.replace(template, files=files, yt_path=files[0])


@pytest.fixture(scope="module")
def _template1(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("t1") / "snapshot_000.hdf5")


@pytest.fixture(scope="module")
def _template2(tmp_path_factory):
    return write_synthetic_snapshot(tmp_path_factory.mktemp("t2") / "snapshot_001.hdf5", nfiles=2)


@pytest.fixture
def snap(_template1, tmp_path):
    return _fresh_copy(_template1, tmp_path)


@pytest.fixture
def snap2(_template2, tmp_path):
    return _fresh_copy(_template2, tmp_path)


def damaged(s, fn, file_index=0):
    with h5py.File(s.files[file_index], "r+") as f:
        fn(f)
    return check_snapshot(s.files[0])


def assert_reports(problems, fragment):
    assert problems, "checker accepted a damaged file"
    assert any(fragment in p for p in problems), f"no problem mentions {fragment!r}: {problems}"


# --- accepted files ---------------------------------------------------------------------

@pytest.mark.parametrize("kw", [{}, {"comoving": True}, {"nfiles": 2},
                                {"nfiles": 3, "comoving": True, "compression": True},
                                {"hubble": 1.0, "model_fields": False}])
def test_synthetic_snapshots_conform(tmp_path, kw):
    s = write_synthetic_snapshot(tmp_path / "snapshot_007.hdf5", **kw)
    for fp in s.files:
        assert check_snapshot(fp) == []


def test_any_piece_or_snapdir_checks_the_whole_set(snap2):
    assert check_snapshot(snap2.files[1]) == []
    assert check_snapshot(snap2.files[0].parent) == []


def test_command_line_exit_status(snap, tmp_path):
    env = {"PYTHONPATH": str(REPO / "scripts")}
    ok = subprocess.run([sys.executable, "-m", "mpsph.snapcheck", str(snap.files[0])],
                        capture_output=True, text=True, env=env)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    with h5py.File(snap.files[0], "r+") as f:
        h5attrs.write_string(f["Header"], "Code", "SWIFT")
    bad = subprocess.run([sys.executable, "-m", "mpsph.snapcheck", str(snap.files[0])],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 1
    assert "Code" in bad.stdout


# --- root and classification ------------------------------------------------------------

def test_header_code_attribute_rejected(snap):
    assert_reports(damaged(snap, lambda f: h5attrs.write_string(f["Header"], "Code", "mpsph")),
                   "forbidden attribute 'Code'")


@pytest.mark.parametrize("name", ["GIZMO_version", "PKDGRAV version"])
def test_header_foreign_code_versions_rejected(snap, name):
    assert_reports(damaged(snap, lambda f: h5attrs.write_string(f["Header"], name, "1")),
                   f"forbidden attribute {name!r}")


def test_missing_config_rejected(snap):
    assert_reports(damaged(snap, lambda f: f.__delitem__("Config")), "missing group /Config")


@pytest.mark.parametrize("group", ["Constants", "RuntimePars", "HashTable", "FOF", "Group",
                                   "Subhalo", "Policy"])
def test_forbidden_root_groups_rejected(snap, group):
    assert_reports(damaged(snap, lambda f: f.create_group(group)), f"forbidden root group /{group}")


@pytest.mark.parametrize("name", ["VORONOI", "AMR"])
def test_arepo_config_switches_rejected(snap, name):
    assert_reports(damaged(snap, lambda f: h5attrs.write_value(f["Config"], name, 1)),
                   f"forbidden attribute {name}")


def test_gfm_and_foreign_classifier_datasets_rejected(snap):
    def fn(f):
        f["PartType0"].create_dataset("GFM_Metallicity", data=np.zeros(200, np.float32))
        f["PartType0"].create_dataset("ParticleIDGenerationNumber", data=np.zeros(200, np.uint32))
        f["PartType1"].create_dataset("SubGroupNumber", data=np.zeros(300, np.uint32))
    problems = damaged(snap, fn)
    assert_reports(problems, "GFM_ prefix")
    assert_reports(problems, "ParticleIDGenerationNumber")
    assert_reports(problems, "SubGroupNumber")


# --- attribute types and shapes ---------------------------------------------------------

def test_variable_length_string_rejected(snap):
    def fn(f):
        del f["Header"].attrs["Git_commit"]
        f["Header"].attrs["Git_commit"] = "abc"   # h5py writes str as variable-length
    assert_reports(damaged(snap, fn), "variable-length string")


def test_null_padded_string_rejected(snap):
    def fn(f):
        del f["PartType0/Density"].attrs["Description"]
        f["PartType0/Density"].attrs["Description"] = np.bytes_(b"density")  # H5T_STR_NULLPAD
    assert_reports(damaged(snap, fn), "not null-terminated")


def test_one_element_array_instead_of_scalar_rejected(snap):
    def fn(f):
        del f["Header"].attrs["Time"]
        f["Header"].attrs.create("Time", np.array([0.5]))
    assert_reports(damaged(snap, fn), "attribute Time has shape (1,), expected a scalar dataspace")


def test_wrong_header_attribute_type_rejected(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "NumPart_Total", [200, 300, 0, 0, 50, 0], np.int64)
    assert_reports(damaged(snap, fn), "NumPart_Total has type int64, expected uint32")


def test_per_type_arrays_need_six_entries(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "MassTable", [0, 1e-3, 0, 0, 0], np.float64)
    assert_reports(damaged(snap, fn), "MassTable has shape (5,)")


# --- NumPart_* and masses ---------------------------------------------------------------

def test_numpart_mismatch_across_files_rejected(snap2):
    def fn(f):
        h5attrs.write_array(f["Header"], "NumPart_Total", [201, 300, 0, 0, 50, 0], np.uint32)
    problems = damaged(snap2, fn, file_index=1)
    assert_reports(problems, "NumPart_ThisFile sums to")
    assert_reports(problems, "differs from file 0")


def test_numpart_thisfile_must_match_datasets(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "NumPart_ThisFile", [199, 300, 0, 0, 50, 0], np.uint64)
        h5attrs.write_array(f["Header"], "NumPart_Total", [199, 300, 0, 0, 50, 0], np.uint32)
    assert_reports(damaged(snap, fn), "first axis must be NumPart_ThisFile[0] = 199")


def test_high_word_counts_in_totals(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "NumPart_Total_HighWord", [1, 0, 0, 0, 0, 0], np.uint32)
    assert_reports(damaged(snap, fn), "NumPart_Total (+HighWord) = [4294967496")


def test_group_without_particles_rejected(snap):
    assert_reports(damaged(snap, lambda f: f.create_group("PartType2")),
                   "/PartType2 present but NumPart_ThisFile[2] = 0")


def test_masstable_and_masses_both_rejected(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "MassTable", [1e-4, 1e-3, 0, 0, 0, 0], np.float64)
    assert_reports(damaged(snap, fn), "Masses present although MassTable[0]")


def test_masses_required_when_masstable_zero(snap):
    def fn(f):
        h5attrs.write_array(f["Header"], "MassTable", [0, 0, 0, 0, 0, 0], np.float64)
    assert_reports(damaged(snap, fn), "missing dataset /PartType1/Masses")


def test_duplicate_ids_across_files_rejected(snap2):
    def fn(f):
        ids = f["PartType1/ParticleIDs"]
        ids[0] = 1  # also used by gas in file 0
    assert_reports(damaged(snap2, fn, file_index=1), "duplicate ParticleIDs")


def test_dataset_sets_must_agree_across_files(snap2):
    assert_reports(damaged(snap2, lambda f: f["PartType0"].__delitem__("Temperature"), 1),
                   "different dataset sets")


# --- datasets ---------------------------------------------------------------------------

def test_missing_required_dataset_rejected(snap):
    assert_reports(damaged(snap, lambda f: f["PartType0"].__delitem__("Entropy")),
                   "missing dataset /PartType0/Entropy")


def test_wrong_dtype_rejected(snap):
    def fn(f):
        data = f["PartType4/InitialMass"][...]
        del f["PartType4/InitialMass"]
        f["PartType4"].create_dataset("InitialMass", data=data.astype(np.float32), chunks=True)
    assert_reports(damaged(snap, fn), "dtype float32, section 8 requires float64")


def test_metallicity_must_equal_one_minus_h_minus_he(snap):
    def fn(f):
        z = f["PartType0/Metallicity"]
        z[3] = z[3] + 1e-3
    assert_reports(damaged(snap, fn), "!= 1 - Hydrogen - Helium (particle index 3")


def test_metals_sum_must_not_exceed_metallicity(snap):
    def fn(f):
        fe = f["PartType4/ElementAbundance/Iron"]
        fe[0] = 0.5
    assert_reports(damaged(snap, fn), "tracked metal fractions in /PartType4 sum to")


def test_unknown_element_name_rejected(snap):
    def fn(f):
        f.copy(f["PartType0/ElementAbundance/Iron"], f["PartType0/ElementAbundance"], "Sulphur")
    assert_reports(damaged(snap, fn), "unknown element 'Sulphur'")


def test_missing_dataset_attribute_family_rejected(snap):
    def fn(f):
        del f["PartType0/Density"].attrs["a_scaling"]
        del f["PartType0/ParticleIDs"].attrs["Description"]
        del f["PartType1/Velocities"].attrs["VarDescription"]
    problems = damaged(snap, fn)
    assert_reports(problems, "/PartType0/Density: missing attribute a_scaling")
    assert_reports(problems, "/PartType0/ParticleIDs: missing attribute Description")
    assert_reports(problems, "/PartType1/Velocities: missing attribute VarDescription")


# --- VarDescription and exponents -------------------------------------------------------

def _set_desc(f, path, text):
    h5attrs.write_string(f[path], "VarDescription", text)


def test_bad_vardescription_factor_rejected(snap):
    def fn(f):
        d = f["PartType0/Density"]
        for key in ("CGSConversionFactor", "to_cgs"):
            h5attrs.write_scalar(d, key, float(d.attrs[key]) * 1.01, np.float64)
    assert_reports(damaged(snap, fn), "by more than 0.1 % (pynbody raises)")


def test_factor_inside_pynbody_tolerance_still_differs_from_spec(snap):
    def fn(f):
        d = f["PartType0/Density"]
        for key in ("CGSConversionFactor", "to_cgs"):
            h5attrs.write_scalar(d, key, float(d.attrs[key]) * 1.0005, np.float64)
    assert_reports(damaged(snap, fn), "section 8 gives")


def test_cgs_factor_and_to_cgs_must_agree(snap):
    def fn(f):
        d = f["PartType0/Density"]
        h5attrs.write_scalar(d, "to_cgs", 1.0, np.float64)
    assert_reports(damaged(snap, fn), "!= to_cgs")


@pytest.mark.parametrize("text, fragment", [
    ("Density U_M U_L^-3", "does not match"),                       # no bracket
    ("Density U_M/U_L^3 [g cm^-3]", "is not a unit token"),         # '/' syntax
    ("Density U_M U_L^-3 U_M [g cm^-3]", "more than once"),
    ("Density U_M^1 U_L^-3 [g cm^-3]", "without '^'"),
    ("Density U_M U_L^-3 [U_L]", "bracket contains token-like text"),
    ("Density_U_T U_M U_L^-3 [g cm^-3]", "dataset name contains token-like text"),
    ("Rho U_M U_L^-3 [g cm^-3]", "expected the dataset name 'Density'"),
    ("Density U_M U_L^-2 [g cm^-2]", "differ from section 8"),
])
def test_vardescription_grammar_violations_rejected(snap, text, fragment):
    assert_reports(damaged(snap, lambda f: _set_desc(f, "PartType0/Density", text)), fragment)


def test_truncated_power_in_vardescription_rejected(snap):
    text = "Entropy U_M^-0.666667 U_L^2 U_V^2 [g^-0.666667 cm^4 s^-2]"
    assert_reports(damaged(snap, lambda f: _set_desc(f, "PartType0/Entropy", text)),
                   "not written with full double precision")


def test_truncated_exponent_attribute_rejected(snap):
    def fn(f):
        d = f["PartType0/Entropy"]
        for key in ("h-scale-exponent", "h_scaling"):
            h5attrs.write_scalar(d, key, -1.333333, np.float64)
    assert_reports(damaged(snap, fn), "h-scale-exponent = -1.333333 is not written with full")


def test_wrong_h_exponent_rejected(snap):
    """Spec 1.1 non-comoving files are h-free: a GADGET-style -1 is an error."""
    def fn(f):
        d = f["PartType0/Coordinates"]
        for key in ("h-scale-exponent", "h_scaling"):
            h5attrs.write_scalar(d, key, -1.0, np.float64)
    assert_reports(damaged(snap, fn), "h-scale-exponent = -1.0, section 8 requires 0.0")


def test_missing_or_wrong_time_gyr_rejected(snap):
    def drop(f):
        del f["Header"].attrs["Time_GYR"]
    assert_reports(damaged(snap, drop), "/Header: missing Time_GYR")

    def wrong(f):
        h5attrs.write_scalar(f["Parameters"], "Time_GYR", 1.0, np.float64)
    assert_reports(damaged(snap, wrong), "/Parameters Time_GYR = 1.0 but Time x UnitTime_in_s")


def test_ic_may_have_any_single_file_name(tmp_path):
    """The README's `ics.hdf5` passes with --ic; a snapshot still needs <base>_NNN.hdf5."""
    import shutil
    s = write_synthetic_snapshot(tmp_path / "snapshot_000.hdf5")
    ic = tmp_path / "ics.hdf5"
    shutil.copy(s.files[0], ic)
    assert not [p for p in check_snapshot(ic, ic=True) if "name is not" in p]
    assert [p for p in check_snapshot(ic) if "name is not" in p]


def test_nonzero_a_exponent_in_noncomoving_run_rejected(snap):
    def fn(f):
        d = f["PartType0/Velocities"]
        for key in ("aexp-scale-exponent", "a_scaling"):
            h5attrs.write_scalar(d, key, 0.5, np.float64)
    assert_reports(damaged(snap, fn), "a-exponent 0.5 in a non-comoving run")


def test_comoving_a_exponents_required(tmp_path):
    s = write_synthetic_snapshot(tmp_path / "snapshot_003.hdf5", comoving=True)

    def fn(f):
        d = f["PartType0/Density"]
        for key in ("aexp-scale-exponent", "a_scaling"):
            h5attrs.write_scalar(d, key, 0.0, np.float64)
    assert_reports(damaged(s, fn), "aexp-scale-exponent = 0.0, section 8 requires -3.0")


def test_gadget4_scalings_must_match_tokens(snap):
    def fn(f):
        h5attrs.write_scalar(f["PartType0/Density"], "length_scaling", 3.0, np.float64)
    assert_reports(damaged(snap, fn), "length_scaling = 3.0 but VarDescription implies -3.0")


# --- /Parameters, /Header overlap, /Units -----------------------------------------------

def test_parameters_header_overlap_must_be_identical(snap):
    assert_reports(damaged(snap, lambda f: h5attrs.write_value(f["Parameters"], "HubbleParam", 0.71)),
                   "HubbleParam = 0.71 differs from /Header")


def test_parameters_must_not_hold_header_only_keys(snap):
    assert_reports(damaged(snap, lambda f: h5attrs.write_value(f["Parameters"], "Time", 0.5)),
                   "must not contain Time")


def test_parameters_need_shared_gadget4_keys(snap):
    assert_reports(damaged(snap, lambda f: f["Parameters"].attrs.__delitem__("SofteningMaxPhysClass1")),
                   "missing shared parameter SofteningMaxPhysClass1")


def test_noncomoving_run_needs_zero_omegas(snap):
    def fn(f):
        h5attrs.write_value(f["Header"], "OmegaLambda", 0.7)
        h5attrs.write_value(f["Parameters"], "OmegaLambda", 0.7)
    problems = damaged(snap, fn)
    assert_reports(problems, "/Header: OmegaLambda = 0.7 in a non-comoving run")
    assert_reports(problems, "/Parameters: OmegaLambda = 0.7 in a non-comoving run")


def test_comoving_redshift_must_match_time(tmp_path):
    s = write_synthetic_snapshot(tmp_path / "snapshot_004.hdf5", comoving=True)
    assert_reports(damaged(s, lambda f: h5attrs.write_scalar(f["Header"], "Redshift", 2.0, np.float64)),
                   "Redshift = 2.0 but 1/Time - 1 = 1.0")


def test_units_extra_attribute_rejected(snap):
    def fn(f):
        h5attrs.write_scalar(f["Units"], "UnitTemperature_in_cgs", 1.0, np.float64)
    assert_reports(damaged(snap, fn), "unexpected attribute 'UnitTemperature_in_cgs'")


def test_swift_named_units_rejected(snap):
    def fn(f):
        h5attrs.write_scalar(f["Units"], "Unit length in cgs (U_L)", 3.085678e21, np.float64)
    assert_reports(damaged(snap, fn), "unexpected attribute 'Unit length in cgs (U_L)'")


def test_units_missing_time_rejected(snap):
    assert_reports(damaged(snap, lambda f: f["Units"].attrs.__delitem__("UnitTime_in_s")),
                   "missing attribute UnitTime_in_s")


def test_units_must_be_consistent(snap):
    def fn(f):
        h5attrs.write_scalar(f["Units"], "UnitTime_in_s", 3.0e16, np.float64)
    assert_reports(damaged(snap, fn), "UnitTime_in_s = 3e+16 inconsistent")


def test_units_must_equal_parameters(snap):
    def fn(f):
        u = f["Units"]
        l = 2 * 3.085678e21
        h5attrs.write_scalar(u, "UnitLength_in_cm", l, np.float64)
        h5attrs.write_scalar(u, "UnitTime_in_s", l / 1e5, np.float64)
        h5attrs.write_scalar(u, "UnitDensity_in_cgs", 1.989e43 / l**3, np.float64)
        h5attrs.write_scalar(u, "UnitPressure_in_cgs", 1.989e43 / (l * (l / 1e5) ** 2), np.float64)
    assert_reports(damaged(snap, fn), "UnitLength_in_cm = 6.171356e+21 differs from /Parameters")


# --- the reference values themselves ----------------------------------------------------

def test_reference_attribute_values(snap):
    """Values typed in from section 8 so that a wrong catalogue entry cannot hide."""
    with h5py.File(snap.files[0], "r") as f:
        ent = f["PartType0/Entropy"].attrs
        assert ent["h-scale-exponent"] == 0.0      # non-comoving spec 1.1: stored h-free
        assert spec.field_catalogue(0, True)["Entropy"].hexp(True) == pytest.approx(-4.0 / 3.0, rel=1e-15)
        assert f["Header"].attrs["Time_GYR"] == pytest.approx(0.5 * 3.085678e16 / 3.15576e16, rel=1e-15)
        assert ent["mass_scaling"] == pytest.approx(-2.0 / 3.0, rel=1e-15)
        assert ent["length_scaling"] == 2.0 and ent["velocity_scaling"] == 2.0
        assert h5attrs.decode(ent["VarDescription"]).startswith(
            "Entropy U_M^-0.666666666666666")
        sfr = f["PartType0/StarFormationRate"].attrs
        assert sfr["CGSConversionFactor"] == pytest.approx(6.3028e25, rel=1e-4)
        assert h5attrs.decode(sfr["VarDescription"]) == "StarFormationRate SOLAR_MASS SEC_PER_YEAR^-1 [g s^-1]"
        assert h5attrs.decode(f["PartType0/Temperature"].attrs["VarDescription"]) == "Temperature [K]"
        assert h5attrs.decode(f["PartType0/Density"].attrs["VarDescription"]) == "Density U_M U_L^-3 [g cm^-3]"
        assert h5attrs.decode(f["PartType0/ParticleIDs"].attrs["VarDescription"]) == "ParticleIDs [dimensionless]"
        vel = f["PartType0/Velocities"].attrs
        assert vel["aexp-scale-exponent"] == 0.0 and vel["h-scale-exponent"] == 0.0
        sft = f["PartType4/StellarFormationTime"].attrs
        assert sft["CGSConversionFactor"] == pytest.approx(3.085678e16, rel=1e-15)
        assert f["Header"].attrs.get_id("Time").shape == ()
        assert f["Header"].attrs["NumPart_ThisFile"].dtype == np.uint64
        assert f["Header"].attrs["NumPart_Total"].dtype == np.uint32
        assert f["Header"].attrs["NumFilesPerSnapshot"].dtype == np.int32
        assert sorted(f["Units"].attrs) == sorted([
            "UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s", "UnitTime_in_s",
            "UnitDensity_in_cgs", "UnitEnergy_in_cgs", "UnitPressure_in_cgs"])


def test_comoving_stellar_formation_time_is_a_scale_factor(tmp_path):
    s = write_synthetic_snapshot(tmp_path / "snapshot_005.hdf5", comoving=True)
    with h5py.File(s.files[0], "r") as f:
        a = f["PartType4/StellarFormationTime"].attrs
        assert h5attrs.decode(a["VarDescription"]) == "StellarFormationTime [dimensionless]"
        assert a["CGSConversionFactor"] == 1.0
        assert f["PartType0/Velocities"].attrs["aexp-scale-exponent"] == 0.5
        assert f["PartType0/Density"].attrs["aexp-scale-exponent"] == -3.0


def test_pynbody_parser_emulation():
    assert spec.pynbody_powers("b'Density U_M U_L^-3 [g cm^-3]'") == {"U_M": 1.0, "U_L": -3.0}
    # a '/' before a token flips its sign in pynbody: the strict grammar forbids it
    assert spec.pynbody_powers("b'X U_M/U_L [g]'")["U_L"] == -1.0


# --- initial conditions (section 9) -----------------------------------------------------

def write_minimal_ic(path, with_config=True):
    from mpsph import writer
    from mpsph.units import GADGET_UNITS
    n = 10
    with h5py.File(path, "w") as f:
        writer.write_header(f, npart_this=[n, 0, 0, 0, 0, 0], npart_total=[n, 0, 0, 0, 0, 0],
                            mass_table=[0.0] * 6, time=0.0, redshift=0.0, box_size=0.0, nfiles=1,
                            omega0=0.0, omega_lambda=0.0, omega_baryon=0.0, hubble=0.7, flags={})
        if with_config:
            writer.write_config(f, {})
        writer.write_units(f, GADGET_UNITS)
        g = f.create_group("PartType0")
        cat = spec.field_catalogue(0, comoving=False)
        rng = np.random.default_rng(0)
        for name, data in (("Coordinates", rng.normal(size=(n, 3))), ("Velocities", np.zeros((n, 3))),
                           ("ParticleIDs", np.arange(1, n + 1)), ("Masses", np.full(n, 1e-4)),
                           ("InternalEnergy", np.full(n, 100.0))):
            writer.write_field(g, cat[name], data, GADGET_UNITS, comoving=False)


def test_minimal_ic_accepted_in_ic_mode_only(tmp_path):
    path = tmp_path / "ics_000.hdf5"
    write_minimal_ic(path)
    assert check_snapshot(path, ic=True) == []
    problems = check_snapshot(path)
    assert_reports(problems, "missing dataset /PartType0/Entropy")
    assert_reports(problems, "missing group /Parameters")


def test_ic_without_config_rejected(tmp_path):
    path = tmp_path / "ics_001.hdf5"
    write_minimal_ic(path, with_config=False)
    assert_reports(check_snapshot(path, ic=True), "missing group /Config")
