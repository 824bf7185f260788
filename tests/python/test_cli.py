"""The mpsph and mpsph-ic command lines: exit codes, parameter-file errors
reported before any work as `file:line: Key: what`, the parameter reference
in docs/parameters.md kept equal to the code's table, and a real run whose
snapshots pass the format checker and load in yt and pynbody."""

import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

from mpsph.snapcheck import check_snapshot

BIN = pathlib.Path(os.environ.get("MPSPH_BINARY_DIR", "build")).resolve()
SRC = pathlib.Path(os.environ.get("MPSPH_SOURCE_DIR", ".")).resolve()
MPSPH = BIN / "mpsph"
MPSPH_IC = BIN / "mpsph-ic"

pytestmark = pytest.mark.skipif(not MPSPH.exists(), reason="mpsph not built")


def run(*args, cwd=None):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=600)


@pytest.fixture(scope="module")
def plummer_ics(tmp_path_factory):
    d = tmp_path_factory.mktemp("ics")
    r = run(MPSPH_IC, "plummer", "--n", 2000, "--mass", 1, "--scale", 1, "--output", d / "ics.hdf5")
    assert r.returncode == 0, r.stderr
    assert "2K/|W|" in r.stdout
    return d / "ics.hdf5"


def write_param(path, ics, out, extra=""):
    path.write_text(
        f"InitCondFile {ics}\nOutputDir {out}\nTimeMax 0.002\nTimeBetSnapshot 0.001\n"
        f"MaxSizeTimestep 0.0005\nSofteningComovingClass1 0.02\n{extra}"
    )


def test_version_and_help():
    r = run(MPSPH, "--version")
    assert r.returncode == 0 and r.stdout.startswith("mpsph ")
    r = run(MPSPH, "--help")
    assert r.returncode == 0 and "mpsph run PARAMFILE" in r.stdout
    r = run(MPSPH)
    assert r.returncode != 0


@pytest.mark.parametrize(
    "extra, pattern",
    [
        ("NoSuchKey 3\n", r"p\.param:7: NoSuchKey: unknown parameter"),
        ("TimeMax 0.5\n", r"p\.param:7: TimeMax: duplicated \(first given on line 3\)"),
        ("ErrTolForceAcc abc\n", r"p\.param:7: ErrTolForceAcc: 'abc' is not a number"),
        ("DesNumNgb -5\n", r"p\.param:7: DesNumNgb: value -5 is outside the allowed range"),
        ("GravityOn 2\n", r"p\.param:7: GravityOn: '2' is not a switch"),
    ],
)
def test_bad_parameter_file_stops_before_any_work(tmp_path, plummer_ics, extra, pattern):
    import re

    out = tmp_path / "out"
    write_param(tmp_path / "p.param", plummer_ics, out, extra)
    r = run(MPSPH, "run", "p.param", cwd=tmp_path)
    assert r.returncode != 0
    assert re.search(pattern, r.stderr), r.stderr
    assert not out.exists(), "the run must stop before creating its output folder"


def test_all_problems_are_reported_at_once(tmp_path, plummer_ics):
    write_param(tmp_path / "p.param", plummer_ics, tmp_path / "out", "Foo 1\nBar 2\nCourantFac x\n")
    r = run(MPSPH, "check", "p.param", cwd=tmp_path)
    assert r.returncode != 0
    assert "3 problems" in r.stderr
    for key in ("Foo", "Bar", "CourantFac"):
        assert f": {key}: " in r.stderr


def test_missing_required_key(tmp_path):
    (tmp_path / "p.param").write_text("OutputDir out\n")
    r = run(MPSPH, "check", "p.param", cwd=tmp_path)
    assert r.returncode != 0
    assert "InitCondFile: required parameter missing" in r.stderr
    assert "TimeMax: required parameter missing" in r.stderr


def test_missing_ic_file_is_named(tmp_path):
    write_param(tmp_path / "p.param", tmp_path / "nope.hdf5", tmp_path / "out")
    r = run(MPSPH, "check", "p.param", cwd=tmp_path)
    assert r.returncode != 0 and "nope.hdf5" in r.stderr


def test_zero_softening_for_present_type_is_an_error(tmp_path, plummer_ics):
    write_param(tmp_path / "p.param", plummer_ics, tmp_path / "out", "SofteningClassOfPartType1 3\n")
    r = run(MPSPH, "check", "p.param", cwd=tmp_path)
    assert r.returncode != 0 and "SofteningComovingClass3: must be > 0" in r.stderr


def test_parameter_reference_matches_the_code():
    r = run(MPSPH, "params", "--markdown")
    assert r.returncode == 0
    doc = (SRC / "docs" / "parameters.md").read_text()
    assert doc == r.stdout, "docs/parameters.md is stale: regenerate with `build/mpsph params --markdown > docs/parameters.md`"


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory, plummer_ics):
    d = tmp_path_factory.mktemp("run")
    write_param(d / "p.param", plummer_ics, d / "out")
    r = run(MPSPH, "run", "p.param", cwd=d)
    assert r.returncode == 0, r.stderr
    return d / "out", r.stdout


def test_run_writes_snapshots_and_logs(finished_run):
    out, stdout = finished_run
    assert "step " in stdout and "ETA" in stdout and "finished at t = 0.002" in stdout
    snaps = sorted(out.glob("snapshot_*.hdf5"))
    assert [s.name for s in snaps] == ["snapshot_000.hdf5", "snapshot_001.hdf5", "snapshot_002.hdf5"]
    assert not list(out.glob("*.tmp.*"))
    for f in ("energy.txt", "timings.txt", "info.txt", "parameters-usedvalues"):
        assert (out / f).stat().st_size > 0
    e = np.loadtxt(out / "energy.txt")
    header = (out / "energy.txt").read_text().splitlines()[0].lstrip("#").split()
    # no feedback and no stars: injected and the mass exchange stay 0
    assert header[-3:] == ["injected", "total+radiated-injected", "mass_exchange"]
    assert e.shape == (3, 18)
    assert np.all(e[:, 15] == 0) and np.allclose(e[:, 16], e[:, 12]) and np.all(e[:, 17] == 0)
    assert np.allclose(e[:, 0], [0, 0.001, 0.002])
    # Kinetic + potential is conserved by the integrator to far better than 1e-3 over 0.4 t_dyn.
    assert abs(e[-1, 4] / e[0, 4] - 1) < 1e-3
    used = (out / "parameters-usedvalues").read_text()
    assert "ErrTolForceAcc" in used and "DesNumNgb" in used


def test_snapshots_conform_to_the_format(finished_run):
    out, _ = finished_run
    for s in sorted(out.glob("snapshot_*.hdf5")):
        assert check_snapshot(str(s)) == []
    with h5py.File(out / "snapshot_002.hdf5") as f:
        assert f["Header"].attrs["Time"] == pytest.approx(0.002)
        assert f["Parameters"].attrs["TimeMax"] == pytest.approx(0.002)
        assert f["Units"].attrs["UnitLength_in_cm"] == pytest.approx(3.085678e21)
        assert f["PartType1/Coordinates"].shape == (2000, 3)
        assert len(np.unique(f["PartType1/ParticleIDs"][:])) == 2000


def test_snapshot_loads_in_yt_and_pynbody(finished_run):
    pytest.importorskip("yt")
    pytest.importorskip("pynbody")
    from mpsph.snapshot import load_pynbody, load_yt

    out, _ = finished_run
    path = str(out / "snapshot_002.hdf5")
    ds = load_yt(path)
    assert type(ds).__name__ == "GadgetHDF5Dataset"
    ad = ds.all_data()
    m = ad["PartType1", "particle_mass"].sum().to("Msun").value
    assert m == pytest.approx(0.9963e10, rel=1e-3)
    s = load_pynbody(path)
    assert type(s).__name__ == "GadgetHDFSnap"
    assert len(s.dm) == 2000


def test_run_says_what_ran_and_warns_about_an_empty_schedule(tmp_path, plummer_ics):
    # A schedule with nothing between TimeBegin and TimeMax: `check` and `run` warn.
    p = tmp_path / "p.param"
    p.write_text(f"InitCondFile {plummer_ics}\nOutputDir {tmp_path / 'out'}\nTimeMax 0.002\n"
                 "MaxSizeTimestep 0.0005\nSofteningComovingClass1 0.02\nDesNumNgb 32\n")
    for cmd in ("check", "run"):
        r = run(MPSPH, cmd, p)
        assert r.returncode == 0, r.stderr
        assert "the snapshot schedule writes nothing between TimeBegin and TimeMax (only at 0 and 0.002)" in r.stderr
    info = (tmp_path / "out" / "info.txt").read_text()
    # info.txt: what ran, and each parameter that differs from its default.
    assert "particles: 2000 halo" in info
    assert "# parameter SofteningComovingClass1 0.02 (default 0)" in info
    assert "# parameter MaxSizeTimestep 0.0005 (default 0.01)" in info
    assert "# parameter DesNumNgb" not in info  # given, but equal to the default


def test_progress_by_wall_time_and_timings_totals_at_max_steps(tmp_path, plummer_ics):
    # ProgressEvery 0 (the default): a line at the first step and then every
    # ProgressInterval seconds; timings.txt ends with its totals however the run ends.
    p = tmp_path / "p.param"
    write_param(p, plummer_ics, tmp_path / "out", "TimeMax 0.02\nMaxSteps 25\nProgressInterval 1000\n")
    text = p.read_text().replace("TimeMax 0.002\n", "")
    p.write_text(text)
    r = run(MPSPH, "run", p)
    assert r.returncode == 0, r.stderr
    steps = [l for l in r.stdout.splitlines() if l.startswith("step ")]
    assert len(steps) == 1 and steps[0].startswith("step 1 "), r.stdout
    timings = (tmp_path / "out" / "timings.txt").read_text().splitlines()
    assert timings[-1].startswith("# cumulative:")
    assert timings[-2].split()[0] == "25"
    assert sum(1 for l in timings if not l.startswith("#")) == 25


def test_timings_totals_count_the_particle_updates_of_every_step(tmp_path, plummer_ics):
    # The progress line of every step (ProgressEvery 1) names its active count;
    # the totals line sums them (docs/performance.md's cost unit).
    p = tmp_path / "p.param"
    write_param(p, plummer_ics, tmp_path / "out", "ProgressEvery 1\n")
    r = run(MPSPH, "run", p)
    assert r.returncode == 0, r.stderr
    active = [int(l.split("active")[1].split()[0]) for l in r.stdout.splitlines() if l.startswith("step ")]
    assert len(active) > 10 and min(active) < 2000  # individual steps: not everybody every time
    totals = dict(kv.split("=") for kv in (tmp_path / "out" / "timings.txt").read_text().splitlines()[-1].split()[2:])
    assert (totals["steps"], totals["updates"], totals["gas_updates"]) == (str(len(active)), str(sum(active)), "0")
    assert f"{sum(active)} particle updates (0 gas)" in r.stdout
