#!/usr/bin/env python3
"""Hydro test error against wall-clock time, one panel per scene.

Reads the rows the physics tests append to $MPSPH_BINARY_DIR/hydro_errors.csv
(scene,N,metric,error,wall_s,steps) and writes a PNG; --table prints the rows
as a Markdown table (the last row wins when a (scene, N, metric) repeats, so a
re-run test replaces its earlier measurement).

usage: plot_hydro_errors.py hydro_errors.csv out.png [--table] [--scenes sod,sedov,gresho]
                             [--metrics L1_density,L1_vphi]  (plot only; the table keeps every metric)
"""
import argparse
import csv
import sys


def read_rows(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["scene"], int(r["N"]), r["metric"])
            rows[key] = {
                "scene": r["scene"],
                "N": int(r["N"]),
                "metric": r["metric"],
                "error": float(r["error"]),
                "wall_s": float(r["wall_s"]),
                "steps": int(r["steps"]),
            }
    return sorted(rows.values(), key=lambda r: (r["scene"], r["metric"], r["N"]))


def markdown(rows):
    out = ["| scene | N | metric | error | wall s | steps |", "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['scene']} | {r['N']} | {r['metric']} | {r['error']:.4g} | {r['wall_s']:.3g} | {r['steps']} |")
    return "\n".join(out)


def plot(rows, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    groups = {}
    for r in rows:
        groups.setdefault((r["scene"], r["metric"]), []).append(r)
    fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 3.6), squeeze=False)
    for ax, ((scene, metric), rs) in zip(axes[0], sorted(groups.items())):
        rs = sorted(rs, key=lambda r: r["wall_s"])
        ax.loglog([r["wall_s"] for r in rs], [r["error"] for r in rs], "o-")
        for r in rs:
            ax.annotate(f"N={r['N']}", (r["wall_s"], r["error"]), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.set_title(scene, fontsize=10)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(metric)
        ax.grid(True, which="both", alpha=0.3)
        ax.xaxis.set_minor_formatter(NullFormatter())  # narrow ranges: minor labels would overlap
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--table", action="store_true", help="print a Markdown table of the rows")
    ap.add_argument("--scenes", default="", help="comma-separated scenes to keep (default: all)")
    ap.add_argument("--metrics", default="", help="comma-separated metric prefixes to plot (default: all)")
    a = ap.parse_args(argv)
    rows = read_rows(a.csv)
    if a.scenes:
        keep = set(a.scenes.split(","))
        rows = [r for r in rows if r["scene"] in keep]
    if not rows:
        sys.exit(f"plot_hydro_errors: no rows in {a.csv}")
    prefixes = [m for m in a.metrics.split(",") if m]
    plotted = [r for r in rows if not prefixes or any(r["metric"].startswith(m) for m in prefixes)]
    if not plotted:
        sys.exit(f"plot_hydro_errors: no rows with metrics {a.metrics}")
    plot(plotted, a.png)
    if a.table:
        print(markdown(rows))


if __name__ == "__main__":
    main()
