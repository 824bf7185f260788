#!/usr/bin/env python3
"""Cost, stability and 9000-vs-40000 change of the S06 suite's runs: a table and a plot.

    scripts/plot_suite_cost.py runs/paper/[DF]*/ [--out suite_cost]

The same as `PYTHONPATH=scripts python3 -m mpsph.suite_cost ...` (see there).
"""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from mpsph.suite_cost import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main())
