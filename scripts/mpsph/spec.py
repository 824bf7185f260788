"""Machine-readable form of docs/snapshot-format.md (version 1.1), section 8.

One table drives both the synthetic writer (mpsph.testing) and the checker
(mpsph.snapcheck), so the numbers live in one place; the tests additionally
pin the key values (Entropy exponents, SFR factor) literally.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

from . import constants as c
from .units import Units

SPEC_VERSION = "1.1"
NTYPES = 6
ELEMENTS = (
    "Hydrogen", "Helium", "Carbon", "Nitrogen", "Oxygen",
    "Neon", "Magnesium", "Silicon", "Iron",
)
SPH_KERNELS = ("cubic", "quartic", "quintic", "wendland2", "wendland4", "wendland6")

# h-exponent of the internal (code) value of time fields (StellarFormationTime,
# LastPromotionTime) and of the code time in non-comoving runs: physics.md
# section 1, t_phys = t_int U_t / h. Spec 1.1 stores every non-comoving value
# h-free (written exponent 0): stored time = t_int / h.
TIME_H_EXPONENT = -1.0


def stores_h_free(version: str | None, comoving: bool) -> bool:
    """True if a file of this SnapshotSpecVersion stores h-free values (section 6):
    spec >= 1.1 and a non-comoving run. Comoving runs keep GADGET's h-scaled values."""
    return (not comoving) and version not in (None, "", "1.0")


def code_h_exponent(length_scaling: float, mass_scaling: float) -> float:
    """h-exponent of the internal value of a quantity with these powers of U_L, U_M
    (GADGET h-scaled units: lengths and masses carry h^-1, velocities none)."""
    return -(float(length_scaling) + float(mass_scaling))

# pynbody's unit tokens and the cgs value each stands for (SOLAR_MASS and
# SEC_PER_YEAR: the spec's 1.989e33 g and Julian year; pynbody's own Msol and yr
# differ by < 0.03 %, inside its 0.1 % tolerance).
TOKENS = ("U_M", "U_L", "U_V", "U_T", "SOLAR_MASS", "SEC_PER_YEAR", "[K]")
# Powers of (U_L, U_M, U_V) that each token stands for, for the GADGET-4 scaling attributes.
TOKEN_LMV = {
    "U_L": (1, 0, 0), "U_M": (0, 1, 0), "U_V": (0, 0, 1), "U_T": (1, 0, -1),
    "SOLAR_MASS": (0, 1, 0), "SEC_PER_YEAR": (1, 0, -1), "[K]": (0, 0, 0),
}
# Powers of (g, cm, s) of each token, for the bracketed cgs text.
TOKEN_CGS = {
    "U_L": (0, 1, 0), "U_M": (1, 0, 0), "U_V": (0, 1, -1), "U_T": (0, 0, 1),
    "SOLAR_MASS": (1, 0, 0), "SEC_PER_YEAR": (0, 0, 1), "[K]": (0, 0, 0),
}
# Substrings pynbody searches for in VarDescription: none may occur outside a token.
PYNBODY_KEYS = TOKENS + ("solar masses / yr", "BH smoothing")


def token_value(token: str, units: Units) -> float:
    return {
        "U_L": units.length_cm,
        "U_M": units.mass_g,
        "U_V": units.velocity_cm_s,
        "U_T": units.time_s,
        "SOLAR_MASS": c.SOLAR_MASS_G,
        "SEC_PER_YEAR": c.SECONDS_PER_JULIAN_YEAR,
        "[K]": 1.0,
    }[token]


@dataclass(frozen=True)
class FieldSpec:
    """One dataset of section 8, resolved for a given run (comoving flag, gamma)."""

    name: str                      # path inside PartTypeN, e.g. "ElementAbundance/Iron"
    dtypes: tuple[str, ...]        # allowed dtypes; the first is what writers use
    ncomp: int                     # 1 -> shape (N,), 3 -> (N, 3)
    tokens: tuple[tuple[str, float], ...]   # VarDescription unit tokens and powers
    a_comoving: float              # a-exponent in comoving runs
    h: float                       # h-exponent of the internal (h-scaled) value
    description: str

    @property
    def lmv(self) -> tuple[float, float, float]:
        l = m = v = 0.0
        for tok, p in self.tokens:
            dl, dm, dv = TOKEN_LMV[tok]
            l, m, v = l + p * dl, m + p * dm, v + p * dv
        return (l, m, v)

    def aexp(self, comoving: bool) -> float:
        return self.a_comoving if comoving else 0.0

    def hexp(self, comoving: bool) -> float:
        """h-exponent written to the file: as in GADGET for comoving runs, 0 for
        non-comoving runs, whose values are stored h-free (section 6)."""
        return self.h if comoving else 0.0

    def cgs_factor(self, units: Units) -> float:
        f = 1.0
        for tok, p in self.tokens:
            f *= token_value(tok, units) ** p
        return f

    def var_description(self) -> str:
        return var_description(self.name.split("/")[-1], self.tokens)


def _u(m=0.0, l=0.0, v=0.0) -> tuple[tuple[str, float], ...]:
    """Tokens from powers of U_M, U_L, U_V (canonical order M, L, V as in the spec examples)."""
    return tuple((t, p) for t, p in (("U_M", m), ("U_L", l), ("U_V", v)) if p != 0)


def field_catalogue(ptype: int, comoving: bool, gamma: float = c.GAMMA) -> dict[str, FieldSpec]:
    """Known datasets of PartType<ptype> (section 8.1-8.5), keyed by path in the group."""
    F = FieldSpec
    time_tokens = () if comoving else (("U_T", 1.0),)
    time_desc = "formation scale factor" if comoving else "formation time in code units"
    fields = [
        F("Coordinates", ("float64",), 3, _u(l=1), 1.0, -1.0, "particle positions (comoving)"),
        F("Velocities", ("float32",), 3, _u(v=1), 0.5, 0.0,
          "GADGET velocities sqrt(a) dx/dt (peculiar = stored * sqrt(a))"),
        F("ParticleIDs", ("uint64",), 1, (), 0.0, 0.0, "unique particle identifiers"),
        F("Masses", ("float32", "float64"), 1, _u(m=1), 0.0, -1.0, "particle masses"),
        F("Potential", ("float32",), 1, _u(v=2), -1.0, 0.0, "gravitational potential"),
        F("Acceleration", ("float32",), 3, _u(l=-1, v=2), -2.0, 1.0, "total acceleration"),
    ]
    chem = [F("Metallicity", ("float32",), 1, (), 0.0, 0.0,
              "total metal mass fraction Z = 1 - X_H - X_He")]
    chem += [F(f"ElementAbundance/{el}", ("float32",), 1, (), 0.0, 0.0, f"mass fraction of {el}")
             for el in ELEMENTS]
    if ptype == 0:
        g = gamma
        fields += [
            F("InternalEnergy", ("float32",), 1, _u(v=2), 0.0, 0.0,
              "specific internal energy u of the particle's own phase (physical)"),
            F("Density", ("float32",), 1, _u(m=1, l=-3), -3.0, 2.0,
              "comoving SPH density used by the hydro (phase-decoupled estimate)"),
            F("SmoothingLength", ("float32",), 1, _u(l=1), 1.0, -1.0,
              "radius of compact support H of the SPH kernel (comoving)"),
            F("Entropy", ("float32",), 1, _u(m=1.0 - g, l=3.0 * g - 3.0, v=2), 0.0, 2.0 * (1.0 - g),
              "entropic function A = P / rho^gamma (physical)"),
            F("ElectronAbundance", ("float32",), 1, (), 0.0, 0.0, "n_e / n_H"),
            F("Temperature", ("float32",), 1, (("[K]", 1.0),), 0.0, 0.0,
              "temperature from the cooling module's mean molecular weight"),
            F("StarFormationRate", ("float32",), 1, (("SOLAR_MASS", 1.0), ("SEC_PER_YEAR", -1.0)),
              0.0, 0.0, "instantaneous star formation rate in Msun/yr"),
            F("NeutralHydrogenAbundance", ("float32",), 1, (), 0.0, 0.0, "n_HI / n_H"),
            F("MaximumTemperature", ("float32",), 1, (("[K]", 1.0),), 0.0, 0.0,
              "maximum temperature reached"),
            F("PhaseFlag", ("uint8",), 1, (), 0.0, 0.0,
              "phase from the decoupling criterion: 0 diffuse/hot, 1 cold/dense"),
            F("HotPhaseReservoirEnergy", ("float64",), 1, _u(m=1, v=2), 0.0, -1.0,
              "SN energy accumulated by a cold particle, not yet released (total energy)"),
            F("PromotionFlag", ("uint8",), 1, (), 0.0, 0.0,
              "1 if promoted cold -> hot since the previous snapshot"),
            F("PromotionCount", ("uint32",), 1, (), 0.0, 0.0, "cumulative number of promotions"),
            F("LastPromotionTime", ("float32",), 1, time_tokens, 0.0, 0.0 if comoving else TIME_H_EXPONENT,
              "time or scale factor of the last promotion, -1 if never"),
            F("FeedbackEnergyReceived", ("float64",), 1, _u(m=1, v=2), 0.0, -1.0,
              "cumulative SN energy received"),
        ] + chem
    if ptype == 4:
        fields += [
            F("StellarFormationTime", ("float32",), 1, time_tokens, 0.0,
              0.0 if comoving else TIME_H_EXPONENT, time_desc),
            F("InitialMass", ("float64",), 1, _u(m=1), 0.0, -1.0, "stellar mass at birth"),
            F("ProgenitorParticleID", ("uint64",), 1, (), 0.0, 0.0,
              "ID of the gas particle the star formed from"),
            F("SNIIFlag", ("uint8",), 1, (), 0.0, 0.0, "1 once SNII energy and metals were released"),
            F("FeedbackEnergyReleased", ("float64",), 1, _u(m=1, v=2), 0.0, -1.0,
              "cumulative SN energy injected by the star"),
            F("BirthDensity", ("float32",), 1, _u(m=1, l=-3), -3.0, 2.0,
              "comoving density of the parent gas at formation"),
        ] + chem
    return {f.name: f for f in fields}


def extra_element_spec(element: str) -> FieldSpec:
    return FieldSpec(f"ElementAbundanceExtra/{element}", ("float32",), 1, (), 0.0, 0.0,
                     f"mass fraction of {element}")


# --- VarDescription ---------------------------------------------------------------------

def format_power(p: float) -> str:
    """Power text of the spec: integers plain, others with full double precision."""
    if float(p).is_integer():
        return str(int(p))
    return repr(float(p))


def cgs_text(tokens) -> str:
    g = cm = s = 0.0
    kelvin = False
    for tok, p in tokens:
        if tok == "[K]":
            kelvin = True
            continue
        dg, dcm, ds = TOKEN_CGS[tok]
        g, cm, s = g + p * dg, cm + p * dcm, s + p * ds
    parts = []
    for sym, p in (("g", g), ("cm", cm), ("s", s)):
        if p != 0:
            parts.append(sym if p == 1 else f"{sym}^{format_power(p)}")
    if kelvin:
        parts.append("K")
    return " ".join(parts) if parts else "dimensionless"


def var_description(basename: str, tokens) -> str:
    """``<DatasetName> <tokens> [<cgs unit text>]`` (section 8.6)."""
    toks = list(tokens)
    if toks == [("[K]", 1.0)]:
        return f"{basename} [K]"
    words = [basename]
    for tok, p in toks:
        words.append(tok if p == 1 else f"{tok}^{format_power(p)}")
    words.append(f"[{cgs_text(toks)}]")
    return " ".join(words)


_POWER_RE = r"-?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
_TOKEN_RE = re.compile(
    r"^(U_M|U_L|U_V|U_T|SOLAR_MASS|SEC_PER_YEAR)(?:\^(" + _POWER_RE + r"))?$"
)


def parse_var_description(text: str) -> tuple[str, dict[str, float], str, list[str]]:
    """Strict parse: (name, {token: power}, bracket text, problems)."""
    problems: list[str] = []
    m = re.match(r"^(\S+)((?: \S+)*?) \[([^\[\]]*)\]$", text)
    if m is None:
        return "", {}, "", [f"VarDescription {text!r} does not match '<Name> <tokens> [<cgs text>]'"]
    name, middle, bracket = m.group(1), m.group(2), m.group(3)
    powers: dict[str, float] = {}
    for key in PYNBODY_KEYS:
        if key in name:
            problems.append(f"VarDescription {text!r}: dataset name contains token-like text {key!r}")
    if bracket == "K":
        powers["[K]"] = 1.0
    else:
        for key in PYNBODY_KEYS:
            if key in f"[{bracket}]":
                problems.append(f"VarDescription {text!r}: bracket contains token-like text {key!r}")
    for word in middle.split():
        tm = _TOKEN_RE.match(word)
        if tm is None:
            problems.append(f"VarDescription {text!r}: {word!r} is not a unit token")
            continue
        tok, ptxt = tm.group(1), tm.group(2)
        if tok in powers:
            problems.append(f"VarDescription {text!r}: token {tok} appears more than once")
        if ptxt is not None and float(ptxt) == 1.0:
            problems.append(f"VarDescription {text!r}: power 1 of {tok} must be written without '^'")
        if ptxt is not None and float(ptxt) == 0.0:
            problems.append(f"VarDescription {text!r}: token {tok} with power 0")
        if ptxt is not None and not precise_power(float(ptxt)):
            problems.append(f"VarDescription {text!r}: power {ptxt} of {tok} is not written "
                            "with full double precision")
        powers[tok] = 1.0 if ptxt is None else float(ptxt)
    if "/" in middle or "/" in name:
        problems.append(f"VarDescription {text!r}: '/' before a token")
    return name, powers, bracket, problems


def pynbody_powers(description: str) -> dict[str, float]:
    """Token powers exactly as pynbody 2.8 ``_get_units_from_description`` infers them.

    ``description`` is ``str()`` of what h5py returns, as in pynbody.
    """
    out: dict[str, float] = {}
    for unitname in PYNBODY_KEYS:
        power = 1.0
        if unitname not in description:
            continue
        sstart = description.find(unitname)
        if sstart > 0 and description[sstart - 1] == "/":
            power *= -1.0
        end = sstart + len(unitname)
        try:
            if len(description) > end and description[end] == "^":
                if description[end + 1] == "-":
                    power *= -1.0 * float(description[end + 2:-1].split()[0])
                else:
                    power *= float(description[end + 1:-1].split()[0])
        except (ValueError, IndexError):
            power = math.nan
        out[unitname] = power
    return out


def precise_power(p: float) -> bool:
    """False if p looks like a truncated simple fraction (e.g. -0.666667 for -2/3)."""
    frac = Fraction(p).limit_denominator(24)
    diff = abs(float(frac) - p)
    return not (0 < diff < 1e-4) or diff <= 4 * math.ulp(p)
