"""Cost, stability and resolution error of the S06 suite's runs (issue 15, items 5 and 6).

    python -m mpsph.suite_cost RUN_DIR... [--out suite_cost] [--time 1.0]

For every run: wall time, steps, particle updates and wall time per update;
the smallest time-step bin its progress lines show; whether it finished; the
energy budget (drift of total + radiated - injected and the residual that no
booked term explains, as fractions of |E_0|); and the four Table 1 columns.
For every pair X / X-H (9000 and 40000 particles per component) the change of
each Table 1 column against the cost ratio. Writes <out>.md, <out>.csv,
<out>_pairs.csv and <out>.png (|change| against the update ratio and, where both
wall times cover whole runs, the wall-time ratio).

Where the numbers come from:
- wall time: the "finished at ... s wall" line of the run's log (paper-suite
  writes it to <RUN_DIR>.log; --log-suffix changes that), the whole run's
  when it was resumed (the line then names the time "since the resume" too);
  builds before that was checkpointed wrote the last process's time only, and
  such a run gets a note;
- steps and particle updates: the totals line of timings.txt (`steps=`,
  `updates=`, counted over the whole run, resumes included);
- smallest bin: the progress lines (every ProgressEvery steps, so a sample),
  bin b being a step of 2^(b - 28) of the output segment; dt_min uses the
  run's TimeBetStatistics (else TimeBetSnapshot) as the segment length.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from . import table1
from .energy_budget import budget, read_energy

MAX_BIN = 28  # include/mpsph/time/timeline.hpp
COLUMNS = ("mstar_over_mbar", "munbound_over_mbar", "fmet_hot", "fmet_stars")
COLUMN_TITLES = {"mstar_over_mbar": "M_star/M_bar", "munbound_over_mbar": "M_unbound/M_bar",
                 "fmet_hot": "f_met^hot", "fmet_stars": "f_met^stars"}
FINISHED = re.compile(r"finished at t = (\S+) after (\d+) steps, (\S+) s wall( \(\S+ s since the resume\))?")
BINS = re.compile(r"\bbins((?: \d+:\d+\*?)+)")


@dataclass
class RunCost:
    name: str
    n_gas: int | None
    finished: bool
    resumed: bool
    wall_s: float | None
    steps: int | None
    updates: int | None
    gas_updates: int | None
    min_bin: int | None
    dt_min: float | None
    drift: float | None
    residual: float | None
    table: dict[str, float | None] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    whole_wall: bool = True   # wall_s covers the whole run (not the last process of a resumed one)

    @property
    def us_per_update(self) -> float | None:
        if self.wall_s is None or not self.updates:
            return None
        return 1e6 * self.wall_s / self.updates


def timings_totals(path: Path) -> dict[str, str]:
    """key=value pairs of timings.txt's last '# cumulative:' line ({} if none)."""
    if not path.is_file():
        return {}
    lines = [l for l in path.read_text().splitlines() if l.startswith("# cumulative:")]
    if not lines:
        return {}
    return dict(kv.split("=", 1) for kv in lines[-1].split()[2:] if "=" in kv)


def read_log(path: Path) -> tuple[bool, bool, float | None, int | None]:
    """(finished, resumed, wall seconds, whole run's wall?, smallest bin seen) from a run's stdout log."""
    if not path.is_file():
        return False, False, None, False, None
    finished, resumed, wall, whole, low = False, False, None, False, None
    for line in path.read_text(errors="replace").splitlines():
        if line.startswith("resumed from"):
            resumed = True
        m = FINISHED.search(line)
        if m:
            finished, wall, whole = True, float(m.group(3)), not resumed or m.group(4) is not None
        m = BINS.search(line)
        if m:
            bins = [int(x.split(":")[0]) for x in m.group(1).split()]
            low = min(bins + ([low] if low is not None else []))
    return finished, resumed, wall, whole, low


def measure(run_dir, *, t_gyr: float = 1.0, log_suffix: str = ".log") -> RunCost:
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise SystemExit(f"error: {run_dir}: not a directory")
    name = run_dir.resolve().name
    used = table1.read_used_values(run_dir / "parameters-usedvalues") \
        if (run_dir / "parameters-usedvalues").is_file() else {}
    counts = table1.read_info_counts(run_dir / "info.txt") if (run_dir / "info.txt").is_file() else {}
    finished, resumed, wall, whole, low = read_log(run_dir.with_name(run_dir.name + log_suffix))
    tot = timings_totals(run_dir / "timings.txt")
    notes = []
    if wall is not None and not whole:
        notes.append("wall time of the last process only (a build that did not checkpoint the run's wall time)")
    if wall is None and tot:
        areas = [float(v) for k, v in tot.items() if k not in ("steps", "updates", "gas_updates")]
        wall = sum(areas)
        notes.append("wall time = sum of timings.txt's areas (no finished line in the log)")
    seg = None
    for key in ("TimeBetStatistics", "TimeBetSnapshot"):
        v = table1._number(used.get(key))
        if v:
            seg = v
            break
    drift = residual = None
    if (run_dir / "energy.txt").is_file():
        try:
            b = budget(read_energy(run_dir / "energy.txt"), run=name)
            drift, residual = b.drift, b.residual
        except ValueError as e:
            notes.append(str(e))
    cols: dict[str, float | None] = {c: None for c in COLUMNS}
    try:
        r = table1.measure_run(run_dir, t_gyr=t_gyr)
        cols = {c: getattr(r.fractions, c) for c in COLUMNS}
        notes += r.notes
    except (FileNotFoundError, ValueError) as e:
        notes.append(f"Table 1 columns not measured: {e}")
    as_int = lambda k: int(tot[k]) if k in tot else None  # noqa: E731
    return RunCost(name=name, n_gas=counts.get("gas"), finished=finished, resumed=resumed, wall_s=wall,
                   whole_wall=wall is None or whole,
                   steps=as_int("steps"), updates=as_int("updates"), gas_updates=as_int("gas_updates"),
                   min_bin=low, dt_min=None if low is None or seg is None else seg * 2.0 ** (low - MAX_BIN),
                   drift=drift, residual=residual, table=cols, notes=notes)


@dataclass
class Pair:
    low: RunCost
    high: RunCost

    @property
    def cost_ratio(self) -> float | None:
        a, b = self.low.wall_s, self.high.wall_s
        return b / a if a and b else None

    @property
    def whole_wall(self) -> bool:
        """Both wall times cover their whole runs, so cost_ratio compares like with like."""
        return self.low.whole_wall and self.high.whole_wall

    @property
    def update_ratio(self) -> float | None:
        a, b = self.low.updates, self.high.updates
        return b / a if a and b else None

    def change(self, column: str) -> float | None:
        a, b = self.low.table.get(column), self.high.table.get(column)
        return None if a is None or b is None else b - a


def pairs(runs: list[RunCost]) -> list[Pair]:
    """X with X-H, for every X-H whose twin is among the runs."""
    by_name = {r.name: r for r in runs}
    return [Pair(by_name[r.name[:-2]], r) for r in runs if r.name.endswith("-H") and r.name[:-2] in by_name]


def _f(x, fmt="%.3f", missing="—"):
    return missing if x is None or (isinstance(x, float) and math.isnan(x)) else fmt % x


def markdown(runs: list[RunCost], prs: list[Pair], t_gyr: float) -> str:
    out = [f"| run | N_gas | finished | wall s | steps | updates | µs/update | smallest bin (dt) | "
           f"energy drift | residual | " + " | ".join(COLUMN_TITLES[c] for c in COLUMNS) + f" (t = {t_gyr:g}) |",
           "|" + " --- |" * (10 + len(COLUMNS))]
    for r in runs:
        fin = ("yes" if r.finished else "no") + (" (resumed)" if r.resumed else "")
        bin_txt = "—" if r.min_bin is None else f"{r.min_bin} ({_f(r.dt_min, '%.2e')})"
        pct = lambda x: _f(None if x is None else 100 * x, "%+.2f %%")  # noqa: E731
        out.append(f"| {r.name} | {_f(r.n_gas, '%d')} | {fin} | {_f(r.wall_s, '%.0f')} | {_f(r.steps, '%d')} | "
                   f"{_f(r.updates, '%d')} | {_f(r.us_per_update, '%.1f')} | {bin_txt} | {pct(r.drift)} | "
                   f"{pct(r.residual)} | " + " | ".join(_f(r.table.get(c)) for c in COLUMNS) + " |")
    if prs:
        out += ["", "| pair | wall ratio | update ratio | " + " | ".join("Δ " + COLUMN_TITLES[c] for c in COLUMNS) + " |",
                "|" + " --- |" * (3 + len(COLUMNS))]
        for p in prs:
            out.append(f"| {p.high.name} / {p.low.name} | {_f(p.cost_ratio, '%.2f')} | {_f(p.update_ratio, '%.2f')} | "
                       + " | ".join(_f(p.change(c), "%+.3f") for c in COLUMNS) + " |")
    notes = [f"- {r.name}: {n}" for r in runs for n in r.notes]
    return "\n".join(out + ([""] + notes if notes else [])) + "\n"


def write_csv(runs: list[RunCost], prs: list[Pair], out: Path) -> None:
    with out.with_suffix(".csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "n_gas", "finished", "resumed", "wall_s", "steps", "updates", "gas_updates",
                    "us_per_update", "min_bin", "dt_min", "energy_drift", "energy_residual", *COLUMNS])
        for r in runs:
            w.writerow([r.name, r.n_gas, int(r.finished), int(r.resumed), r.wall_s, r.steps, r.updates,
                        r.gas_updates, r.us_per_update, r.min_bin, r.dt_min, r.drift, r.residual,
                        *[r.table.get(c) for c in COLUMNS]])
    with out.with_name(out.name + "_pairs").with_suffix(".csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["high", "low", "wall_ratio", "update_ratio", *[f"change_{c}" for c in COLUMNS]])
        for p in prs:
            w.writerow([p.high.name, p.low.name, p.cost_ratio, p.update_ratio, *[p.change(c) for c in COLUMNS]])


def plot(prs: list[Pair], path: Path) -> None:
    """|change| of each column against the particle-update ratio (left: every pair, resumes
    included) and the wall-time ratio (right: pairs whose wall times both cover the whole run)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    markers = dict(zip(COLUMNS, "osD^"))
    costs = (("particle-update ratio, 40000 / 9000 particles", lambda p: p.update_ratio),
             ("wall time ratio, 40000 / 9000 particles", lambda p: p.cost_ratio if p.whole_wall else None))
    for ax, (title, cost) in zip(axes, costs):
        for k, p in enumerate(prs):
            for c in COLUMNS:
                d, x = p.change(c), cost(p)
                if d is None or x is None:
                    continue
                ax.plot(x, abs(d), markers[c], color=f"C{k}", ms=7, label=f"{p.low.name}: {COLUMN_TITLES[c]}")
        ax.set_xlabel(title)
    axes[0].set_ylabel("|change of the Table 1 column|")
    fig.suptitle("S06 suite: resolution change against cost")
    if prs:
        axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.suite_cost", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dirs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("suite_cost"), help="output stem (default suite_cost)")
    ap.add_argument("--time", type=float, default=1.0, help="Table 1 time, h^-1 Gyr (default 1.0)")
    ap.add_argument("--log-suffix", default=".log", help="the run's log is RUN_DIR + this (default .log)")
    args = ap.parse_args(argv)
    runs = [measure(d, t_gyr=args.time, log_suffix=args.log_suffix) for d in args.run_dirs]
    prs = pairs(runs)
    text = markdown(runs, prs, args.time)
    args.out.with_suffix(".md").write_text(text)
    write_csv(runs, prs, args.out)
    plot(prs, args.out.with_suffix(".png"))
    print(text, end="")
    print(f"wrote {args.out.with_suffix('.md')}, .csv, _pairs.csv, .png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
