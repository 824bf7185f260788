"""Energy and momentum budget of runs, read from their energy.txt.

    python -m mpsph.energy_budget OUTDIR [OUTDIR ...]

For each run: the change of total + radiated energy from the first to the last
row, the energy radiated, and the two non-conserved terms energy.txt books
(docs/model.md, "Energy bookkeeping of decoupled runs"), all as fractions of
|E_0|; the residual d(total + radiated) - unbalanced - renewal - mass exchange is
what none of them explains (runs written before the `mass_exchange` column:
the energy that star formation and mass return move between gas and stars,
counted as 0). The residual is an energy error only where the renewal is
decoupling's jumps: in standard SPH the renewal is the density prediction's
error, which the integrator does not pay (feedback rows without decoupling:
drift +1.2 %, renewal +78 %, residual -82 % of |E_0|; docs/validation.md),
and there the drift is the energy error.

Momentum: the largest |p(t) - p(0)| over the run, in code units and, when the
run directory holds snapshots, over the last snapshot's sum of m |v| (the
scale a momentum error compares with).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np

COLUMNS = ("time", "kinetic", "thermal", "potential", "total", "px", "py", "pz", "Lx", "Ly", "Lz",
           "radiated", "total+radiated", "decoupling_unbalanced", "density_renewal")


@dataclass
class Budget:
    """Fractions of |E_0| unless named otherwise."""

    run: str
    t_end: float
    e0: float
    drift: float        # conserved(end) - conserved(0): total + radiated (- injected, with feedback)
    radiated: float
    unbalanced: float
    renewal: float
    dp_max: float       # code units
    dp_rel: float | None = None  # dp_max / sum m|v| of the last snapshot
    injected: float = 0.0        # supernova energy put into the gas (energy.txt `injected`)
    mass_exchange: float = 0.0   # energy moved by gas <-> star mass (energy.txt `mass_exchange`)

    @property
    def residual(self) -> float:
        return self.drift - self.unbalanced - self.renewal - self.mass_exchange


def read_energy(path) -> dict[str, np.ndarray]:
    """energy.txt as named columns (the header line names them)."""
    path = Path(path)
    with path.open() as f:
        header = f.readline()
    names = header.lstrip("#").split()
    # The Simulation's own columns come first; physics modules append theirs.
    if tuple(names[:len(COLUMNS)]) != COLUMNS:
        raise ValueError(f"{path}: unexpected columns {names}; this reader knows {list(COLUMNS)}")
    data = np.loadtxt(path, ndmin=2)
    if data.shape[0] < 2:
        raise ValueError(f"{path}: fewer than two rows, no budget to take")
    return {n: data[:, k] for k, n in enumerate(names)}


def budget(energy: dict[str, np.ndarray], run: str = "", momentum_scale: float | None = None) -> Budget:
    e0 = energy["total"][0]
    if e0 == 0:
        raise ValueError(f"{run}: E_0 = 0, no scale for the fractions")
    scale = abs(e0)
    # Runs written since the feedback module have `injected` and the sum it leaves conserved.
    tr = energy.get("total+radiated-injected", energy["total+radiated"])
    injected = energy.get("injected")
    exchange = energy.get("mass_exchange")
    p = np.column_stack([energy["px"], energy["py"], energy["pz"]])
    dp = float(np.max(np.linalg.norm(p - p[0], axis=1)))
    return Budget(run=run, t_end=float(energy["time"][-1]), e0=float(e0),
                  drift=float(tr[-1] - tr[0]) / scale,
                  radiated=float(energy["radiated"][-1] - energy["radiated"][0]) / scale,
                  unbalanced=float(energy["decoupling_unbalanced"][-1] - energy["decoupling_unbalanced"][0]) / scale,
                  renewal=float(energy["density_renewal"][-1] - energy["density_renewal"][0]) / scale,
                  dp_max=dp, dp_rel=dp / momentum_scale if momentum_scale else None,
                  injected=float(injected[-1] - injected[0]) / scale if injected is not None else 0.0,
                  mass_exchange=float(exchange[-1] - exchange[0]) / scale if exchange is not None else 0.0)


def momentum_scale(outdir) -> float | None:
    """Sum of m|v| over all particles of the run's last snapshot, or None without snapshots."""
    snaps = sorted(Path(outdir).glob("snapshot_*.hdf5"))
    if not snaps:
        return None
    from .snapshot import load

    snap = load(snaps[-1])
    total = 0.0
    for part in snap.particles.values():
        if "Velocities" in part and "Masses" in part:
            total += float(np.sum(part["Masses"] * np.linalg.norm(part["Velocities"], axis=1)))
    return total or None


def table(budgets: list[Budget]) -> str:
    rows = ["| run | t_end | E_0 | d(total + radiated - injected) | radiated | injected | unbalanced (col 14) "
            "| renewal (col 15) | mass exchange | residual | max abs(dp) | / sum m abs(v) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    pct = lambda x: f"{100 * x:+.2f} %"  # noqa: E731
    for b in budgets:
        rel = f"{b.dp_rel:.2e}" if b.dp_rel is not None else "-"
        rows.append(f"| {b.run} | {b.t_end:.4g} | {b.e0:.5g} | {pct(b.drift)} | {100 * b.radiated:.2f} % | "
                    f"{100 * b.injected:.2f} % | "
                    f"{pct(b.unbalanced)} | {pct(b.renewal)} | {pct(b.mass_exchange)} | {pct(b.residual)} | "
                    f"{b.dp_max:.3g} | {rel} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.energy_budget", description=__doc__.split("\n\n")[0])
    ap.add_argument("outdirs", nargs="+", help="run output directories (each holds energy.txt)")
    args = ap.parse_args(argv)
    budgets = []
    for d in args.outdirs:
        path = Path(d) / "energy.txt"
        if not path.is_file():
            ap.error(f"{path}: no such file")
        budgets.append(budget(read_energy(path), run=Path(d).name, momentum_scale=momentum_scale(d)))
    print(table(budgets))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
