#!/usr/bin/env python3
"""Write the parameter files (and IC command lines) of the S06 collapse
series: the adiabatic runs (Table 1 masses at 9000+9000 particles and the
three high-resolution 40000+40000 runs) and every row of Table 1 with the
full physics (D<logM>, F<logM>-<eps_c>, F<logM>-0.5-H).

    python3 scripts/make_paper_series.py [--outdir params/paper]

Writes params/paper/adiabatic_M<logM>_N<ngas>.param and
params/paper/make_ics.sh (one `mpsph-ic collapse ...` line per run).
Parameter keys follow GADGET-2 names until the mpsph registry is final;
every key the files carry is in PARAM_KEYS / run_parameters below.
"""

import argparse
import math
import os

# --- the series (S06 Table 1): (log10 M [h^-1 Msun], N_gas = N_DM) ---
SERIES = [(9.0, 9000), (9.5, 9000), (10.0, 9000), (10.5, 9000), (11.0, 9000),
          (11.5, 9000), (12.0, 9000),
          (9.0, 40000), (10.0, 40000), (12.0, 40000)]

# --- units and time conversion (same constants as include/mpsph/core/constants.hpp) ---
UNIT_LENGTH_CM = 3.085678e21
UNIT_MASS_G = 1.989e43
UNIT_VELOCITY_CM_S = 1e5
SEC_PER_GYR = 3.155e16  # GADGET-2 SEC_PER_YEAR x 1e9, as the C++ code uses
TIME_UNIT_GYR = UNIT_LENGTH_CM / UNIT_VELOCITY_CM_S / SEC_PER_GYR  # 0.97803 h^-1 Gyr

END_TIME_GYR = 1.5        # h^-1 Gyr (S06 runs to 1.5)
SNAPSHOT_EVERY_GYR = 0.05  # h^-1 Gyr

# --- S06 softenings at 1e12 h^-1 Msun, scaled by (M/1e12)^(1/3) (ics/collapse.cpp) ---
SOFT_DM_1E12, SOFT_GAS_1E12, SOFT_STARS_1E12 = 1.50, 0.75, 1.13

# --- the IC generator's command line (src/apps/ic_main.cpp, not final) ---
IC_COMMAND = "mpsph-ic collapse --mass {mass:.6e} --ngas {ngas} --seed {seed} --output {output}"

# --- every key written, in order, with its fixed value; run-dependent ones are None ---
PARAM_KEYS = [
    ("InitCondFile", None),
    ("OutputDir", None),
    ("SnapshotFileBase", "snapshot"),
    ("TimeBegin", 0.0),
    ("TimeMax", None),
    ("TimeBetSnapshot", None),
    ("TimeOfFirstSnapshot", 0.0),
    ("ErrTolForceAcc", 0.005),
    ("ErrTolIntAccuracy", 0.025),
    ("ErrTolTheta", 0.5),
    ("CourantFac", 0.15),
    ("MaxSizeTimestep", 0.01),
    ("MinSizeTimestep", 0.0),
    ("DesNumNgb", 32),
    ("MaxNumNgbDeviation", 2),
    ("ArtBulkViscConst", 0.8),
    ("SofteningComovingClass0", None),  # gas (class of type 0)
    ("SofteningComovingClass1", None),  # dark matter (type 1)
    ("SofteningComovingClass4", None),  # stars (type 4)
    ("UnitLength_in_cm", UNIT_LENGTH_CM),
    ("UnitMass_in_g", UNIT_MASS_G),
    ("UnitVelocity_in_cm_per_s", UNIT_VELOCITY_CM_S),
    ("HubbleParam", 0.7),
    ("ComovingIntegrationOn", 0),
    ("BoxSize", 0),
]


def mass_tag(logm):
    """9.5 -> 'M9p5', 12.0 -> 'M12'."""
    s = ("%.1f" % logm).rstrip("0").rstrip(".")
    return "M" + s.replace(".", "p")


def run_name(logm, ngas):
    return "adiabatic_%s_N%d" % (mass_tag(logm), ngas)


def ic_file(logm, ngas):
    return "runs/paper/ics/collapse_%s_N%d.hdf5" % (mass_tag(logm), ngas)


def run_parameters(logm, ngas):
    """Effective key -> value map for one run."""
    scale = (10.0 ** logm / 1e12) ** (1.0 / 3.0)
    run = {
        "InitCondFile": ic_file(logm, ngas),
        "OutputDir": "runs/paper/" + run_name(logm, ngas),
        "TimeMax": END_TIME_GYR / TIME_UNIT_GYR,
        "TimeBetSnapshot": SNAPSHOT_EVERY_GYR / TIME_UNIT_GYR,
        "SofteningComovingClass0": SOFT_GAS_1E12 * scale,
        "SofteningComovingClass1": SOFT_DM_1E12 * scale,
        "SofteningComovingClass4": SOFT_STARS_1E12 * scale,
    }
    out = {}
    for key, fixed in PARAM_KEYS:
        out[key] = run[key] if fixed is None else fixed
    return out


def format_value(v):
    if isinstance(v, float):
        return "%.8g" % v
    return str(v)


def param_text(logm, ngas):
    lines = ["%% S06 adiabatic collapse, M = 10^%g h^-1 Msun, N_gas = N_DM = %d" % (logm, ngas),
             "%% written by scripts/make_paper_series.py; times in code units of %.5f h^-1 Gyr"
             % TIME_UNIT_GYR,
             "%% (end %.2f, snapshots every %.2f h^-1 Gyr)" % (END_TIME_GYR, SNAPSHOT_EVERY_GYR)]
    width = max(len(k) for k, _ in PARAM_KEYS)
    for key, value in run_parameters(logm, ngas).items():
        lines.append("%-*s  %s" % (width, key, format_value(value)))
    return "\n".join(lines) + "\n"


# --- the physics runs of S06 Table 1: D (no energy feedback) and F (eps_c) ---
SUITE_END_GYR = 1.0           # h^-1 Gyr (Table 1 is at 1.0)
SUITE_LONG_END_GYR = 1.5      # the 10^12 rows of Figs 4, 6, 7, 9 (Fig. 4 is at 1.2)
SUITE_LONG_ROWS = ("D12", "F12-0.1", "F12-0.5", "F12-0.9")
SUITE_SNAPSHOT_GYR = 0.05     # h^-1 Gyr (Figs 11, 12 are at 0.85)
SUITE_STATISTICS_GYR = 0.05   # h^-1 Gyr
SUITE_MASSES = [12.0, 11.5, 11.0, 10.5, 10.0, 9.5, 9.0]
SUITE_EPS_C = [None, 0.1, 0.5, 0.9]   # None: D run
SUITE_HIGH_RES = [(12.0, 0.5), (10.0, 0.5), (9.0, 0.5)]  # 40000 + 40000, F-0.5
PHYSICS_KEYS = [("CoolingOn", 1), ("InitialMetallicity", 0), ("DecouplingOn", 1), ("DecouplingAlpha", 50),
                ("DecouplingShockTest", "abs"), ("StarFormationOn", 1), ("StarFormationEfficiency", 0.1),
                ("StarFormationGenerations", 2), ("ChemistryOn", 1)]
FEEDBACK_KEYS = [("FeedbackOn", 1), ("FeedbackEpsilonC", None), ("FeedbackEpsilonR", 0), ("EnergyPerSN", "1e51")]


def suite_name(logm, eps_c, ngas=9000):
    """S06's names: D12, F11.5-0.5, F9-0.5-H."""
    m = ("%.1f" % logm).rstrip("0").rstrip(".")
    name = ("D%s" % m) if eps_c is None else ("F%s-%g" % (m, eps_c))
    return name + ("-H" if ngas == 40000 else "")


def suite_rows():
    """(name, log10 M, N_gas, eps_c) of every Table 1 row, in the table's order."""
    rows = [(suite_name(m, e), m, 9000, e) for m in SUITE_MASSES for e in SUITE_EPS_C]
    rows += [(suite_name(m, e, 40000), m, 40000, e) for m, e in SUITE_HIGH_RES]
    return rows


def suite_param_text(name, logm, ngas, eps_c, efficiency=0.1, source="Table 1"):
    p = run_parameters(logm, ngas)
    p["OutputDir"] = "runs/paper/" + name
    # (six digits, as the D12 and F12 files measured in docs/validation.md have them)
    t_table = float("%.6g" % (SUITE_END_GYR / TIME_UNIT_GYR))
    end_gyr = SUITE_LONG_END_GYR if name in SUITE_LONG_ROWS or source != "Table 1" else SUITE_END_GYR
    p["TimeMax"] = float("%.6g" % (end_gyr / TIME_UNIT_GYR))
    p["TimeBetSnapshot"] = t_table * SUITE_SNAPSHOT_GYR / SUITE_END_GYR
    keys = list(p.items())
    at = [k for k, _ in keys].index("TimeOfFirstSnapshot") + 1
    keys[at:at] = [("TimeBetStatistics", t_table * SUITE_STATISTICS_GYR / SUITE_END_GYR), ("ProgressEvery", 500)]
    keys += [(k, efficiency if k == "StarFormationEfficiency" else v) for k, v in PHYSICS_KEYS]
    if eps_c is not None:
        keys += [(k, eps_c if v is None else v) for k, v in FEEDBACK_KEYS]
    what = ("no energy feedback" if eps_c is None else
            "supernova energy feedback (eps_c = %g, eps_r = 0, 10^51 erg per SN)" % eps_c)
    lines = ["%% S06 run %s (%s): M = 10^%g h^-1 Msun, N_gas = N_DM = %d, metal-dependent cooling," % (name, source, logm, ngas),
             "%% star formation (c = %g), chemical enrichment by SNII and SNIa, multiphase decoupling (alpha = 50)," % efficiency,
             "%% %s. To %.1f h^-1 Gyr (code time unit %.5f h^-1 Gyr), snapshots every %.2f h^-1 Gyr."
             % (what, end_gyr, TIME_UNIT_GYR, SUITE_SNAPSHOT_GYR),
             "% Written by scripts/make_paper_series.py; run the series with scripts/paper-suite.",
             "% ICs:   " + ic_command(logm, ngas),
             "%% Run:   mpsph run params/paper/%s.param" % name,
             "%% Table: PYTHONPATH=scripts python3 -m mpsph.table1 runs/paper/%s" % name]
    width = 24
    for key, value in keys:
        lines.append("%-*s  %s" % (width, key, format_value(value)))
    return "\n".join(lines) + "\n"


# --- S06 section 4 (Fig. 13): F12-0.5 (it is Table 1's row, c = 0.1) again with
# c = 0.01, and the Milky-Way galaxy of docs/ics.md section 6 with c = 0.1 and
# 0.01; eps_r = 0, eps_c = 0.5, alpha = 50 as the F rows. To 1.5 h^-1 Gyr, read
# as code time as for every other S06 time (physics.md section 9).
SECTION4_COLLAPSE = [("F12-0.5-c0.01", 12.0, 9000, 0.5, 0.01)]
SECTION4_MILKYWAY = [("MW-c0.1", 0.1), ("MW-c0.01", 0.01)]
MILKYWAY_IC = "runs/paper/ics/milkyway.hdf5"
# S06 section 4 softenings (h^-1 kpc): gas 0.16, dark halo 0.32, disc, bulge and new stars 0.2
MILKYWAY_SOFTENINGS = [("SofteningComovingClass0", 0.16), ("SofteningComovingClass1", 0.32),
                       ("SofteningComovingClass2", 0.2), ("SofteningComovingClass3", 0.2),
                       ("SofteningComovingClass4", 0.2)]


def milkyway_param_text(name, efficiency):
    end = float("%.6g" % (SUITE_LONG_END_GYR / TIME_UNIT_GYR))
    every = float("%.6g" % (SUITE_SNAPSHOT_GYR / TIME_UNIT_GYR))
    keys = []
    for key, fixed in PARAM_KEYS:
        if key.startswith("Softening"):
            continue
        keys.append((key, {"InitCondFile": MILKYWAY_IC, "OutputDir": "runs/paper/" + name, "TimeMax": end,
                           "TimeBetSnapshot": every}.get(key, fixed)))
        if key == "TimeOfFirstSnapshot":
            keys += [("TimeBetStatistics", every), ("ProgressEvery", 500)]
        if key == "ArtBulkViscConst":
            keys += MILKYWAY_SOFTENINGS
    keys += [(k, efficiency if k == "StarFormationEfficiency" else v) for k, v in PHYSICS_KEYS]
    keys += [(k, 0.5 if v is None else v) for k, v in FEEDBACK_KEYS]
    lines = ["%% S06 section 4 run %s: the Milky-Way galaxy (SDH05 method, docs/ics.md section 6) with" % name,
             "%% metal-dependent cooling, star formation (c = %g), enrichment, decoupling (alpha = 50)," % efficiency,
             "%% supernova energy feedback (eps_c = 0.5, eps_r = 0, 10^51 erg per SN). To %.1f h^-1 Gyr, snapshots every %.2f."
             % (SUITE_LONG_END_GYR, SUITE_SNAPSHOT_GYR),
             "% Written by scripts/make_paper_series.py; run with scripts/paper-suite.",
             "% ICs:   mpsph-ic milkyway --output " + MILKYWAY_IC,
             "%% Run:   mpsph run params/paper/%s.param" % name,
             "%% Fig13: PYTHONPATH=scripts python3 -m mpsph.kennicutt runs/paper/%s" % name]
    for key, value in keys:
        lines.append("%-*s  %s" % (24, key, format_value(value)))
    return "\n".join(lines) + "\n"


def ic_command(logm, ngas, seed=1):
    return IC_COMMAND.format(mass=10.0 ** logm, ngas=ngas, seed=seed, output=ic_file(logm, ngas))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", default=os.path.join(os.path.dirname(__file__), "..", "params", "paper"))
    args = ap.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    commands = ["#!/bin/sh", "# IC generation for the S06 adiabatic series "
                "(written by scripts/make_paper_series.py)", "set -e", "mkdir -p runs/paper/ics"]
    for logm, ngas in SERIES:
        path = os.path.join(args.outdir, run_name(logm, ngas) + ".param")
        with open(path, "w") as f:
            f.write(param_text(logm, ngas))
        commands.append(ic_command(logm, ngas))
        print("wrote", os.path.normpath(path))
    for name, logm, ngas, eps_c in suite_rows():
        path = os.path.join(args.outdir, name + ".param")
        with open(path, "w") as f:
            f.write(suite_param_text(name, logm, ngas, eps_c))
        print("wrote", os.path.normpath(path))
    for name, logm, ngas, eps_c, efficiency in SECTION4_COLLAPSE:
        with open(os.path.join(args.outdir, name + ".param"), "w") as f:
            f.write(suite_param_text(name, logm, ngas, eps_c, efficiency, source="section 4"))
        print("wrote", os.path.normpath(os.path.join(args.outdir, name + ".param")))
    for name, efficiency in SECTION4_MILKYWAY:
        path = os.path.join(args.outdir, name + ".param")
        with open(path, "w") as f:
            f.write(milkyway_param_text(name, efficiency))
        print("wrote", os.path.normpath(path))
    sh = os.path.join(args.outdir, "make_ics.sh")
    with open(sh, "w") as f:
        f.write("\n".join(commands) + "\n")
    os.chmod(sh, 0o755)
    print("wrote", os.path.normpath(sh))


if __name__ == "__main__":
    main()
