"""Synthetic, fully spec-conforming snapshots for tests (snapshot-format.md 1.1).

This is the reference the C++ writer is compared against: attribute names,
types, scalar dataspaces and exponents follow the spec exactly; the particle
data are random but physically self-consistent (Entropy from Density and
InternalEnergy, Metallicity = 1 - H - He, Temperature from u).

The arrays, ``time`` and the softening parameters are the stored numbers: in
non-comoving files (spec 1.1) these are h-free (physical value = number x
CGSConversionFactor), in comoving files GADGET h-scaled comoving numbers.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from . import constants as c
from . import writer
from .spec import ELEMENTS, NTYPES, TIME_H_EXPONENT, code_h_exponent, field_catalogue
from .units import GADGET_UNITS, Units

# Fractions of Z carried by the nine core elements' metals (C..Fe); they sum
# to 0.9 < 1 so that the tracked metals stay below Z after float32 rounding.
_METAL_WEIGHTS = {"Carbon": 0.18, "Nitrogen": 0.05, "Oxygen": 0.40, "Neon": 0.08,
                  "Magnesium": 0.05, "Silicon": 0.05, "Iron": 0.09}


@dataclass
class SyntheticSnapshot:
    """What was written: file list, the paths the readers take, and the data."""

    files: list[Path]
    yt_path: Path                 # file path for yt (file 0 of a multi-file set)
    pynbody_path: Path            # file, or the snapdir prefix for a multi-file set
    units: Units
    hubble: float
    comoving: bool
    time: float
    box_size: float
    mass_table: list[float]
    particles: dict[int, dict[str, np.ndarray]] = field(default_factory=dict)
    parameters: dict = field(default_factory=dict)
    config: dict = field(default_factory=dict)


def _split_path(path: Path) -> tuple[Path, str, int]:
    m = re.match(r"^([^.]+)_(\d{3,})\.hdf5$", path.name)
    if m is None:
        raise ValueError(f"{path}: expected <base>_NNN.hdf5 with a dot-free base")
    return path.parent, m.group(1), int(m.group(2))


def _abundances(rng, n: int) -> dict[str, np.ndarray]:
    h = rng.uniform(0.70, 0.75, n).astype(np.float32)
    he = rng.uniform(0.235, 0.245, n).astype(np.float32)
    z = (1.0 - h.astype(np.float64) - he.astype(np.float64)).astype(np.float32)
    out = {"ElementAbundance/Hydrogen": h, "ElementAbundance/Helium": he, "Metallicity": z}
    for el, w in _METAL_WEIGHTS.items():
        out[f"ElementAbundance/{el}"] = (w * z.astype(np.float64)).astype(np.float32)
    return out


def _make_particles(rng, *, n_gas, n_dm, n_star, comoving, box, time, units, hubble,
                    model_fields) -> dict[int, dict[str, np.ndarray]]:
    g = c.GAMMA
    next_id = [1]

    def positions(n, radius):
        if comoving:
            return rng.uniform(0.0, box, (n, 3))
        d = rng.normal(size=(n, 3))
        d /= np.linalg.norm(d, axis=1)[:, None]
        return d * radius * rng.uniform(0, 1, n)[:, None] ** (1 / 3)

    def take_ids(n):
        first = next_id[0]
        next_id[0] += n
        return np.arange(first, first + n, dtype=np.uint64)

    parts: dict[int, dict[str, np.ndarray]] = {}
    if n_gas:
        rho = np.exp(rng.normal(np.log(1e-4), 2.0, n_gas))
        u = np.exp(rng.normal(np.log(2e3), 1.5, n_gas))
        gas = {
            "Coordinates": positions(n_gas, 10.0),
            "Velocities": rng.normal(0, 50.0, (n_gas, 3)),
            "ParticleIDs": take_ids(n_gas),
            "Masses": rng.uniform(0.9e-4, 1.1e-4, n_gas),
            "Density": rho,
            "InternalEnergy": u,
            "SmoothingLength": rng.uniform(0.5, 2.0, n_gas),
            "Entropy": (g - 1.0) * u * rho ** (1.0 - g),
            "ElectronAbundance": rng.uniform(0.0, 1.2, n_gas),
            "Temperature": u * units.velocity_cm_s**2 * (g - 1.0) * c.MU_IONISED
            * c.PROTON_MASS_G / c.BOLTZMANN_CGS,
            "StarFormationRate": np.where(rng.uniform(size=n_gas) < 0.3,
                                          rng.uniform(0, 0.01, n_gas), 0.0),
            **_abundances(rng, n_gas),
        }
        if model_fields:
            promoted = rng.uniform(size=n_gas) < 0.2
            gas.update({
                "PhaseFlag": (rng.uniform(size=n_gas) < 0.5).astype(np.uint8),
                "HotPhaseReservoirEnergy": rng.uniform(0, 5.0, n_gas),
                "PromotionFlag": promoted.astype(np.uint8),
                "PromotionCount": rng.integers(0, 4, n_gas).astype(np.uint32),
                "LastPromotionTime": np.where(promoted, rng.uniform(0, time, n_gas), -1.0),
            })
        parts[0] = gas
    if n_dm:
        parts[1] = {
            "Coordinates": positions(n_dm, 50.0),
            "Velocities": rng.normal(0, 100.0, (n_dm, 3)),
            "ParticleIDs": take_ids(n_dm),
        }
    if n_star:
        mass = rng.uniform(4e-5, 6e-5, n_star)
        star = {
            "Coordinates": positions(n_star, 5.0),
            "Velocities": rng.normal(0, 30.0, (n_star, 3)),
            "ParticleIDs": take_ids(n_star),
            "Masses": mass,
            "StellarFormationTime": rng.uniform(0.1 if comoving else 0.0, time, n_star),
            "InitialMass": mass * rng.uniform(1.0, 1.3, n_star),
            **_abundances(rng, n_star),
        }
        if model_fields:
            star.update({
                "ProgenitorParticleID": rng.integers(1, n_gas + 1, n_star).astype(np.uint64),
                "SNIIFlag": np.ones(n_star, dtype=np.uint8),
            })
        parts[4] = star
    # Store exactly what goes to disk (dtype of the catalogue) as the truth.
    for t, fields in parts.items():
        cat = field_catalogue(t, comoving)
        for name in fields:
            fields[name] = np.asarray(fields[name], dtype=cat[name].dtypes[0])
    return parts


def _apply_fields(parts, fields, units) -> None:
    """Replace or add the given arrays and restore the spec's consistency rules
    the replacement may break: Entropy and Temperature follow Density and
    InternalEnergy, and Hydrogen = 1 - Helium - Z with the metals scaled to Z
    when only Metallicity was given (Metallicity = 1 - H - He, section 8.5)."""
    g = c.GAMMA
    for t, given in fields.items():
        d = parts.setdefault(t, {})
        d.update({k: np.asarray(v) for k, v in given.items()})
        if t == 0 and ({"Density", "InternalEnergy"} & given.keys()):
            rho = d["Density"].astype(np.float64)
            u = d["InternalEnergy"].astype(np.float64)
            if "Entropy" not in given:
                d["Entropy"] = (g - 1.0) * u * rho ** (1.0 - g)
            if "Temperature" not in given:
                d["Temperature"] = (u * units.velocity_cm_s**2 * (g - 1.0) * c.MU_IONISED
                                    * c.PROTON_MASS_G / c.BOLTZMANN_CGS)
        if "Metallicity" in given and not any(k.startswith("ElementAbundance/") for k in given):
            z = np.asarray(given["Metallicity"], dtype=np.float32).astype(np.float64)
            if "ElementAbundance/Helium" in d:
                he = d["ElementAbundance/Helium"].astype(np.float64)
                d["ElementAbundance/Hydrogen"] = (1.0 - he - z).astype(np.float32)
                for el, w in _METAL_WEIGHTS.items():
                    d[f"ElementAbundance/{el}"] = (w * z).astype(np.float32)


def write_synthetic_snapshot(path, *, nfiles: int = 1, comoving: bool = False,
                             hubble: float = 0.7, n_gas: int = 200, n_dm: int = 300,
                             n_star: int = 50, seed: int = 1, model_fields: bool = True,
                             dm_mass: float = 1e-3, units: Units = GADGET_UNITS,
                             compression: bool = False, time: float = 0.5,
                             fields: dict[int, dict[str, np.ndarray]] | None = None,
                             parameters: dict | None = None,
                             code_units: bool = False) -> SyntheticSnapshot:
    """Write a synthetic snapshot named like ``path`` = ``<dir>/<base>_NNN.hdf5``.

    ``nfiles > 1`` writes ``<dir>/snapdir_NNN/<base>_NNN.<i>.hdf5`` instead.
    ``comoving=True`` gives a periodic comoving box (a = 0.5, flat LCDM); the
    default is an isolated, non-comoving run (BoxSize 0, Omegas 0, Time 0.5).
    Gas and stars carry individual masses; dark matter uses MassTable[1]
    unless ``fields`` gives it ``Masses``.

    ``fields[t][name]`` replaces or adds arrays (e.g. ``Potential``, or
    hand-chosen masses, velocities and metallicities for tests with exact
    answers); the particle count of a type given there is the length of its
    arrays, overriding ``n_gas``/``n_dm``/``n_star``. The random arrays are
    drawn first, so the same seed gives the same values for what is not
    replaced. ``parameters`` adds or replaces ``/Parameters`` entries.

    ``code_units=True`` (non-comoving only): every array, ``time``, ``dm_mass`` and the
    softenings are internal h-scaled values, converted to the stored h-free numbers
    (x h^hexp of section 8) on writing, as the C++ writer does; ``mpsph.snapshot.load``
    gives them back (to float32 rounding). The returned ``particles``/``time`` are the
    stored numbers either way.
    """
    outdir, base, snapnum = _split_path(Path(path))
    fields = fields or {}
    counts = {t: len(next(iter(d.values()))) for t, d in fields.items() if d}
    n_gas, n_dm, n_star = counts.get(0, n_gas), counts.get(1, n_dm), counts.get(4, n_star)
    rng = np.random.default_rng(seed)
    box = 100.0 if comoving else 0.0
    parts = _make_particles(rng, n_gas=n_gas, n_dm=n_dm, n_star=n_star, comoving=comoving,
                            box=box, time=time, units=units, hubble=hubble,
                            model_fields=model_fields)
    _apply_fields(parts, fields, units)
    for t, d in parts.items():  # store exactly what goes to disk as the truth
        cat = field_catalogue(t, comoving)
        for name in d:
            d[name] = np.asarray(d[name], dtype=cat[name].dtypes[0])
    mass_table = [0.0] * NTYPES
    if n_dm and "Masses" not in parts.get(1, {}):
        mass_table[1] = dm_mass
    soft = {"SofteningComovingClass0": 0.5, "SofteningMaxPhysClass0": 0.5,
            "SofteningComovingClass1": 1.0, "SofteningMaxPhysClass1": 1.0}
    if code_units and not comoving:
        for t, d in parts.items():
            cat = field_catalogue(t, comoving)
            for name in d:
                d[name] = stored_from_code(d[name], cat[name].h, hubble,
                                           keep_negative=bool(cat[name].tokens) and cat[name].tokens[0][0] == "U_T")
        time = time * hubble ** TIME_H_EXPONENT
        mass_table = [m / hubble for m in mass_table]
        soft = {k: v / hubble for k, v in soft.items()}
    cosmo = (0.3, 0.7, 0.045) if comoving else (0.0, 0.0, 0.0)
    time_gyr = None if comoving else time * units.time_s / (1e9 * c.SECONDS_PER_JULIAN_YEAR)
    params = {
        "UnitLength_in_cm": units.length_cm,
        "UnitMass_in_g": units.mass_g,
        "UnitVelocity_in_cm_per_s": units.velocity_cm_s,
        "Omega0": cosmo[0], "OmegaLambda": cosmo[1], "OmegaBaryon": cosmo[2],
        "HubbleParam": hubble,
        "BoxSize": box,
        "ComovingIntegrationOn": int(comoving),
        "TimeBegin": 0.1 if comoving else 0.0,
        "TimeMax": 1.0,
        "NumFilesPerSnapshot": nfiles,
        **soft,
        **{f"SofteningClassOfPartType{t}": (0 if t in (0, 4) else 1) for t in range(NTYPES)},
        "SnapshotFileBase": base,
        "OutputDir": str(outdir),
        "DesNumNgb": 32,
        "MultiphaseAlpha": 50.0,
        "StarFormationEfficiency": 0.1,
        **({} if comoving else {"Time_GYR": time_gyr}),
        **(parameters or {}),
    }
    config = {
        "SPH_KERNEL": "cubic", "GAMMA": c.GAMMA, "DOUBLEPRECISION": 1, "NTYPES": float(NTYPES),
        "COOLING": "SD93", "STARFORMATION": "S06", "FEEDBACK": "S06", "CHEMISTRY": "S06",
        "MULTIPHASE": "S06", "COMPILER": "synthetic (python)",
        "HDF5_VERSION": h5py.version.hdf5_version, "MPI": "none",
    }
    if comoving:
        config["PERIODIC"] = 1
    flags = {k: 1 for k in ("Flag_Sfr", "Flag_Cooling", "Flag_Feedback", "Flag_StellarAge",
                            "Flag_Metals")}
    totals = [len(parts[t]["ParticleIDs"]) if t in parts else 0 for t in range(NTYPES)]
    slices = {t: np.array_split(np.arange(totals[t]), nfiles) for t in parts}
    files = writer.snapshot_file_names(outdir, base, snapnum, nfiles)
    files[0].parent.mkdir(parents=True, exist_ok=True)
    for i, final in enumerate(files):
        this = [len(slices[t][i]) if t in parts else 0 for t in range(NTYPES)]
        tmp = writer.atomic_path(final)
        with h5py.File(tmp, "w") as f:
            writer.write_header(
                f, npart_this=this, npart_total=totals, mass_table=mass_table, time=time,
                redshift=(1.0 / time - 1.0) if comoving else 0.0, box_size=box, nfiles=nfiles,
                omega0=cosmo[0], omega_lambda=cosmo[1], omega_baryon=cosmo[2], hubble=hubble,
                flags=flags, git_commit="synthetic", git_date="1970-01-01", time_gyr=time_gyr)
            writer.write_parameters(f, params)
            writer.write_config(f, config)
            writer.write_units(f, units)
            for t, fields in parts.items():
                if this[t] == 0:
                    continue
                grp = f.create_group(f"PartType{t}")
                cat = field_catalogue(t, comoving)
                for name, arr in fields.items():
                    writer.write_field(grp, cat[name], arr[slices[t][i]], units, comoving,
                                       compression=compression)
        writer.commit_file(tmp, final)
    pyn = files[0] if nfiles == 1 else files[0].parent / f"{base}_{snapnum:03d}"
    return SyntheticSnapshot(files=files, yt_path=files[0], pynbody_path=pyn, units=units,
                             hubble=hubble, comoving=comoving, time=time, box_size=box,
                             mass_table=mass_table, particles=parts, parameters=params,
                             config=config)


def ring(n: int, radius: float, z=0.0, v_rot: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(positions, velocities) of n particles evenly on a circle in a disc plane, rotating
    anticlockwise about +z at v_rot; ``z`` one height or one per particle."""
    a = 2 * np.pi * np.arange(n) / n
    zs = np.broadcast_to(np.asarray(z, float), (n,))
    pos = np.column_stack([radius * np.cos(a), radius * np.sin(a), zs])
    vel = np.column_stack([-v_rot * np.sin(a), v_rot * np.cos(a), np.zeros(n)])
    return pos, vel


def stored_from_code(arr, hexp: float, hubble: float, keep_negative: bool = False) -> np.ndarray:
    """Internal (h-scaled) values -> the h-free numbers a spec-1.1 non-comoving file stores."""
    arr = np.asarray(arr)
    if hexp == 0 or not np.issubdtype(arr.dtype, np.floating):
        return arr
    out = (arr.astype(np.float64) / hubble ** (-hexp)).astype(arr.dtype)  # as the C++ writer
    return np.where(arr < 0, arr, out) if keep_negative else out


def overwrite_with_code_values(path, ptype: int, values: dict[str, np.ndarray]) -> None:
    """Overwrite datasets of ``PartType<ptype>`` with internal (code-unit) values, converted
    to what the file stores (h-free in spec-1.1 non-comoving files, via the dataset's own
    length_scaling + mass_scaling): for tests that poke hand-made code values into a file."""
    with h5py.File(path, "r+") as f:
        hdr = f["Header"].attrs
        h = float(hdr["HubbleParam"])
        comoving = float(hdr.get("OmegaLambda", 0.0)) != 0.0 or float(hdr.get("Omega0", 0.0)) != 0.0
        h_free = not comoving and hdr.get("SnapshotSpecVersion", b"1.0") not in (b"1.0", "1.0")
        g = f[f"PartType{ptype}"]
        for name, arr in values.items():
            d = g[name]
            hexp = code_h_exponent(d.attrs["length_scaling"], d.attrs["mass_scaling"]) if h_free else 0.0
            d[...] = stored_from_code(np.asarray(arr, dtype=d.dtype), hexp, h)


__all__ = ["write_synthetic_snapshot", "SyntheticSnapshot", "ELEMENTS", "stored_from_code",
           "overwrite_with_code_values", "ring"]
