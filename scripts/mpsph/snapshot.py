"""Loading snapshots: plain h5py (``load``), yt (``load_yt``) and pynbody (``load_pynbody``).

Spec 1.1 non-comoving files store h-free values, which plain ``yt.load`` and
``pynbody.load`` read correctly; ``load`` converts them back to the code's
h-scaled units, so that analysis works in code units as before.
``load_yt`` and ``load_pynbody`` add only what section 10 says the readers
cannot take from the file (bounding box and non-periodicity of isolated runs,
kernel name, exact U_M; pynbody's tform and smooth = SmoothingLength / 2).
yt and pynbody are imported lazily.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from .h5attrs import decode
from .spec import NTYPES, code_h_exponent, stores_h_free
from .units import Units

FAMILY_TYPES = {"gas": (0,), "dm": (1, 2, 3), "stars": (4,), "bh": (5,)}


def snapshot_pieces(path) -> list[Path]:
    """All files of the snapshot: a single file, any piece ``<base>.<i>.hdf5``, a prefix
    ``snapdir_NNN/<base>_NNN`` or a snapdir directory."""
    p = Path(path)
    if p.is_dir():
        zeros = sorted(p.glob("*.0.hdf5"))
        if len(zeros) != 1:
            raise FileNotFoundError(f"{p}: expected exactly one <base>_NNN.0.hdf5")
        p = zeros[0]
    elif not p.exists() and p.with_name(p.name + ".0.hdf5").is_file():
        p = p.with_name(p.name + ".0.hdf5")
    m = re.match(r"^(.*)\.(\d+)\.hdf5$", p.name)
    if m is None:
        return [p]
    with h5py.File(p, "r") as f:
        k = int(f["Header"].attrs["NumFilesPerSnapshot"])
    return [p.with_name(f"{m.group(1)}.{i}.hdf5") for i in range(k)]


def _attrs(group) -> dict:
    out = {}
    for k, v in group.attrs.items():
        if isinstance(v, (bytes, np.bytes_)):
            v = decode(v)
        elif isinstance(v, np.ndarray) and v.shape == ():
            v = v.item()
        elif isinstance(v, np.generic):
            v = v.item()
        out[k] = v
    return out


@dataclass
class Snapshot:
    """A snapshot in code units: ``particles[t][name]`` over all files (ElementAbundance
    fields as ``"ElementAbundance/Iron"``), and the four attribute groups as dicts.

    Masses of types with ``MassTable[t] > 0`` are filled in from the table.
    ``field_attrs[t][name]`` holds each dataset's unit attributes, with the
    h-exponent of the returned (code-unit) array. ``header`` and ``parameters``
    are the file's own values (h-free in spec 1.1 non-comoving files); ``time``
    is the code time.
    """

    files: list[Path]
    header: dict
    parameters: dict
    config: dict
    units: Units
    particles: dict[int, dict[str, np.ndarray]] = field(default_factory=dict)
    field_attrs: dict[int, dict[str, dict]] = field(default_factory=dict)

    @property
    def hubble(self) -> float:
        return float(self.header["HubbleParam"])

    @property
    def comoving(self) -> bool:
        return bool(self.parameters.get("ComovingIntegrationOn",
                                        float(self.header.get("Omega0", 0.0)) != 0.0))

    @property
    def h_free(self) -> bool:
        """True if the file stores h-free values (spec >= 1.1, non-comoving)."""
        return stores_h_free(self.header.get("SnapshotSpecVersion"), self.comoving)

    @property
    def time(self) -> float:
        """Code time (non-comoving) or scale factor (comoving)."""
        return code_time(self.header, self.comoving)

    def __getitem__(self, ptype: int) -> dict[str, np.ndarray]:
        return self.particles[ptype]

    @property
    def gas(self) -> dict[str, np.ndarray]:
        return self.particles.get(0, {})

    @property
    def dm(self) -> dict[str, np.ndarray]:
        return self.particles.get(1, {})

    @property
    def stars(self) -> dict[str, np.ndarray]:
        return self.particles.get(4, {})

    def physical(self, ptype: int, name: str) -> np.ndarray:
        """Field in physical cgs: value × CGSConversionFactor × a^aexp × h^hexp (section 6)."""
        attrs = self.field_attrs[ptype][name]
        a = self.time if self.comoving else 1.0
        return (self.particles[ptype][name].astype(np.float64) * attrs["CGSConversionFactor"]
                * a ** attrs["aexp-scale-exponent"] * self.hubble ** attrs["h-scale-exponent"])


def code_time(header: dict, comoving: bool) -> float:
    """Header/Time in code units: Time x h for h-free files (section 6)."""
    t = float(header["Time"])
    if stores_h_free(_text(header.get("SnapshotSpecVersion")), comoving):
        t *= float(header["HubbleParam"])
    return t


def _text(v):
    return decode(v) if isinstance(v, (bytes, np.bytes_)) else v


def _to_code_units(arr: np.ndarray, attrs: dict, h: float) -> tuple[np.ndarray, float]:
    """Stored h-free array -> internal h-scaled array, and its code h-exponent.
    Times (U_T) keep negative "never" markers."""
    hexp = code_h_exponent(attrs.get("length_scaling", 0.0), attrs.get("mass_scaling", 0.0))
    if hexp == 0 or not np.issubdtype(arr.dtype, np.floating):
        return arr, hexp
    scaled = arr * arr.dtype.type(h ** (-hexp))
    if " U_T" in str(attrs.get("VarDescription", "")):
        scaled = np.where(arr < 0, arr, scaled)
    return scaled, hexp


def load(path) -> Snapshot:
    """Read a (possibly multi-file) snapshot with h5py into numpy arrays in code units."""
    files = snapshot_pieces(path)
    chunks: dict[int, dict[str, list]] = {}
    fattrs: dict[int, dict[str, dict]] = {}
    with h5py.File(files[0], "r") as f0:
        header = _attrs(f0["Header"])
        parameters = _attrs(f0["Parameters"]) if "Parameters" in f0 else {}
        config = _attrs(f0["Config"]) if "Config" in f0 else {}
        uattrs = f0["Units"].attrs if "Units" in f0 else f0["Parameters"].attrs
        units = Units.from_attrs(uattrs)
    for fp in files:
        with h5py.File(fp, "r") as f:
            for t in range(NTYPES):
                g = f.get(f"PartType{t}")
                if g is None:
                    continue

                def grab(name, obj, t=t):
                    if isinstance(obj, h5py.Dataset):
                        chunks.setdefault(t, {}).setdefault(name, []).append(obj[...])
                        fattrs.setdefault(t, {}).setdefault(name, _attrs(obj))

                g.visititems(grab)
    particles = {t: {k: np.concatenate(v) for k, v in d.items()} for t, d in chunks.items()}
    snap = Snapshot(files=files, header=header, parameters=parameters, config=config,
                    units=units, particles=particles, field_attrs=fattrs)
    mtab = np.asarray(header["MassTable"], dtype=np.float64)
    if snap.h_free:
        h = snap.hubble
        mtab = mtab * h
        for t, d in particles.items():
            for name in d:
                d[name], hexp = _to_code_units(d[name], fattrs[t][name], h)
                fattrs[t][name] = dict(fattrs[t][name], **{"h-scale-exponent": hexp,
                                                           "h_scaling": hexp})
    for t, d in particles.items():
        if "Masses" not in d and mtab[t] > 0 and "ParticleIDs" in d:
            d["Masses"] = np.full(d["ParticleIDs"].shape[0], mtab[t])
            fattrs[t]["Masses"] = dict(fattrs[t].get("Coordinates", {}), **{
                "CGSConversionFactor": units.mass_g, "aexp-scale-exponent": 0.0,
                "h-scale-exponent": -1.0, "length_scaling": 0.0, "mass_scaling": 1.0})
    return snap


# --- yt -----------------------------------------------------------------------------------

def yt_unit_base(snap: Snapshot) -> dict:
    """unit_base for yt (section 10): the file's /Units as they are.

    Without it yt assumes kpc, 1e10 yt-Msun (1.98841586e43 g, 3e-4 below U_M) and
    km/s; with it the U_M of the file is exact and other unit systems work.
    Spec 1.1 non-comoving files are h-free, so no h is folded in; yt applies
    comoving, /h and sqrt(a) itself when it sees cosmology. Spec-1.0 files
    (h-scaled, non-comoving) get h folded in as before."""
    u = snap.units
    yt_cosmological = float(snap.header.get("OmegaLambda", 0.0)) != 0.0
    if yt_cosmological:
        return {"UnitLength_in_cm": u.length_cm, "UnitMass_in_g": u.mass_g,
                "UnitVelocity_in_cm_per_s": u.velocity_cm_s, "UnitEnergy_in_cgs": u.energy_cgs}
    h = 1.0 if snap.h_free else snap.hubble
    return {"length": (u.length_cm / h, "cm"), "mass": (u.mass_g / h, "g"),
            "velocity": (u.velocity_cm_s, "cm/s"),
            "UnitMass_in_g": u.mass_g, "UnitEnergy_in_cgs": u.energy_cgs}


def yt_bounding_box(snap: Snapshot, margin: float = 0.05) -> list[list[float]] | None:
    """Particle extent plus a margin for isolated runs, in the file's stored length
    unit (what yt's code_length is), None if periodic."""
    if float(snap.header.get("BoxSize", 0.0)) > 0:
        return None
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    hmax = 0.0
    for t, d in snap.particles.items():
        if "Coordinates" in d and len(d["Coordinates"]):
            lo = np.minimum(lo, d["Coordinates"].min(axis=0))
            hi = np.maximum(hi, d["Coordinates"].max(axis=0))
        if t == 0 and "SmoothingLength" in d and len(d["SmoothingLength"]):
            hmax = max(hmax, float(d["SmoothingLength"].max()))
    pad = margin * float(np.max(hi - lo)) + hmax
    to_file = 1.0 / snap.hubble if snap.h_free else 1.0  # code kpc/h -> stored kpc
    return [[float(lo[i] - pad) * to_file, float(hi[i] + pad) * to_file] for i in range(3)]


def load_yt(path, species: bool = False, **kwargs):
    """``yt.load`` with unit_base from /Units, bounding_box if BoxSize = 0 and the kernel of
    /Config SPH_KERNEL. ``species=True`` adds ``("PartType0", "H_fraction")``-style aliases."""
    import yt

    snap = load(path)
    kw = {"unit_base": yt_unit_base(snap)}
    box = yt_bounding_box(snap)
    if box is not None:
        kw["bounding_box"] = box
    kernel = snap.config.get("SPH_KERNEL")
    if kernel:
        kw["kernel_name"] = kernel
    kw.update(kwargs)
    ds = yt.load(str(snap.files[0]), **kw)
    if species:
        _add_yt_species(ds)
    return ds


_SYMBOLS = {"Hydrogen": "H", "Helium": "He", "Carbon": "C", "Nitrogen": "N", "Oxygen": "O",
            "Neon": "Ne", "Magnesium": "Mg", "Silicon": "Si", "Iron": "Fe"}


def _add_yt_species(ds) -> None:
    for ptype in ("PartType0", "PartType4"):
        for element, sym in _SYMBOLS.items():
            if (ptype, element) not in ds.field_list:
                continue

            def _fraction(field, data, ptype=ptype, element=element):
                return data[ptype, element]

            ds.add_field((ptype, f"{sym}_fraction"), function=_fraction, sampling_type="particle",
                         units="", force_override=True)


# --- pynbody --------------------------------------------------------------------------------

def load_pynbody(path, **kwargs):
    """``pynbody.load`` plus the fixes of section 10.

    Non-comoving runs: ``s['tform']`` = StellarFormationTime × UnitTime_in_s (pynbody
    reads it as a scale factor ``aform``); ``properties['time']`` comes from the
    file's Time_GYR (spec 1.1) and is set from Header/Time only for older files.
    Gas ``smooth`` = SmoothingLength / 2, because pynbody's kernels have support
    2 × smooth while our SmoothingLength is the support radius.
    """
    import pynbody

    files = snapshot_pieces(path)
    target = files[0] if len(files) == 1 else files[0].with_name(files[0].name[: -len(".0.hdf5")])
    snap = pynbody.load(str(target), **kwargs)
    with h5py.File(files[0], "r") as f:
        header = _attrs(f["Header"])
        params = _attrs(f["Parameters"]) if "Parameters" in f else {}
        units = Units.from_attrs(f["Units"].attrs if "Units" in f else f["Parameters"].attrs)
    comoving = bool(params.get("ComovingIntegrationOn", float(header.get("Omega0", 0.0)) != 0.0))
    h_free = stores_h_free(header.get("SnapshotSpecVersion"), comoving)
    # stored time x U_t is physical seconds in h-free files; older files store code time
    to_s = units.time_s / (1.0 if h_free else float(header["HubbleParam"]))
    if not comoving:
        if "Time_GYR" not in header:
            seconds = float(header["Time"]) * to_s
            snap.properties["time"] = pynbody.units.Unit(f"{seconds!r} s")
        if len(snap.s) and "aform" in snap.s.loadable_keys():
            sft = np.asarray(snap.s["aform"], dtype=np.float64)
            tform = pynbody.array.SimArray(sft * to_s, "s")
            snap.s["tform"] = tform.in_units("Gyr")
    if len(snap.g) and "smooth" in snap.g.loadable_keys():
        half = snap.g["smooth"] / 2
        snap.g["smooth"] = half
    return snap


__all__ = ["Snapshot", "load", "load_yt", "load_pynbody", "snapshot_pieces", "yt_unit_base",
           "yt_bounding_box", "code_time"]
