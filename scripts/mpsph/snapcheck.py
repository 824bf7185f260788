"""Structural conformance checker for snapshots and ICs (snapshot-format.md 1.0, section 11.1).

Usage: ``python -m mpsph.snapcheck [--ic] FILE...``; prints one line per problem and
exits 1 if there is any. ``check_snapshot(path)`` returns the problems as strings.
Needs only h5py and numpy.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import h5py
import numpy as np

from . import spec
from .h5attrs import AttrInfo, decode
from .spec import ELEMENTS, NTYPES, SPH_KERNELS
from .units import Units

ROOT_REQUIRED = ("Header", "Parameters", "Config", "Units")
ROOT_IC_OPTIONAL = ("ICModel",)  # section 9: the generator's model numbers, attributes only
ROOT_FORBIDDEN = {
    "Constants": "makes yt choose the OWLS/EAGLE frontend",
    "RuntimePars": "makes yt choose the EAGLE frontend",
    "HashTable": "makes yt choose the EAGLE frontend",
    "FOF": "vetoes yt's GADGET frontend (group catalogues go to separate files)",
    "Group": "vetoes yt's GADGET frontend (group catalogues go to separate files)",
    "Subhalo": "vetoes yt's GADGET frontend (group catalogues go to separate files)",
    "SUBFIND": "group catalogues go to separate files",
    "Policy": "makes pynbody use its SWIFT reader",
}
HEADER_FORBIDDEN = {
    "Code": "yt compares it to 'SWIFT' (frontend choice / crash on VARLEN)",
    "GIZMO_version": "selects the GIZMO readers",
    "PKDGRAV version": "selects the PKDGRAV reader",
}
# name -> (kind, shape); kind "string" = fixed-length null-terminated ASCII
HEADER_ATTRS = {
    "NumPart_ThisFile": ("uint64", (NTYPES,)),
    "NumPart_Total": ("uint32", (NTYPES,)),
    "NumPart_Total_HighWord": ("uint32", (NTYPES,)),
    "MassTable": ("float64", (NTYPES,)),
    "Time": ("float64", ()),
    "Redshift": ("float64", ()),
    "BoxSize": ("float64", ()),
    "NumFilesPerSnapshot": ("int32", ()),
    "Omega0": ("float64", ()),
    "OmegaLambda": ("float64", ()),
    "OmegaBaryon": ("float64", ()),
    "HubbleParam": ("float64", ()),
    "Flag_Sfr": ("int32", ()),
    "Flag_Cooling": ("int32", ()),
    "Flag_Feedback": ("int32", ()),
    "Flag_StellarAge": ("int32", ()),
    "Flag_Metals": ("int32", ()),
    "Flag_Entropy_ICs": ("int32", ()),
    "Git_commit": ("string", ()),
    "Git_date": ("string", ()),
    "SnapshotSpecVersion": ("string", ()),
}
HEADER_OPTIONAL = {"Flag_DoublePrecision": ("int32", ()), "Time_GYR": ("float64", ())}
PARAMETERS_FORBIDDEN = ("Time", "Redshift", "MassTable", "NumPart_ThisFile", "NumPart_Total",
                        "NumPart_Total_HighWord", "NumFiles")
PARAMETERS_REQUIRED = (
    "UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s", "Omega0", "OmegaLambda",
    "OmegaBaryon", "HubbleParam", "BoxSize", "ComovingIntegrationOn", "TimeBegin", "TimeMax",
    "NumFilesPerSnapshot",
) + tuple(f"SofteningClassOfPartType{t}" for t in range(NTYPES))
PARAMETERS_INT = ("ComovingIntegrationOn", "NumFilesPerSnapshot") + tuple(
    f"SofteningClassOfPartType{t}" for t in range(NTYPES))
UNITS_ATTRS = ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s", "UnitTime_in_s",
               "UnitDensity_in_cgs", "UnitEnergy_in_cgs", "UnitPressure_in_cgs")
DATASET_FLOAT_ATTRS = ("CGSConversionFactor", "aexp-scale-exponent", "h-scale-exponent",
                       "a_scaling", "h_scaling", "length_scaling", "mass_scaling",
                       "velocity_scaling", "to_cgs")
DATASET_STRING_ATTRS = ("VarDescription", "Description")
LOSSLESS_ONLY = ("Coordinates", "ParticleIDs", "Masses")
PARTTYPE_GROUPS = ("ElementAbundance", "ElementAbundanceExtra")
# |Z - (1 - H - He)| allowed: a few float32 roundings of numbers of order 1.
METALLICITY_TOL = 4 * float(np.finfo(np.float32).eps)
EXPONENT_ATOL = 1e-13
FACTOR_RTOL = 1e-10
PYNBODY_RTOL = 1e-3


# --- file discovery ---------------------------------------------------------------------

def snapshot_files(path, ic: bool = False) -> tuple[list[Path], list[str]]:
    """All files of the snapshot ``path`` belongs to, and problems found on the way.
    ``ic=True``: a single IC file may have any name (``ics.hdf5``, section 9)."""
    p = Path(path)
    if p.is_dir():
        zeros = sorted(p.glob("*.0.hdf5"))
        if len(zeros) != 1:
            return [], [f"{p}: expected exactly one <base>_NNN.0.hdf5 in the directory"]
        p = zeros[0]
    if not p.is_file():
        return [], [f"{p}: no such file"]
    m = re.match(r"^(.*)\.(\d+)\.hdf5$", p.name)
    try:
        with h5py.File(p, "r") as f:
            k = int(f["Header"].attrs["NumFilesPerSnapshot"])
    except Exception as exc:  # malformed header: check the file alone
        return [p], [f"{p}: cannot read Header/NumFilesPerSnapshot ({exc})"]
    problems = []
    if m is None:
        if k != 1:
            problems.append(f"{p}: single-file name but NumFilesPerSnapshot = {k}")
        if not ic and not re.match(r"^[^.]+_\d{3,}\.hdf5$", p.name):
            problems.append(f"{p}: name is not <SnapshotFileBase>_NNN.hdf5 with a dot-free base")
        return [p], problems
    prefix = m.group(1)
    if k <= 1:
        problems.append(f"{p}: multi-file name but NumFilesPerSnapshot = {k}")
        return [p], problems
    if "." in prefix or not re.match(r"^[^.]+_\d{3,}$", prefix):
        problems.append(f"{p}: name is not <SnapshotFileBase>_NNN.<i>.hdf5 with a dot-free base")
    if not p.parent.name.startswith("snapdir_"):
        problems.append(f"{p}: files of a multi-file snapshot must be in snapdir_NNN/")
    files = [p.with_name(f"{prefix}.{i}.hdf5") for i in range(k)]
    for fp in files:
        if not fp.is_file():
            problems.append(f"{fp}: missing piece of a {k}-file snapshot")
    return [fp for fp in files if fp.is_file()], problems


# --- helpers ----------------------------------------------------------------------------

class _Ctx:
    """Problem collector with a location prefix."""

    def __init__(self, where: str, out: list[str]):
        self.where = where
        self.out = out

    def __call__(self, msg: str) -> None:
        self.out.append(f"{self.where}: {msg}")

    def sub(self, where: str) -> "_Ctx":
        return _Ctx(f"{self.where}{where}", self.out)


def _check_attr(obj, name: str, kind: str, shape, bad: _Ctx) -> bool:
    """Type/shape check of one attribute; True if it is usable."""
    if name not in obj.attrs:
        bad(f"missing attribute {name}")
        return False
    info = AttrInfo(obj, name)
    if kind == "string":
        why = info.string_problem()
        if why:
            bad(f"attribute {name} {why}; must be a fixed-length null-terminated ASCII scalar")
            return False
        return True
    if info.is_string:
        bad(f"attribute {name} is a string, expected {kind}")
        return False
    if info.numeric_kind() != kind:
        bad(f"attribute {name} has type {info.numeric_kind()}, expected {kind}")
    if shape == ():
        if not info.is_scalar:
            bad(f"attribute {name} has shape {info.shape}, expected a scalar dataspace")
            return False
    elif tuple(info.shape) != tuple(shape):
        bad(f"attribute {name} has shape {info.shape}, expected {shape}")
        return False
    return True


def _check_value_attr(obj, name: str, bad: _Ctx) -> None:
    """Parameter-style attribute: scalar float64, int32 or fixed string."""
    info = AttrInfo(obj, name)
    if info.is_string:
        why = info.string_problem()
        if why:
            bad(f"attribute {name} {why}")
        return
    if not info.is_scalar:
        bad(f"attribute {name} has shape {info.shape}, expected a scalar dataspace")
    if info.numeric_kind() not in ("float64", "int32"):
        bad(f"attribute {name} has type {info.numeric_kind()}, expected float64, int32 or string")


def _fmt(v) -> str:
    """Attribute value for messages: plain numbers, lists and strings (no numpy reprs)."""
    if isinstance(v, (bytes, np.bytes_)):
        return repr(decode(v))
    arr = np.asarray(v)
    if arr.dtype.kind == "S":
        return repr(decode(arr))
    return repr(arr.tolist())


def _same(a, b) -> bool:
    if isinstance(a, (bytes, np.bytes_)) or isinstance(b, (bytes, np.bytes_)):
        return decode(a) == decode(b)
    return np.array_equal(np.asarray(a), np.asarray(b))


def _close(a: float, b: float, rtol: float) -> bool:
    return math.isclose(a, b, rel_tol=rtol, abs_tol=0.0) or a == b


def _varlen_strings(f: h5py.File, bad: _Ctx) -> None:
    def visit(obj):
        for name in obj.attrs:
            info = AttrInfo(obj, name)
            if info.is_variable_string:
                bad(f"{obj.name} attribute {name!r} is a variable-length string")

    visit(f)
    f.visititems(lambda _n, obj: visit(obj))


# --- per-group checks -------------------------------------------------------------------

def _check_root(f: h5py.File, ic: bool, bad: _Ctx) -> None:
    for name in f.keys():
        if name in ROOT_FORBIDDEN:
            bad(f"forbidden root group /{name}: {ROOT_FORBIDDEN[name]}")
        elif name not in ROOT_REQUIRED and not re.fullmatch(r"PartType[0-5]", name) \
                and not (ic and name in ROOT_IC_OPTIONAL):
            bad(f"unexpected root object /{name}")
        elif not isinstance(f[name], h5py.Group):
            bad(f"/{name} must be a group")
    for name in ROOT_REQUIRED:
        optional = ic and name in ("Parameters", "Units")
        if name not in f and not optional:
            why = " (without it yt picks GIZMO for 1-D Metallicity)" if name == "Config" else ""
            bad(f"missing group /{name}{why}")
    for name in ("Header", "Parameters", "Config", "Units"):
        if name in f and isinstance(f[name], h5py.Group) and len(f[name].keys()):
            bad(f"/{name} must hold attributes only, found {list(f[name].keys())}")


def _check_header(hdr, ic: bool, comoving: bool, bad: _Ctx) -> None:
    for name, why in HEADER_FORBIDDEN.items():
        if name in hdr.attrs:
            bad(f"forbidden attribute {name!r}: {why}")
    ok = {name: _check_attr(hdr, name, kind, shape, bad)
          for name, (kind, shape) in HEADER_ATTRS.items()}
    for name, (kind, shape) in HEADER_OPTIONAL.items():
        if name in hdr.attrs:
            ok[name] = _check_attr(hdr, name, kind, shape, bad)
    a = hdr.attrs
    if ok.get("SnapshotSpecVersion") and decode(a["SnapshotSpecVersion"]) != spec.SPEC_VERSION:
        bad(f"SnapshotSpecVersion is {decode(a['SnapshotSpecVersion'])!r}, "
            f"checker implements {spec.SPEC_VERSION!r}")
    if ok.get("HubbleParam") and not float(a["HubbleParam"]) > 0:
        bad(f"HubbleParam = {_fmt(a['HubbleParam'])} must be > 0 (h of the internal units)")
    if ok.get("BoxSize") and float(a["BoxSize"]) < 0:
        bad(f"BoxSize = {_fmt(a['BoxSize'])} < 0 (0 means non-periodic)")
    if ok.get("NumFilesPerSnapshot") and int(a["NumFilesPerSnapshot"]) < 1:
        bad(f"NumFilesPerSnapshot = {_fmt(a['NumFilesPerSnapshot'])} < 1")
    if ok.get("Flag_Entropy_ICs") and not ic and int(a["Flag_Entropy_ICs"]) != 0:
        bad("Flag_Entropy_ICs must be 0 in snapshots")
    if ok.get("Flag_DoublePrecision") and int(a["Flag_DoublePrecision"]) != 1:
        bad("Flag_DoublePrecision must be 1 (Coordinates are float64)")
    if ok.get("MassTable") and np.any(np.asarray(a["MassTable"]) < 0):
        bad(f"MassTable has negative entries {_fmt(a['MassTable'])}")
    if all(ok.get(k) for k in ("Omega0", "OmegaLambda", "OmegaBaryon")) and not comoving:
        for k in ("Omega0", "OmegaLambda", "OmegaBaryon"):
            if float(a[k]) != 0.0:
                bad(f"{k} = {_fmt(a[k])} in a non-comoving run (must be 0; OmegaLambda != 0 "
                    "switches cosmology on in yt)")
    if ok.get("Redshift") and ok.get("Time") and not ic:
        z, t = float(a["Redshift"]), float(a["Time"])
        if comoving:
            if not t > 0 or not _close(z, 1.0 / t - 1.0, 1e-12):
                bad(f"Redshift = {z!r} but 1/Time - 1 = {1.0 / t - 1.0 if t > 0 else 'undefined'}")
        elif z != 0.0:
            bad(f"Redshift = {z!r} in a non-comoving run (must be 0)")


def _check_parameters(f, ic: bool, comoving: bool, bad: _Ctx) -> None:
    if "Parameters" not in f:
        return
    par = f["Parameters"]
    for name in par.attrs:
        _check_value_attr(par, name, bad)
        if name in PARAMETERS_FORBIDDEN:
            bad(f"must not contain {name} (yt merges /Parameters over /Header)")
        if ":" in name:
            bad(f"key {name!r}: parameter names are flat (no 'Section:key')")
    if not ic or len(par.attrs):
        required = list(PARAMETERS_REQUIRED)
        for t in range(NTYPES):
            key = f"SofteningClassOfPartType{t}"
            if key in par.attrs and not AttrInfo(par, key).is_string:
                cls = int(par.attrs[key])
                required += [f"SofteningComovingClass{cls}", f"SofteningMaxPhysClass{cls}"]
        for key in dict.fromkeys(required):
            if key not in par.attrs:
                bad(f"missing shared parameter {key}")
    for key in PARAMETERS_INT:
        if key in par.attrs and AttrInfo(par, key).numeric_kind() != "int32":
            bad(f"{key} must be int32")
    if "ComovingIntegrationOn" in par.attrs and int(par.attrs["ComovingIntegrationOn"]) not in (0, 1):
        bad(f"ComovingIntegrationOn = {_fmt(par.attrs['ComovingIntegrationOn'])} (must be 0 or 1)")
    if not comoving:
        for k in ("Omega0", "OmegaLambda", "OmegaBaryon"):
            if k in par.attrs and float(par.attrs[k]) != 0.0:
                bad(f"{k} = {_fmt(par.attrs[k])} in a non-comoving run (must be 0)")
    base = par.attrs.get("SnapshotFileBase")
    if base is not None and "." in decode(base):
        bad(f"SnapshotFileBase {decode(base)!r} contains '.'")
    if "Header" in f:
        hdr = f["Header"].attrs
        for key in par.attrs:
            if key in hdr and not _same(par.attrs[key], hdr[key]):
                bad(f"{key} = {_fmt(par.attrs[key])} differs from /Header {key} = {_fmt(hdr[key])}")


def _check_config(f, bad: _Ctx) -> float:
    """Checks /Config; returns GAMMA (5/3 if absent)."""
    gamma = spec.c.GAMMA
    if "Config" not in f:
        return gamma
    cfg = f["Config"]
    for name in cfg.attrs:
        _check_value_attr(cfg, name, bad)
    for name in ("VORONOI", "AMR"):
        if name in cfg.attrs:
            bad(f"forbidden attribute {name}: yt and pynbody then choose the Arepo readers")
    if "NTYPES" in cfg.attrs and float(cfg.attrs["NTYPES"]) != NTYPES:
        bad(f"NTYPES = {_fmt(cfg.attrs['NTYPES'])}, must be {NTYPES}")
    if "SPH_KERNEL" in cfg.attrs:
        kern = decode(cfg.attrs["SPH_KERNEL"])
        if kern not in SPH_KERNELS:
            bad(f"SPH_KERNEL {kern!r} is not one of yt's kernel names {SPH_KERNELS}")
    if "GAMMA" in cfg.attrs:
        try:
            gamma = float(cfg.attrs["GAMMA"])
        except (TypeError, ValueError):
            bad(f"GAMMA {_fmt(cfg.attrs['GAMMA'])} is not a number")
    if "PERIODIC" in cfg.attrs and "Header" in f and "BoxSize" in f["Header"].attrs:
        if float(f["Header"].attrs["BoxSize"]) <= 0:
            bad("PERIODIC build but Header BoxSize = 0")
    return gamma


def _check_units(f, bad: _Ctx) -> Units | None:
    if "Units" not in f:
        return None
    grp = f["Units"]
    for name in grp.attrs:
        if name not in UNITS_ATTRS:
            bad(f"unexpected attribute {name!r} (exactly the 7 OWLS-named attributes allowed)")
    ok = all([_check_attr(grp, n, "float64", (), bad) for n in UNITS_ATTRS])
    if not ok:
        return None
    units = Units.from_attrs(grp.attrs)
    for name, expect in units.units_group().items():
        if not _close(float(grp.attrs[name]), expect, 1e-12):
            bad(f"{name} = {float(grp.attrs[name])!r} inconsistent with U_L, U_M, U_V "
                f"(expected {expect!r})")
    if "Parameters" in f:
        par = f["Parameters"].attrs
        for name in UNITS_ATTRS[:3]:
            if name in par and not _same(par[name], grp.attrs[name]):
                bad(f"{name} = {_fmt(grp.attrs[name])} differs from /Parameters value {_fmt(par[name])}")
    return units


def _units_fallback(f) -> Units | None:
    par = f.get("Parameters")
    if par is not None and all(k in par.attrs for k in UNITS_ATTRS[:3]):
        return Units.from_attrs(par.attrs)
    return None


def _check_dataset_attrs(dset, fspec, units, comoving: bool, bad: _Ctx) -> None:
    """The OWLS + GADGET-4 + Description families (section 8.6) and their consistency."""
    ok = all([_check_attr(dset, n, "string", (), bad) for n in DATASET_STRING_ATTRS]
             + [_check_attr(dset, n, "float64", (), bad) for n in DATASET_FLOAT_ATTRS])
    if not ok:
        return
    a = {n: float(dset.attrs[n]) for n in DATASET_FLOAT_ATTRS}
    desc = decode(dset.attrs["VarDescription"])
    basename = dset.name.split("/")[-1]
    name, powers, _bracket, problems = spec.parse_var_description(desc)
    for p in problems:
        bad(p)
    if name and name != basename:
        bad(f"VarDescription starts with {name!r}, expected the dataset name {basename!r}")
    pyn = spec.pynbody_powers(str(dset.attrs["VarDescription"]))
    if not problems and pyn != powers:
        bad(f"pynbody would read VarDescription {desc!r} as {pyn}, not {powers}")
    if a["CGSConversionFactor"] != a["to_cgs"]:
        bad(f"CGSConversionFactor {_fmt(a['CGSConversionFactor'])} != to_cgs {_fmt(a['to_cgs'])}")
    if a["aexp-scale-exponent"] != a["a_scaling"]:
        bad(f"aexp-scale-exponent {_fmt(a['aexp-scale-exponent'])} != a_scaling {_fmt(a['a_scaling'])}")
    if a["h-scale-exponent"] != a["h_scaling"]:
        bad(f"h-scale-exponent {_fmt(a['h-scale-exponent'])} != h_scaling {_fmt(a['h_scaling'])}")
    if not comoving and (a["aexp-scale-exponent"] != 0.0 or a["a_scaling"] != 0.0):
        bad(f"a-exponent {_fmt(a['aexp-scale-exponent'])} in a non-comoving run (must be 0)")
    for key in ("aexp-scale-exponent", "h-scale-exponent", "length_scaling", "mass_scaling",
                "velocity_scaling"):
        if not spec.precise_power(a[key]):
            bad(f"{key} = {_fmt(a[key])} is not written with full double precision")
    if not problems:
        lmv = [0.0, 0.0, 0.0]
        for tok, p in powers.items():
            for i, d in enumerate(spec.TOKEN_LMV[tok]):
                lmv[i] += p * d
        for key, val in zip(("length_scaling", "mass_scaling", "velocity_scaling"), lmv):
            if abs(a[key] - val) > EXPONENT_ATOL * max(1.0, abs(val)):
                bad(f"{key} = {_fmt(a[key])} but VarDescription implies {val!r}")
        if units is not None:
            implied = 1.0
            for tok, p in powers.items():
                implied *= spec.token_value(tok, units) ** p
            if not _close(implied, a["CGSConversionFactor"], PYNBODY_RTOL):
                bad(f"CGSConversionFactor {_fmt(a['CGSConversionFactor'])} differs from the "
                    f"VarDescription factor {implied!r} by more than 0.1 % (pynbody raises)")
    if fspec is None:
        return
    expect_tokens = {t: p for t, p in fspec.tokens}
    if not problems and (set(expect_tokens) != set(powers) or any(
            abs(powers[t] - p) > EXPONENT_ATOL * max(1.0, abs(p)) for t, p in expect_tokens.items())):
        bad(f"VarDescription tokens {powers} differ from section 8: {expect_tokens} "
            f"(e.g. {fspec.var_description()!r})")
    for key, expect in (("aexp-scale-exponent", fspec.aexp(comoving)),
                        ("h-scale-exponent", fspec.hexp(comoving))):
        if abs(a[key] - expect) > EXPONENT_ATOL * max(1.0, abs(expect)):
            bad(f"{key} = {_fmt(a[key])}, section 8 requires {expect!r}")
    if units is not None:
        expect = fspec.cgs_factor(units)
        exact = all(t.startswith("U_") or t == "[K]" for t in expect_tokens)
        if not _close(a["CGSConversionFactor"], expect, FACTOR_RTOL if exact else PYNBODY_RTOL):
            bad(f"CGSConversionFactor = {_fmt(a['CGSConversionFactor'])}, section 8 gives {expect!r}")


def _required_datasets(t: int, flags: dict, mass_table: float, ic: bool) -> list[str]:
    req = ["Coordinates", "Velocities", "ParticleIDs"]
    if mass_table == 0:
        req.append("Masses")
    if t == 0:
        req.append("InternalEnergy")
        if not ic:
            req += ["Density", "SmoothingLength", "Entropy"]
            if flags.get("Flag_Cooling"):
                req.append("ElectronAbundance")
            if flags.get("Flag_Sfr"):
                req.append("StarFormationRate")
    if t == 4 and not ic:
        req += ["StellarFormationTime", "InitialMass"]
    if t in (0, 4) and flags.get("Flag_Metals") and not ic:
        req += ["Metallicity"] + [f"ElementAbundance/{el}" for el in ELEMENTS]
    return req


def _check_parttype(grp, t: int, n: int, mass_table: float, flags: dict, units, comoving: bool,
                    gamma: float, ic: bool, bad: _Ctx) -> dict[str, np.ndarray]:
    """Checks one PartType group; returns the arrays needed by cross-file checks."""
    catalogue = spec.field_catalogue(t, comoving, gamma)
    datasets: dict[str, h5py.Dataset] = {}

    def collect(name, obj):
        if isinstance(obj, h5py.Dataset):
            datasets[name] = obj
        elif name not in PARTTYPE_GROUPS:
            bad(f"unexpected group {obj.name}")

    grp.visititems(collect)
    for name in _required_datasets(t, flags, mass_table, ic):
        if name not in datasets:
            bad(f"missing dataset {grp.name}/{name}")
    if mass_table > 0 and "Masses" in datasets:
        bad(f"{grp.name}/Masses present although MassTable[{t}] = {mass_table!r} > 0")
    if t == 0 and "ParticleIDGenerationNumber" in datasets:
        bad("forbidden dataset PartType0/ParticleIDGenerationNumber (pynbody GIZMO reader)")
    if t == 1 and "SubGroupNumber" in datasets:
        bad("forbidden dataset PartType1/SubGroupNumber (pynbody EAGLE reader)")
    for name, dset in datasets.items():
        where = bad.sub(f" {dset.name}")
        base = name.split("/")[-1]
        if base.startswith("GFM_"):
            where("GFM_ prefix selects the Arepo readers")
        parent = name.split("/")[0] if "/" in name else None
        if parent == "ElementAbundance" and base not in ELEMENTS:
            where(f"unknown element {base!r} in ElementAbundance (yt raises KeyError); "
                  "use ElementAbundanceExtra")
        fspec = catalogue.get(name)
        if fspec is None and parent == "ElementAbundanceExtra":
            fspec = spec.extra_element_spec(base)
        if dset.ndim == 0 or dset.shape[0] != n:
            where(f"shape {dset.shape}, first axis must be NumPart_ThisFile[{t}] = {n}")
        if fspec is not None:
            if dset.dtype.name not in fspec.dtypes:
                where(f"dtype {dset.dtype.name}, section 8 requires {' or '.join(fspec.dtypes)}")
            want = (n,) if fspec.ncomp == 1 else (n, fspec.ncomp)
            if dset.shape != want:
                where(f"shape {dset.shape}, expected {want}")
        if dset.chunks is None:
            where("not chunked (datasets are chunked along the first axis)")
        elif tuple(dset.chunks[1:]) != tuple(dset.shape[1:]):
            where(f"chunks {dset.chunks} do not span the trailing axes {dset.shape[1:]}")
        if base in LOSSLESS_ONLY and parent is None and dset.scaleoffset is not None:
            where("lossy scale-offset filter on a field that must be stored losslessly")
        _check_dataset_attrs(dset, fspec, units, comoving, where)
    out: dict[str, np.ndarray] = {}
    if "ParticleIDs" in datasets:
        out["ParticleIDs"] = datasets["ParticleIDs"][...]
    _check_metals(grp, datasets, bad)
    return out


def _check_metals(grp, datasets: dict, bad: _Ctx) -> None:
    if "Metallicity" not in datasets:
        return
    zd = datasets["Metallicity"]
    if zd.ndim != 1:
        bad(f"{zd.name} must be 1-D (2-D breaks pynbody's metals and yt's classification)")
        return
    if not all(f"ElementAbundance/{el}" in datasets for el in ("Hydrogen", "Helium")):
        return
    z = zd[...].astype(np.float64)
    h = datasets["ElementAbundance/Hydrogen"][...].astype(np.float64)
    he = datasets["ElementAbundance/Helium"][...].astype(np.float64)
    if not (z.shape == h.shape == he.shape):
        return
    dev = np.abs(z - (1.0 - h - he))
    if dev.size and dev.max() > METALLICITY_TOL:
        i = int(np.argmax(dev))
        bad(f"{zd.name} != 1 - Hydrogen - Helium (particle index {i}: Z = {z[i]!r}, "
            f"1 - H - He = {1.0 - h[i] - he[i]!r}; {int((dev > METALLICITY_TOL).sum())} particles)")
    metals = np.zeros_like(z)
    for name, dset in datasets.items():
        parent, _, base = name.partition("/")
        if parent in PARTTYPE_GROUPS and base not in ("Hydrogen", "Helium") and dset.shape == z.shape:
            vals = dset[...].astype(np.float64)
            if vals.size and (vals.min() < 0 or vals.max() > 1):
                bad(f"{dset.name} outside [0, 1]")
            metals += vals
    excess = metals - z
    if excess.size and excess.max() > METALLICITY_TOL * max(1, len(datasets)):
        i = int(np.argmax(excess))
        bad(f"tracked metal fractions in {grp.name} sum to {metals[i]!r} > Metallicity {z[i]!r} "
            f"(particle index {i})")


# --- one file ---------------------------------------------------------------------------

def _comoving_flag(f) -> bool:
    par = f.get("Parameters")
    if par is not None and "ComovingIntegrationOn" in par.attrs:
        return bool(int(par.attrs["ComovingIntegrationOn"]))
    hdr = f.get("Header")
    return hdr is not None and float(hdr.attrs.get("Omega0", 0.0)) != 0.0


def _check_time_gyr(f, comoving: bool, units, bad: _Ctx) -> None:
    """Non-comoving snapshots carry Time_GYR = Time x UnitTime_in_s / Julian Gyr in /Header
    and (when /Parameters is not empty) in /Parameters: pynbody's time (section 3)."""
    hdr = f["Header"].attrs
    par = f["Parameters"].attrs if "Parameters" in f else {}
    if comoving:
        for where, attrs in (("/Header", hdr), ("/Parameters", par)):
            if "Time_GYR" in attrs:
                bad(f"{where} Time_GYR in a comoving run (pynbody would not compute the age)")
        return
    if "Time" not in hdr or units is None:
        return
    want = float(hdr["Time"]) * units.time_s / (1e9 * spec.c.SECONDS_PER_JULIAN_YEAR)
    places = [("/Header", hdr)] + ([("/Parameters", par)] if len(par) else [])
    for where, attrs in places:
        if "Time_GYR" not in attrs:
            bad(f"{where}: missing Time_GYR (pynbody then reports the age of an empty universe, "
                "1/H0, as the time)")
        elif not _close(float(attrs["Time_GYR"]), want, 1e-12):
            bad(f"{where} Time_GYR = {_fmt(attrs['Time_GYR'])} but Time x UnitTime_in_s = {want!r} Gyr")


def _check_file(path: Path, ic: bool, out: list[str]) -> dict:
    bad = _Ctx(str(path), out)
    info: dict = {"path": path}
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        bad(f"not a readable HDF5 file ({exc})")
        return info
    with f:
        try:
            _check_root(f, ic, bad)
            _varlen_strings(f, bad)
            comoving = _comoving_flag(f)
            if "Header" not in f:
                return info
            hdr = f["Header"]
            _check_header(hdr, ic, comoving, bad.sub(" /Header"))
            _check_parameters(f, ic, comoving, bad.sub(" /Parameters"))
            gamma = _check_config(f, bad.sub(" /Config"))
            units = _check_units(f, bad.sub(" /Units")) or _units_fallback(f)
            if not ic:
                _check_time_gyr(f, comoving, units, bad)
            try:
                npart = np.asarray(hdr.attrs["NumPart_ThisFile"], dtype=np.int64).reshape(-1)
                mtab = np.asarray(hdr.attrs["MassTable"], dtype=np.float64).reshape(-1)
            except KeyError:
                return info
            if npart.size != NTYPES or mtab.size != NTYPES:
                return info
            flags = {k: int(hdr.attrs[k]) for k in HEADER_ATTRS if k.startswith("Flag_")
                     and k in hdr.attrs and not AttrInfo(hdr, k).is_string}
            info["header"] = {k: hdr.attrs[k] for k in hdr.attrs}
            info["parameters"] = {k: f["Parameters"].attrs[k] for k in f["Parameters"].attrs} \
                if "Parameters" in f else {}
            info["units"] = {k: f["Units"].attrs[k] for k in f["Units"].attrs} if "Units" in f else {}
            info["config"] = {k: f["Config"].attrs[k] for k in f["Config"].attrs} if "Config" in f else {}
            info["datasets"] = {}
            info["ids"] = []
            for t in range(NTYPES):
                gname = f"PartType{t}"
                present = gname in f
                if present != (npart[t] > 0):
                    bad(f"/{gname} {'present' if present else 'absent'} but "
                        f"NumPart_ThisFile[{t}] = {npart[t]}")
                if not present or not isinstance(f[gname], h5py.Group):
                    continue
                names: list[str] = []
                f[gname].visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
                info["datasets"][t] = sorted(names)
                arrays = _check_parttype(f[gname], t, int(npart[t]), float(mtab[t]), flags, units,
                                         comoving, gamma, ic, bad)
                if "ParticleIDs" in arrays:
                    info["ids"].append(arrays["ParticleIDs"])
        except Exception as exc:  # a malformed file must produce a report, not a traceback
            bad(f"checker could not finish this file: {type(exc).__name__}: {exc}")
    return info


# --- across files -----------------------------------------------------------------------

def _check_across(infos: list[dict], out: list[str]) -> None:
    infos = [i for i in infos if "header" in i]
    if not infos:
        return
    where = str(infos[0]["path"]) if len(infos) == 1 else f"{infos[0]['path'].parent}/*"
    bad = _Ctx(where, out)
    h0 = infos[0]["header"]
    k = len(infos)
    try:
        total = np.zeros(NTYPES, dtype=np.int64)
        for info in infos:
            total += np.asarray(info["header"]["NumPart_ThisFile"], dtype=np.int64)
        for info in infos:
            h = info["header"]
            stored = (np.asarray(h["NumPart_Total"], dtype=np.int64)
                      + (np.asarray(h["NumPart_Total_HighWord"], dtype=np.int64) << 32))
            if not np.array_equal(stored, total):
                bad(f"{info['path'].name}: NumPart_Total (+HighWord) = {stored.tolist()} but "
                    f"NumPart_ThisFile sums to {total.tolist()} over {k} file(s)")
            if int(h["NumFilesPerSnapshot"]) != k and k > 1:
                bad(f"{info['path'].name}: NumFilesPerSnapshot = {h['NumFilesPerSnapshot']} "
                    f"but {k} files found")
    except (KeyError, ValueError, TypeError) as exc:
        bad(f"cannot compare NumPart_* across files ({exc})")
    if k > 1:
        same_keys = [key for key in h0 if key != "NumPart_ThisFile"]
        for info in infos[1:]:
            for key in same_keys:
                if key in info["header"] and not _same(info["header"][key], h0[key]):
                    bad(f"{info['path'].name}: Header {key} = {_fmt(info['header'][key])} differs "
                        f"from file 0 ({_fmt(h0[key])})")
            for grp in ("parameters", "units", "config"):
                a, b = infos[0][grp], info[grp]
                if set(a) != set(b) or any(not _same(a[x], b[x]) for x in a):
                    bad(f"{info['path'].name}: /{grp.capitalize()} differs from file 0")
        for t in range(NTYPES):
            sets = {tuple(i["datasets"][t]) for i in infos if t in i.get("datasets", {})}
            if len(sets) > 1:
                bad(f"PartType{t} has different dataset sets in different files: "
                    f"{[list(s) for s in sets]}")
    ids = [x for i in infos for x in i.get("ids", [])]
    if ids:
        allids = np.concatenate(ids)
        uniq = np.unique(allids)
        if uniq.size != allids.size:
            bad(f"{allids.size - uniq.size} duplicate ParticleIDs across types/files")


def check_snapshot(path, ic: bool = False) -> list[str]:
    """All conformance problems of the snapshot (or IC with ``ic=True``) containing ``path``.

    ``path`` is a single-file snapshot, any piece of a multi-file snapshot
    (all pieces are checked), or a snapdir directory.
    """
    files, problems = snapshot_files(path, ic)
    infos = [_check_file(fp, ic, problems) for fp in files]
    _check_across(infos, problems)
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mpsph.snapcheck", description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+", help="snapshot files (any piece of a multi-file set)")
    ap.add_argument("--ic", action="store_true", help="check as initial conditions (section 9)")
    ap.add_argument("-q", "--quiet", action="store_true", help="print problems only")
    args = ap.parse_args(argv)
    nbad = 0
    seen: set[Path] = set()
    for name in args.files:
        files, _ = snapshot_files(name, args.ic)
        key = files[0].resolve() if files else Path(name)
        if key in seen:
            continue
        seen.add(key)
        problems = check_snapshot(name, ic=args.ic)
        for p in problems:
            print(p)
        if not args.quiet:
            print(f"{name}: {'OK' if not problems else f'{len(problems)} problem(s)'}",
                  file=sys.stderr)
        nbad += len(problems)
    return 1 if nbad else 0


if __name__ == "__main__":
    sys.exit(main())
