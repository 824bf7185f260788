"""Low-level writers for spec-conforming snapshot/IC files (snapshot-format.md 1.1).

Used by the synthetic test snapshots (mpsph.testing) and meant for Python IC
tools: every group and attribute is written exactly as sections 3-8 require.
"""

from __future__ import annotations

import os
from pathlib import Path

import h5py
import numpy as np

from . import h5attrs
from .spec import NTYPES, SPEC_VERSION, FieldSpec
from .units import Units

HEADER_FORBIDDEN_IN_PARAMETERS = (
    "Time", "Redshift", "MassTable", "NumPart_ThisFile", "NumPart_Total",
    "NumPart_Total_HighWord", "NumFiles",
)


def write_field(group: h5py.Group, spec: FieldSpec, data, units: Units, comoving: bool,
                compression: bool = False) -> h5py.Dataset:
    """One dataset with the OWLS, GADGET-4 and Description attribute families (section 8.6)."""
    arr = np.asarray(data, dtype=spec.dtypes[0])
    n = arr.shape[0]
    chunks = (max(1, min(n, 65536)),) + arr.shape[1:] if n > 0 else None
    kwargs = {"compression": "gzip", "shuffle": True} if compression and n > 0 else {}
    dset = group.create_dataset(spec.name, data=arr, chunks=chunks, **kwargs)
    l, m, v = spec.lmv
    factor = spec.cgs_factor(units)
    aexp = spec.aexp(comoving)
    hexp = spec.hexp(comoving)
    h5attrs.write_string(dset, "VarDescription", spec.var_description())
    h5attrs.write_scalar(dset, "CGSConversionFactor", factor, np.float64)
    h5attrs.write_scalar(dset, "aexp-scale-exponent", aexp, np.float64)
    h5attrs.write_scalar(dset, "h-scale-exponent", hexp, np.float64)
    h5attrs.write_scalar(dset, "a_scaling", aexp, np.float64)
    h5attrs.write_scalar(dset, "h_scaling", hexp, np.float64)
    h5attrs.write_scalar(dset, "length_scaling", l, np.float64)
    h5attrs.write_scalar(dset, "mass_scaling", m, np.float64)
    h5attrs.write_scalar(dset, "velocity_scaling", v, np.float64)
    h5attrs.write_scalar(dset, "to_cgs", factor, np.float64)
    h5attrs.write_string(dset, "Description", spec.description)
    return dset


def write_header(f: h5py.File, *, npart_this: list[int], npart_total: list[int],
                 mass_table: list[float], time: float, redshift: float, box_size: float,
                 nfiles: int, omega0: float, omega_lambda: float, omega_baryon: float,
                 hubble: float, flags: dict[str, int], git_commit: str = "unknown",
                 git_date: str = "unknown", double_precision: bool = True,
                 time_gyr: float | None = None) -> None:
    hdr = f.require_group("Header")
    total = np.asarray(npart_total, dtype=np.uint64)
    h5attrs.write_array(hdr, "NumPart_ThisFile", npart_this, np.uint64)
    h5attrs.write_array(hdr, "NumPart_Total", total & np.uint64(0xFFFFFFFF), np.uint32)
    h5attrs.write_array(hdr, "NumPart_Total_HighWord", total >> np.uint64(32), np.uint32)
    h5attrs.write_array(hdr, "MassTable", mass_table, np.float64)
    for name, val in (("Time", time), ("Redshift", redshift), ("BoxSize", box_size),
                      ("Omega0", omega0), ("OmegaLambda", omega_lambda),
                      ("OmegaBaryon", omega_baryon), ("HubbleParam", hubble)):
        h5attrs.write_scalar(hdr, name, val, np.float64)
    if time_gyr is not None:  # non-comoving runs: the time pynbody reports (section 3)
        h5attrs.write_scalar(hdr, "Time_GYR", time_gyr, np.float64)
    h5attrs.write_scalar(hdr, "NumFilesPerSnapshot", nfiles, np.int32)
    for name in ("Flag_Sfr", "Flag_Cooling", "Flag_Feedback", "Flag_StellarAge", "Flag_Metals"):
        h5attrs.write_scalar(hdr, name, int(flags.get(name, 0)), np.int32)
    h5attrs.write_scalar(hdr, "Flag_Entropy_ICs", 0, np.int32)
    h5attrs.write_scalar(hdr, "Flag_DoublePrecision", int(double_precision), np.int32)
    h5attrs.write_string(hdr, "Git_commit", git_commit)
    h5attrs.write_string(hdr, "Git_date", git_date)
    h5attrs.write_string(hdr, "SnapshotSpecVersion", SPEC_VERSION)


def write_parameters(f: h5py.File, params: dict) -> None:
    grp = f.require_group("Parameters")
    for key, val in params.items():
        if key in HEADER_FORBIDDEN_IN_PARAMETERS:
            raise ValueError(f"/Parameters must not contain {key} (snapshot-format.md section 4)")
        h5attrs.write_value(grp, key, val)


def write_config(f: h5py.File, config: dict) -> None:
    """``/Config``: switches as int32 1, values as float64 or fixed strings (section 5)."""
    grp = f.require_group("Config")
    for key, val in config.items():
        if key in ("VORONOI", "AMR"):
            raise ValueError(f"/Config must not contain {key}")
        h5attrs.write_value(grp, key, val)


def write_units(f: h5py.File, units: Units) -> None:
    grp = f.require_group("Units")
    for key, val in units.units_group().items():
        h5attrs.write_scalar(grp, key, val, np.float64)


def atomic_path(final: Path) -> Path:
    """Temporary name in the same directory (files are renamed when complete, section 1)."""
    return final.with_name(final.name + f".tmp{os.getpid()}")


def commit_file(tmp: Path, final: Path) -> None:
    if final.exists():
        final.replace(final.with_name(final.name + ".bak"))
    tmp.replace(final)


def snapshot_file_names(output_dir: Path, base: str, snapnum: int, nfiles: int) -> list[Path]:
    """Section 1 naming; ``base`` must not contain a dot."""
    if "." in base:
        raise ValueError(f"SnapshotFileBase {base!r} must not contain '.'")
    tag = f"{snapnum:03d}"
    if nfiles == 1:
        return [output_dir / f"{base}_{tag}.hdf5"]
    return [output_dir / f"snapdir_{tag}" / f"{base}_{tag}.{i}.hdf5" for i in range(nfiles)]


__all__ = [
    "write_field", "write_header", "write_parameters", "write_config", "write_units",
    "snapshot_file_names", "atomic_path", "commit_file", "NTYPES",
]
