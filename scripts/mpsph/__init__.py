"""Python side of mpsph: snapshot conformance checking, loading and analysis.

Import with ``PYTHONPATH=scripts``. Sub-modules:

- :mod:`mpsph.spec`       machine-readable form of docs/snapshot-format.md (section 8 catalogue)
- :mod:`mpsph.snapcheck`  structural conformance checker (section 11.1)
- :mod:`mpsph.snapshot`   loaders (h5py, yt, pynbody)
- :mod:`mpsph.testing`    synthetic, spec-conforming snapshot writer
- :mod:`mpsph.analysis`   analysis definitions of physics.md section 9
- :mod:`mpsph.timeseries` Table 1's quantities over all snapshots of a run (Figs 6, 7, 9:
  :mod:`mpsph.figure6`, :mod:`mpsph.figure7`, :mod:`mpsph.figure9`)
"""

SNAPSHOT_SPEC_VERSION = "1.0"
