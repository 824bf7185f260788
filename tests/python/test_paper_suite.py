"""scripts/paper-suite: rows run several at a time, ICs made from the
parameter file's `% ICs:` line, a finished row not run again, an interrupted
one continued from its checkpoint, and a summary."""

import os
import pathlib
import subprocess
import sys

import pytest

BIN = pathlib.Path(os.environ.get("MPSPH_BINARY_DIR", "build")).resolve()
SRC = pathlib.Path(os.environ.get("MPSPH_SOURCE_DIR", ".")).resolve()
MPSPH = BIN / "mpsph"

pytestmark = pytest.mark.skipif(not MPSPH.exists(), reason="mpsph not built")


def write_row(params, name, extra=""):
    (params / f"{name}.param").write_text(
        "% ICs:   mpsph-ic collapse --ngas 500 --seed 3 --output ics/c.hdf5\n"
        f"InitCondFile ics/c.hdf5\nOutputDir runs/{name}\nTimeMax 0.05\nTimeBetSnapshot 0.025\n"
        "SofteningComovingClass0 0.75\nSofteningComovingClass1 1.5\nHubbleParam 0.7\nCpuTimeBetRestartFile 0\n"
        + extra)


def suite(root, *args):
    return subprocess.run(
        [sys.executable, str(SRC / "scripts" / "paper-suite"), "--params", str(root / "params"), "--root", str(root),
         "--mpsph", str(MPSPH), "--mpsph-ic", str(BIN / "mpsph-ic"), *args],
        capture_output=True, text=True, timeout=600)


def test_rows_run_resume_and_are_not_rerun(tmp_path):
    params = tmp_path / "params"
    params.mkdir()
    write_row(params, "Fa")
    write_row(params, "Fb", "MaxSteps 4\n")  # stops early with a checkpoint
    r = suite(tmp_path, "Fa", "Fb", "-j", "2", "--every", "1000")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "ics" / "c.hdf5").exists()
    assert "[Fa] finished" in r.stdout and "[Fb] stopped (checkpoint)" in r.stdout, r.stdout
    assert "summary:" in r.stdout

    listing = suite(tmp_path, "--list", "Fa", "Fb").stdout
    assert "Fa           finished" in listing and "Fb           interrupted" in listing, listing

    write_row(params, "Fb", "MaxSteps 0\n")  # a parameter a resumed run may change
    r = suite(tmp_path, "Fa", "Fb")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "[Fa] already finished" in r.stdout and "[Fb] resumed" in r.stdout and "[Fb] finished" in r.stdout, r.stdout
    assert (tmp_path / "runs" / "Fa.log").read_text().count("# paper-suite:") == 1
    assert "run --restart" in (tmp_path / "runs" / "Fb.log").read_text()
    assert "Fb           finished" in suite(tmp_path, "--list", "Fb").stdout


def test_unknown_row_and_failures_are_reported(tmp_path):
    params = tmp_path / "params"
    params.mkdir()
    write_row(params, "Fa", "DesNumNgb 5000\n")  # more neighbours than gas: the run fails
    r = suite(tmp_path, "Nope")
    assert r.returncode != 0 and "no parameter file for Nope" in r.stderr
    r = suite(tmp_path, "Fa")
    assert r.returncode == 1 and "[Fa] failed (exit" in r.stdout, r.stdout
