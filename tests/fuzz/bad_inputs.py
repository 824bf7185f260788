#!/usr/bin/env python3
"""Broken inputs for mpsph (issue 21), generated here rather than committed.

Each case builds a small scene in its own folder (parameter file, IC file,
sometimes an output folder of an earlier run), breaks one thing, runs the
binary and asserts:
  - the exit status (docs: README "Exit status") and no signal;
  - the one-line message (a regex) that names the file, key or particle;
  - no "internal error" (every failure is one the code names);
  - `mpsph check` fails the same way as `mpsph run` (a check that passes
    means the run starts), except for failures only a step can find;
  - no output folder is damaged: an output folder that existed before holds
    exactly the same files and bytes afterwards, and a run that fails before
    starting creates none.
A few cases are the accepted counterparts (a rule that honours the input),
checked by what the run writes.

  bad_inputs.py list                       case names, one a line (for CMake)
  bad_inputs.py run CASE BINDIR WORKDIR    build and check one case
"""

import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

N_GAS, N_DM = 100, 100
SKIPPED = 77  # ctest's SKIP_RETURN_CODE (tests/fuzz/fuzz.cmake)

# The scene every case starts from: 100 gas and 100 dark-matter particles in
# a unit cube, a few steps. Keys a case gives replace these.
BASE_KEYS = {
    "TimeMax": "0.002",
    "TimeBetSnapshot": "0.001",
    "MaxSizeTimestep": "0.0005",
    "SofteningComovingClass0": "0.05",
    "SofteningComovingClass1": "0.05",
    "ProgressEvery": "1000",
}

CASES = {}


def case(name, code, message, *, command="both", keys=None, ic="hdf5", overwrite=False, after=None):
    """Registers a case. `message` is a regex the error line must match
    (None for accepted inputs, code 0); command "both" runs check and run,
    "run" only run (failures that need a step); `after(dir)` asserts on what
    an accepted run wrote."""

    def register(build):
        CASES[name] = dict(build=build, code=code, message=message, command=command, keys=keys or {}, ic=ic,
                           overwrite=overwrite, after=after)
        return build

    return register


# ---------------------------------------------------------------- IC writers

def scene_arrays(seed=1):
    import numpy as np

    rng = np.random.default_rng(seed)
    n = N_GAS + N_DM
    return {
        "pos": rng.random((n, 3)),
        "vel": rng.normal(0.0, 0.1, (n, 3)),
        "mass": np.full(n, 1.0 / n),
        "u": np.full(N_GAS, 1.0),
        "ids": np.arange(1, n + 1, dtype=np.uint64),
    }


def write_hdf5(path, a=None, counts=None, header=None, gas_extra=None, extra_groups=None):
    """A GADGET HDF5 IC of the base scene; `counts` overrides
    NumPart_ThisFile as written (any dtype), `header` adds or replaces
    header attributes, `gas_extra` adds PartType0 datasets."""
    import h5py
    import numpy as np

    a = a or scene_arrays()
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        n = np.array([N_GAS, N_DM, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["NumPart_ThisFile"] = n if counts is None else counts
        h.attrs["NumPart_Total"] = n
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["Time"] = 0.0
        h.attrs["BoxSize"] = 0.0
        h.attrs["NumFilesPerSnapshot"] = np.int32(1)
        h.attrs["Flag_Entropy_ICs"] = np.int32(0)
        for k, v in (header or {}).items():
            h.attrs[k] = v
        for t, sl in ((0, slice(0, N_GAS)), (1, slice(N_GAS, N_GAS + N_DM))):
            g = f.create_group(f"PartType{t}")
            g["Coordinates"] = a["pos"][sl]
            g["Velocities"] = a["vel"][sl]
            g["ParticleIDs"] = a["ids"][sl]
            g["Masses"] = a["mass"][sl]
            if t == 0:
                g["InternalEnergy"] = a["u"]
                for k, v in (gas_extra or {}).items():
                    g[k] = v
        for name, build in (extra_groups or {}).items():
            build(f.create_group(name))


def write_gadget1(path, npart=(N_GAS, N_DM, 0, 0, 0, 0), markers=None, flag_entropy=0, a=None):
    """A GADGET-2 format-1 binary IC (float blocks, 32-bit IDs); `markers`
    replaces the leading record marker of a block by name."""
    import numpy as np

    a = a or scene_arrays()
    markers = markers or {}
    n = sum(npart)
    hdr = struct.pack("<6i", *npart) + struct.pack("<6d", *([0.0] * 6))
    hdr += struct.pack("<ddii", 0.0, 0.0, 0, 0) + struct.pack("<6I", *npart) + struct.pack("<ii", 0, 1)
    hdr += struct.pack("<dddd", 0.0, 0.0, 0.0, 1.0) + struct.pack("<ii", 0, 0) + struct.pack("<6I", *([0] * 6))
    hdr += struct.pack("<i", flag_entropy)
    hdr = hdr.ljust(256, b"\0")
    blocks = [("HEADER", hdr)]
    if n:
        blocks += [
            ("POS", a["pos"][:n].astype("<f4").tobytes()),
            ("VEL", a["vel"][:n].astype("<f4").tobytes()),
            ("ID", a["ids"][:n].astype("<u4").tobytes()),
            ("MASS", a["mass"][:n].astype("<f4").tobytes()),
            ("U", a["u"][: npart[0]].astype("<f4").tobytes()),
        ]
    with open(path, "wb") as f:
        for name, payload in blocks:
            f.write(struct.pack("<I", markers.get(name, len(payload))))
            f.write(payload)
            f.write(struct.pack("<I", len(payload)))


# ---------------------------------------------------------------- the cases
# Each builder gets the case folder and writes ics.hdf5 (or ics.dat); it may
# also prepare the output folder `out` or return extra parameter keys.

import numpy  # noqa: E402  (the builders use it; `list` works without h5py)

np = numpy


@case("h5_numpart_2pow64", 1, r"ics\.hdf5: /Header NumPart_ThisFile\[0\] = 9223372036854775807 but "
      r".*ics\.hdf5:/PartType0/Coordinates has 100 rows")
def _(d):
    write_hdf5(d / "ics.hdf5", counts=np.array([2**64 - 1, N_DM, 0, 0, 0, 0], dtype=np.uint64))


@case("h5_numpart_1e11", 1, r"NumPart_ThisFile\[1\] = 100000000000 but .*PartType1/Coordinates has 100 rows")
def _(d):
    write_hdf5(d / "ics.hdf5", counts=np.array([N_GAS, 10**11, 0, 0, 0, 0], dtype=np.uint64))


@case("h5_numpart_negative", 1, r"NumPart_ThisFile\[1\] = -5 is negative")
def _(d):
    write_hdf5(d / "ics.hdf5", counts=np.array([N_GAS, -5, 0, 0, 0, 0], dtype=np.int32))


@case("h5_parttype2_count_zero", 1, r"ics\.hdf5:/PartType2 holds 10 particles but .*NumPart_ThisFile\[2\] = 0 "
      r"\(the group would be dropped\)")
def _(d):
    def part2(g):
        g["Coordinates"] = np.random.default_rng(2).random((10, 3))
        g["Velocities"] = np.zeros((10, 3))
        g["ParticleIDs"] = np.arange(1000, 1010, dtype=np.uint64)
        g["Masses"] = np.full(10, 0.01)

    write_hdf5(d / "ics.hdf5", extra_groups={"PartType2": part2})


@case("h5_numpart_total_disagrees", 1, r"NumPart_Total\[1\] = 150 but the file's PartType1 groups hold 100")
def _(d):
    write_hdf5(d / "ics.hdf5", header={"NumPart_Total": np.array([N_GAS, 150, 0, 0, 0, 0], dtype=np.uint32)})


@case("h5_declared_rows_without_data", 1, r"PartType1/Coordinates: declares 1000000000 rows but holds no data")
def _(d):
    import h5py

    write_hdf5(d / "ics.hdf5", counts=np.array([N_GAS, 10**9, 0, 0, 0, 0], dtype=np.uint64),
               header={"NumPart_Total": np.array([N_GAS, 10**9, 0, 0, 0, 0], dtype=np.uint32)})
    with h5py.File(d / "ics.hdf5", "a") as f:
        del f["PartType1/Coordinates"]
        f["PartType1"].create_dataset("Coordinates", shape=(10**9, 3), dtype="f8", chunks=(65536, 3))


@case("h5_count_beyond_memory", 1, r"ics\.hdf5: 100000000100 particles need at least 1\.28e\+04 GB of memory; this "
      r"machine has [\d.e+]+ GB")
def _(d):
    import h5py

    # A dataset of 10^11 rows of which one chunk holds data: the file is
    # small and consistent with its header, the count is still impossible.
    write_hdf5(d / "ics.hdf5", counts=np.array([N_GAS, 10**11, 0, 0, 0, 0], dtype=np.uint64),
               header={"NumPart_Total": np.array([N_GAS, 10**11 % 2**32, 0, 0, 0, 0], dtype=np.uint32),
                       "NumPart_Total_HighWord": np.array([0, 10**11 // 2**32, 0, 0, 0, 0], dtype=np.uint32)})
    with h5py.File(d / "ics.hdf5", "a") as f:
        del f["PartType1/Coordinates"]
        c = f["PartType1"].create_dataset("Coordinates", shape=(10**11, 3), dtype="f8", chunks=(1024, 3))
        c[:1024] = np.random.default_rng(3).random((1024, 3))


@case("h5_num_files_2pow31", 1, r"ics\.hdf5: /Header NumFilesPerSnapshot = 2147483647 is not in \[1, 65536\]")
def _(d):
    write_hdf5(d / "ics.hdf5", header={"NumFilesPerSnapshot": np.int32(2**31 - 1)})


@case("h5_num_files_negative", 1, r"ics\.hdf5: /Header NumFilesPerSnapshot = -3 is not in \[1, 65536\]")
def _(d):
    write_hdf5(d / "ics.hdf5", header={"NumFilesPerSnapshot": np.int32(-3)})


@case("h5_smoothing_length_nan", 1, r"PartType0/SmoothingLength: particle ID 4 has h = nan \(must be finite and > 0")
def _(d):
    h = np.full(N_GAS, 0.1)
    h[3] = np.nan
    write_hdf5(d / "ics.hdf5", gas_extra={"SmoothingLength": h})


@case("h5_velocity_1e300", 1, r"PartType1/Velocities: particle ID 108 at \(.*\) \(index 107\) has v = \(1e\+300, .*\) "
      r"\(must be finite, \|x\| <= 1e\+37\)")
def _(d):
    a = scene_arrays()
    a["vel"][107, 0] = 1e300
    write_hdf5(d / "ics.hdf5", a)


@case("h5_internal_energy_1e300", 1, r"PartType0/InternalEnergy: particle ID 8 at \(.*\) has u = 1e\+300 "
      r"\(must be > 0: finite, between 1e-37 and 1e\+37\)")
def _(d):
    a = scene_arrays()
    a["u"][7] = 1e300
    write_hdf5(d / "ics.hdf5", a)


@case("h5_mass_underflows_float32", 1, r"PartType1/Masses: particle ID 151 at .* has mass 1e-300")
def _(d):
    a = scene_arrays()
    a["mass"][150] = 1e-300
    write_hdf5(d / "ics.hdf5", a)


@case("h5_metallicity_5", 1, r"PartType0/Metallicity: particle ID 1 at .* has Z = 5 \(a mass fraction: 0 <= Z <= 1\)")
def _(d):
    write_hdf5(d / "ics.hdf5", gas_extra={"Metallicity": np.full(N_GAS, 5.0)})


@case("h5_metallicity_nan", 1, r"PartType0/Metallicity: particle ID 3 at .* has Z = nan")
def _(d):
    z = np.full(N_GAS, 0.02)
    z[2] = np.nan
    write_hdf5(d / "ics.hdf5", gas_extra={"Metallicity": z})


def metallicity_kept(d):
    import h5py

    with h5py.File(d / "out" / "snapshot_000.hdf5") as f:
        z = f["PartType0/Metallicity"][:]
    assert np.allclose(z, 0.02, rtol=1e-6), f"IC Metallicity 0.02 came out as {z[:5]}"


@case("h5_metallicity_honoured_by_chemistry", 0, None, command="run", keys={"ChemistryOn": "1", "TimeMax": "0.0005"},
      after=metallicity_kept)
def _(d):
    write_hdf5(d / "ics.hdf5", gas_extra={"Metallicity": np.full(N_GAS, 0.02)})


@case("h5_metallicity_honoured_by_cooling", 0, None, command="run", keys={"CoolingOn": "1", "TimeMax": "0.0005"},
      after=metallicity_kept)
def _(d):
    write_hdf5(d / "ics.hdf5", gas_extra={"Metallicity": np.full(N_GAS, 0.02)})


@case("h5_flag_entropy_ics", 1, r"ics\.hdf5: /Header Flag_Entropy_ICs = 1: the InternalEnergy datasets would hold "
      r"entropies")
def _(d):
    write_hdf5(d / "ics.hdf5", header={"Flag_Entropy_ICs": np.int32(1)})


@case("h5_element_abundances", 1, r"PartType0/ElementAbundance: element abundances in initial conditions are not read")
def _(d):
    write_hdf5(d / "ics.hdf5", extra_groups={})
    import h5py

    with h5py.File(d / "ics.hdf5", "a") as f:
        f["PartType0"].create_group("ElementAbundance")["Iron"] = np.full(N_GAS, 1e-3)


@case("g1_zero_particles", 1, r"ics\.dat: HEADER: the particle counts are all 0", ic="dat")
def _(d):
    write_gadget1(d / "ics.dat", npart=(0, 0, 0, 0, 0, 0))


@case("g1_count_beyond_file", 1, r"ics\.dat: HEADER counts 2147483647 particles but the POS block has 2400 bytes, "
      r"not 25769803764 \(float\)",
      ic="dat")
def _(d):
    write_gadget1(d / "ics.dat")
    raw = bytearray((d / "ics.dat").read_bytes())
    raw[4 + 4: 4 + 8] = struct.pack("<i", 2**31 - 1 - N_GAS)  # npart[1]: with the gas, 2^31-1 in all
    (d / "ics.dat").write_bytes(bytes(raw))


@case("g1_block_marker_0xFFFFFFF0", 1, r"ics\.dat: VEL block: record marker says 4294967280 bytes but only \d+ "
      r"remain in the file", ic="dat")
def _(d):
    write_gadget1(d / "ics.dat", markers={"VEL": 0xFFFFFFF0})


@case("g1_flag_entropy", 1, r"ics\.dat: HEADER: flag_entropy_instead_u = 1", ic="dat")
def _(d):
    write_gadget1(d / "ics.dat", flag_entropy=1)


@case("p_hex_number", 2, r"p\.param:\d+: DesNumNgb: '0x20' is not a number", keys={"DesNumNgb": "0x20"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_integer_trailing_garbage", 2, r"p\.param:\d+: MaxSteps: '5abc' is not an integer", keys={"MaxSteps": "5abc"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_output_list_trailing_garbage", 1, r"times\.txt:2: not a time: '0\.0015abc'",
      keys={"OutputListOn": "1", "OutputListFilename": "times.txt"})
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "times.txt").write_text("0.001\n0.0015abc\n")


@case("p_output_list_two_per_line", 1, r"times\.txt:1: one time per line \('0\.0015' after '0\.001'\)",
      keys={"OutputListOn": "1", "OutputListFilename": "times.txt"})
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "times.txt").write_text("0.001 0.0015\n")


@case("p_statistics_below_resolution", 1, r"p\.param:\d+: TimeBetStatistics: 1e-17 is below the resolution of output "
      r"times near t = 1\.002", keys={"TimeBegin": "1", "TimeMax": "1.002", "TimeBetStatistics": "1e-17"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_statistics_too_many", 1, r"p\.param:\d+: TimeBetStatistics: 1e-07 gives 200000 output times between 0 and "
      r"0\.02; at most 10000 are allowed", keys={"TimeMax": "0.02", "TimeBetStatistics": "1e-7"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_snapshot_interval_1e-300", 1, r"p\.param:\d+: TimeBetSnapshot: 1e-300 is below the resolution",
      keys={"TimeBetSnapshot": "1e-300"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_too_many_snapshots", 1, r"TimeBetSnapshot: 1e-07 gives 20001 output times .* at most 10000", keys={
    "TimeBetSnapshot": "1e-7", "TimeMax": "0.002"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("p_neighbours_beyond_gas", 1, r"p\.param:\d+: DesNumNgb: 1000 neighbours wanted, but the ICs hold only 100 gas "
      r"particles", keys={"DesNumNgb": "1000"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("dir_output_is_a_file", 1, r"p\.param:2: OutputDir: '.*out' exists and is not a folder")
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "out").write_text("not a folder\n")


@case("dir_output_under_a_file", 1, r"p\.param:2: OutputDir: cannot create '.*afile/out': '.*afile' is not a folder",
      keys={"OutputDir": "afile/out"})
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "afile").write_text("x\n")


@case("dir_output_in_proc", 1, r"p\.param:2: OutputDir: cannot create '/proc/mpsph-fuzz/out' in '/proc'",
      keys={"OutputDir": "/proc/mpsph-fuzz/out"})
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("dir_output_read_only", 1, r"p\.param:2: OutputDir: cannot write into '.*ro': Permission denied",
      keys={"OutputDir": "ro"})
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "ro").mkdir()
    (d / "ro" / "notes.txt").write_text("mine\n")
    os.chmod(d / "ro", 0o555)


def earlier_run(out, snapshots=6):
    """An output folder as a finished run leaves it."""
    out.mkdir(parents=True, exist_ok=True)
    for k in range(snapshots):
        (out / f"snapshot_{k:03d}.hdf5").write_bytes(b"earlier run %d" % k)
    for name in ("energy.txt", "timings.txt", "info.txt", "parameters-usedvalues"):
        (out / name).write_text(f"earlier run: {name}\n")
    (out / "my_notes.txt").write_text("not a run output\n")


@case("data_second_run_refused", 1, r"p\.param:2: OutputDir: '.*out' holds another run's outputs \(energy\.txt, "
      r"info\.txt, parameters-usedvalues, \.\.\. \(10 files\)\); .* --overwrite")
def _(d):
    write_hdf5(d / "ics.hdf5")
    earlier_run(d / "out")


@case("data_ic_is_first_snapshot", 1, r"OutputDir: the initial conditions .*out/snapshot_000\.hdf5 lie in OutputDir "
      r"under a name this run writes", overwrite=True, keys={"InitCondFile": "out/snapshot_000.hdf5"})
def _(d):
    (d / "out").mkdir()
    write_hdf5(d / "out" / "snapshot_000.hdf5")


def no_mixture(d):
    out = d / "out"
    names = sorted(p.name for p in out.iterdir())
    assert names == ["energy.txt", "info.txt", "my_notes.txt", "parameters-usedvalues", "snapshot_000.hdf5",
                     "snapshot_001.hdf5", "snapshot_002.hdf5", "timings.txt"], names
    assert (out / "my_notes.txt").read_text() == "not a run output\n"
    assert b"earlier run" not in (out / "snapshot_000.hdf5").read_bytes()[:64]
    assert "earlier run" not in (out / "energy.txt").read_text()


@case("data_overwrite_replaces_the_earlier_run", 0, None, command="run", overwrite=True, after=no_mixture)
def _(d):
    write_hdf5(d / "ics.hdf5")
    earlier_run(d / "out")


def temporaries_gone(d):
    left = sorted(p.name for p in (d / "out").glob("*.tmp.*"))
    assert left == [], f"temporaries of killed writes left: {left}"


@case("data_killed_write_temporaries_removed", 0, None, command="run", after=temporaries_gone)
def _(d):
    write_hdf5(d / "ics.hdf5")
    (d / "out").mkdir()
    # PIDs above the kernel's pid_max never run
    (d / "out" / "snapshot_003.hdf5.tmp.99999999").write_bytes(b"half a snapshot")


def final_snapshot(d):
    import h5py

    snaps = sorted((d / "out").glob("snapshot_*.hdf5"))
    assert [p.name for p in snaps] == ["snapshot_000.hdf5", "snapshot_001.hdf5"], snaps
    with h5py.File(snaps[-1]) as f:
        t = f["Header"].attrs["Time"]
        assert 0 < t < 0.002, t
        assert np.all(np.isfinite(f["PartType1/Velocities"][:]))


@case("data_max_steps_final_snapshot", 0, None, command="run", keys={"MaxSteps": "3", "TimeBetSnapshot": "0"},
      after=final_snapshot)
def _(d):
    write_hdf5(d / "ics.hdf5")


@case("geo_system_inside_softening", 1, r"ics\.hdf5: the particles span .* code lengths, less than the softening "
      r"support 0\.14")
def _(d):
    a = scene_arrays()
    a["pos"] *= 1e-10
    write_hdf5(d / "ics.hdf5", a)


@case("geo_gas_inside_the_smallest_smoothing_length", 1, r"p\.param:\d+: MinGasHsmlFractional: the smallest "
      r"smoothing length 0\.5 exceeds the extent of the gas", keys={"GravityOn": "0", "MinGasHsmlFractional": "10"})
def _(d):
    a = scene_arrays()
    a["pos"] *= 0.01
    write_hdf5(d / "ics.hdf5", a)


@case("geo_all_at_one_point", 1, r"ics\.hdf5: all 200 particles sit at the same point \(0\.5, 0\.5, 0\.5\)")
def _(d):
    a = scene_arrays()
    a["pos"][:] = 0.5
    write_hdf5(d / "ics.hdf5", a)


def only_crash_snapshot(d):
    names = sorted(p.name for p in (d / "out").glob("*.hdf5"))
    assert names == ["crash_step0.hdf5"], names


# (the potential, written since 41b41a1 at the snapshot's own time, is beyond
# float32 too and is checked first: either field named is the right message)
@case("run_acceleration_beyond_float32", 1, r"particle ID 1 \(type 0\) at \(.*\): (Potential|Acceleration) = .*e\+\d+ at t = 0 "
      r"cannot be written to .*out/snapshot_000\.hdf5 \(beyond float32\); diagnostic snapshot .*crash_step0\.hdf5",
      command="run", after=only_crash_snapshot, keys={"GravityOn": "1"})
def _(d):
    a = scene_arrays()
    a["mass"][:] = 1e36  # representable, but G m / r^2 is not in float32
    write_hdf5(d / "ics.hdf5", a)


# ---------------------------------------------------------------- the runner

def folder_state(root):
    """Every file under `root` with its bytes' hash (None if absent)."""
    if not root.exists():
        return None
    if root.is_file():
        return {"": hashlib.sha256(root.read_bytes()).hexdigest()}
    state = {}
    for p in sorted(root.rglob("*")):
        if p.is_file():
            state[str(p.relative_to(root))] = hashlib.sha256(p.read_bytes()).hexdigest()
    return state


def parameter_text(d, c):
    keys = {"InitCondFile": "ics.hdf5" if c["ic"] == "hdf5" else "ics.dat", "OutputDir": str(d / "out")}
    keys.update(BASE_KEYS)
    keys.update(c["keys"])
    if not keys["OutputDir"].startswith("/"):
        keys["OutputDir"] = str(d / keys["OutputDir"])
    order = ["InitCondFile", "OutputDir"] + [k for k in keys if k not in ("InitCondFile", "OutputDir")]
    return "".join(f"{k} {keys[k]}\n" for k in order), Path(keys["OutputDir"])


def run_case(name, bindir, workdir):
    c = CASES[name]
    d = Path(workdir) / name
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    if name == "dir_output_read_only" and os.geteuid() == 0:
        print("skipped: root writes into read-only folders")
        return SKIPPED
    c["build"](d)
    text, out = parameter_text(d, c)
    (d / "p.param").write_text(text)
    before = folder_state(out)
    commands = ["check", "run"] if c["command"] == "both" else ["run"]
    for cmd in commands:
        args = [str(Path(bindir).resolve() / "mpsph"), cmd] + (["--overwrite"] if c["overwrite"] else []) + ["p.param"]
        r = subprocess.run(args, cwd=d, capture_output=True, text=True, timeout=120)
        where = f"{name}: mpsph {cmd}: exit {r.returncode}\nstdout: {r.stdout[-2000:]}\nstderr: {r.stderr[-2000:]}"
        assert r.returncode >= 0, f"killed by signal {-r.returncode}: " + where
        assert r.returncode == c["code"], f"expected exit status {c['code']}: " + where
        assert "internal error" not in r.stderr, where
        if c["message"]:
            lines = [l for l in r.stderr.splitlines() if l.strip()]
            errors = [l for l in lines if l.startswith("mpsph: error")]
            assert len(errors) == 1, "expected one error line: " + where
            text = "\n".join(lines[lines.index(errors[0]):])  # parameter files: the list follows
            assert re.search(c["message"], text), f"message does not match /{c['message']}/: " + where
        if c["code"] != 0 and c["command"] == "both":
            assert folder_state(out) == before, f"{name}: mpsph {cmd} changed the output folder {out}"
    if c["after"]:
        c["after"](d)
    shutil.rmtree(d, ignore_errors=True)
    return 0


def main(argv):
    if len(argv) >= 2 and argv[1] == "list":
        print("\n".join(CASES))
        return 0
    if len(argv) == 5 and argv[1] == "run":
        try:
            return run_case(argv[2], argv[3], argv[4])
        except AssertionError as e:
            print(f"FAILED: {e}", file=sys.stderr)
            return 1
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
