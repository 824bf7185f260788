#!/usr/bin/env python3
"""The whole-run benchmark of issue 19: the S06 adiabatic collapse
(`mpsph-ic collapse --mass 1e12 --ngas N --seed 1`, the accuracy parameters
of params/paper/adiabatic_M12_N9000.param) to t = 1.0224, on a given number
of ranks and threads. Prints one line per run and appends it to a CSV:

    commit,ngas,ranks,threads,steps,wall_s,cpu_s,energy_error

cpu_s is the user + system time of all the run's processes (every rank and
thread); energy_error is (E_end - E_start) / |E_start| from energy.txt.

usage: scripts/bench collapse [--ngas 9000] [--ranks 1] [--threads 1]
                              [--mpsph BIN] [--mpsph-ic BIN] [--dir DIR] [--csv FILE]
"""
import argparse
import os
import pathlib
import re
import resource
import shutil
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent.parent


def run_once(args, work):
    ic = work / f"collapse_{args.ngas}.hdf5"
    if not ic.exists():
        subprocess.run([args.mpsph_ic, "collapse", "--mass", "1e12", "--ngas", str(args.ngas), "--seed", "1",
                        "--output", str(ic)], check=True, stdout=subprocess.DEVNULL)
    template = (HERE / "params/paper/adiabatic_M12_N9000.param").read_text()
    name = f"n{args.ngas}_r{args.ranks}_t{args.threads}"
    out = work / name
    lines = []
    for line in template.splitlines():
        key = line.split()[0] if line.split() else ""
        if key == "InitCondFile":
            line = f"InitCondFile {ic}"
        elif key == "OutputDir":
            line = f"OutputDir {out}"
        elif key == "TimeMax":
            line = "TimeMax 1.0224"
        elif key == "TimeBetSnapshot":
            line = "TimeBetSnapshot 0"
        lines.append(line)
    param = work / f"{name}.param"
    param.write_text("\n".join(lines) + "\n")
    cmd = [args.mpsph, "run", "--overwrite", str(param)]
    if args.ranks > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(args.ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    log = (work / f"{name}.log").open("w")
    subprocess.run(cmd, check=True, env=env, stdout=log, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    rows = [l.split() for l in (out / "energy.txt").read_text().splitlines() if l and not l.startswith("#")]
    e0, e1 = float(rows[0][4]), float(rows[-1][4])
    text = (work / f"{name}.log").read_text()
    steps = int(re.findall(r"after (\d+) steps", text)[-1])
    version = subprocess.run([args.mpsph, "--version"], capture_output=True, text=True).stdout.split()
    commit = version[2].strip("(,") if len(version) > 2 else "?"
    return [commit, args.ngas, args.ranks, args.threads, steps, f"{wall:.1f}", f"{cpu:.1f}",
            f"{(e1 - e0) / abs(e0):+.4%}"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ngas", type=int, default=9000)
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    build = pathlib.Path(os.environ.get("MPSPH_BUILD_DIR", HERE / "build"))
    p.add_argument("--mpsph", default=str(build / "mpsph"))
    p.add_argument("--mpsph-ic", default=str(build / "mpsph-ic"))
    p.add_argument("--dir", default=str(build / "bench" / "collapse"))
    p.add_argument("--csv", default=None, help="append the line here (default DIR/collapse.csv)")
    args = p.parse_args()
    for exe in (args.mpsph, args.mpsph_ic):
        if not shutil.which(exe) and not os.access(exe, os.X_OK):
            sys.exit(f"bench collapse: {exe} is not an executable (build first, or pass --mpsph/--mpsph-ic)")
    work = pathlib.Path(args.dir)
    work.mkdir(parents=True, exist_ok=True)
    row = run_once(args, work)
    header = "commit,ngas,ranks,threads,steps,wall_s,cpu_s,energy_error"
    print(header)
    print(",".join(map(str, row)))
    csv = pathlib.Path(args.csv) if args.csv else work / "collapse.csv"
    new = not csv.exists()
    with csv.open("a") as f:
        if new:
            f.write(header + "\n")
        f.write(",".join(map(str, row)) + "\n")


if __name__ == "__main__":
    main()
