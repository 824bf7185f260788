"""Where the supernova energy of runs went, read from their feedback.txt.

    python -m mpsph.sn_energy RUN_DIR [RUN_DIR ...] [--out STEM]

At the last row of each run's feedback.txt, as fractions of the supernova
energy E_SN = E_snii + E_snia (physics.md §8.4): radiated at once (ε_r),
thermalised in the hot neighbours (ε_h), put into the cold neighbours'
reservoirs (ε_c), and kept for want of gas; and what became of the
reservoirs: dumped on promotion, thermalised as phase noise (a particle
with a reservoir that turned hot without promotion; S06 expect ~1e-5 of
E_SN), lost when its particle formed a star, and still held at the end.
The two identities of §8.4 are checked on the way:
E_SN = radiated + hot + reservoirs + no gas, and
reservoirs = promoted + noise + lost at SF + held.

Writes STEM.md (the table), STEM.csv (the numbers) and STEM.png (one bar
per run).
"""

from __future__ import annotations

import argparse
import csv
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .sfrlog import read_named_columns

# Identities hold to round-off; a larger gap means an unbooked flow.
IDENTITY_TOLERANCE = 1e-6


@dataclass
class SnEnergy:
    """Fractions of e_sn (code energy units)."""

    run: str
    t_end: float
    e_sn: float
    radiated: float
    hot: float
    reservoirs: float
    no_gas: float
    promoted: float
    noise: float
    sf_lost: float
    held: float

    @property
    def split_gap(self) -> float:
        return 1.0 - (self.radiated + self.hot + self.reservoirs + self.no_gas)

    @property
    def reservoir_gap(self) -> float:
        return self.reservoirs - (self.promoted + self.noise + self.sf_lost + self.held)


# The feedback.txt columns this reads (src/feedback/module.cpp writes them).
COLUMNS = ("time", "E_snii", "E_snia", "E_radiated", "E_hot", "E_to_reservoirs", "E_lost_no_gas", "E_promoted",
           "E_noise", "E_sf_lost", "E_reservoir_total")


def read_last_row(path) -> dict[str, float]:
    """The last row of feedback.txt by column name."""
    columns = read_named_columns(path, COLUMNS)
    if not len(columns["time"]):
        raise ValueError(f"{path}: no rows")
    return {name: float(values[-1]) for name, values in columns.items()}


def sn_energy(row: dict[str, float], run: str = "") -> SnEnergy:
    e_sn = row["E_snii"] + row["E_snia"]
    if not e_sn > 0:
        raise ValueError(f"{run}: no supernova energy yet (E_snii + E_snia = {e_sn})")
    f = lambda key: float(row[key]) / e_sn  # noqa: E731
    return SnEnergy(run=run, t_end=float(row["time"]), e_sn=float(e_sn), radiated=f("E_radiated"), hot=f("E_hot"),
                    reservoirs=f("E_to_reservoirs"), no_gas=f("E_lost_no_gas"), promoted=f("E_promoted"),
                    noise=f("E_noise"), sf_lost=f("E_sf_lost"), held=f("E_reservoir_total"))


def table(rows: list[SnEnergy]) -> str:
    out = ["| run | t | E_SN (code) | radiated | hot | reservoirs | no gas | promoted | phase noise | lost at SF "
           "| held at the end | identity gaps |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append(f"| {r.run} | {r.t_end:.4g} | {r.e_sn:.4g} | {r.radiated:.3f} | {r.hot:.3f} | {r.reservoirs:.3f} | "
                   f"{r.no_gas:.3f} | {r.promoted:.3f} | {r.noise:.3f} | {r.sf_lost:.3f} | {r.held:.3f} | "
                   f"{r.split_gap:.1e}, {r.reservoir_gap:.1e} |")
    return "\n".join(out)


def plot(rows: list[SnEnergy], path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    parts = [("hot", "hot neighbours", "tab:red"), ("promoted", "reservoir → promotion", "tab:orange"),
             ("noise", "reservoir → phase noise", "tab:purple"), ("held", "reservoir still held", "tab:blue"),
             ("sf_lost", "reservoir lost at SF", "tab:gray"), ("radiated", "radiated", "black"),
             ("no_gas", "no gas", "tab:olive")]
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(rows) + 1.6))
    y = np.arange(len(rows))[::-1]
    left = np.zeros(len(rows))
    for key, label, colour in parts:
        w = np.array([getattr(r, key) for r in rows])
        ax.barh(y, w, left=left, color=colour, label=label)
        left += w
    ax.set_yticks(y, [r.run for r in rows])
    ax.set_xlim(0, 1)
    ax.set_xlabel("fraction of the supernova energy")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25 if len(rows) < 4 else -0.08), ncol=3, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.sn_energy", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dirs", nargs="+", help="run output directories (each holds feedback.txt)")
    ap.add_argument("--out", default="sn_energy", help="output stem (default sn_energy)")
    args = ap.parse_args(argv)
    rows = []
    for d in args.run_dirs:
        path = Path(d) / "feedback.txt"
        if not path.is_file():
            ap.error(f"{path}: no such file (a run without feedback writes none)")
        try:
            rows.append(sn_energy(read_last_row(path), run=Path(d).name))
        except ValueError as e:
            ap.error(str(e))
    text = table(rows)
    print(text)
    for r in rows:
        if abs(r.split_gap) > IDENTITY_TOLERANCE or abs(r.reservoir_gap) > IDENTITY_TOLERANCE:
            print(f"warning: {r.run}: the supernova energy's books do not close "
                  f"(gaps {r.split_gap:.2e} and {r.reservoir_gap:.2e} of E_SN)")
    Path(args.out + ".md").write_text(text + "\n")
    with open(args.out + ".csv", "w", newline="") as f:
        names = list(asdict(rows[0]).keys()) + ["split_gap", "reservoir_gap"]
        w = csv.writer(f)
        w.writerow(names)
        for r in rows:
            w.writerow(list(asdict(r).values()) + [r.split_gap, r.reservoir_gap])
    plot(rows, args.out + ".png")
    print(f"wrote {args.out}.md, {args.out}.csv, {args.out}.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
