"""Circuit specifications: nominal component values, non-idealities and tolerances.

A :class:`CircuitSpec` is a frozen dataclass; presets ``ideal`` and ``typical`` are
built in and any spec can be read from a TOML file (standard-library ``tomllib``).
Every effect is independently switchable: its "off" value (0 for tolerances, offsets
and knees, ``inf`` for gains, bandwidths, slew rates and rails) gives the ideal
component. Per-instance values are drawn from a seed (uniform within ± the tolerance:
a tolerance is a bound, as on a datasheet, not a standard deviation).

TOML layout (every key optional; unknown keys are errors)::

    name = "my-board"
    [integrator]   lam = 1e-6, lam_tol = 0.01, dc_gain = 1e5, offset = 1e-4, slew_rate = 5.5e7
    [summer]       gain_tol = 1e-3, offset = 1e-4, gbw = 65e6
    [multiplier]   gain_tol = 5e-4, offset = 5e-4
    [limiter]      threshold_tol = 1e-3, knee = 5e-3
    [signals]      rail = 10.0, scale = "auto", headroom = 0.5
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, fields, replace

__all__ = ["CircuitSpec", "PRESETS", "get_spec", "load_spec"]

# TOML section -> {toml key: dataclass field}
_LAYOUT = {
    "integrator": {"lam": "lam", "lam_tol": "lam_tol", "dc_gain": "int_dc_gain",
                   "offset": "int_offset", "slew_rate": "slew_rate"},
    "summer": {"gain_tol": "sum_gain_tol", "offset": "sum_offset", "gbw": "gbw"},
    "multiplier": {"gain_tol": "mul_gain_tol", "offset": "mul_offset"},
    "limiter": {"threshold_tol": "lim_threshold_tol", "knee": "lim_knee"},
    "signals": {"rail": "rail", "scale": "scale", "headroom": "headroom"},
}
_FIELD_KEY = {f: f"{sec}.{key}" for sec, keys in _LAYOUT.items() for key, f in keys.items()}


@dataclass(frozen=True)
class CircuitSpec:
    """Nominal values and tolerances of the PDNN circuit's components.

    Parameters
    ----------
    name : str
    lam : float — integrator time constant λ = RC, s (γ = 1/λ); default 1e-6
    lam_tol : float — relative tolerance of each integrator's λ (R and C), [0, 1)
    int_dc_gain : float — integrator op-amp DC open-loop gain A₀ (leak ``−d/A₀``); inf = ideal
    int_offset : float — integrator input offset voltage bound, V
    slew_rate : float — integrator output slew-rate limit, V/s; inf = ideal
    sum_gain_tol : float — relative error bound of each summer input weight (resistor ratio)
    sum_offset : float — summer op-amp input offset bound, V (appears times the noise gain)
    gbw : float — summer op-amp gain-bandwidth product, Hz; gives a first-order pole
        ``τ = (1 + inputs)/(2π GBW)`` at each summer output; inf = ideal
    mul_gain_tol : float — relative gain error bound of each multiplier
    mul_offset : float — multiplier output offset bound, V
    lim_threshold_tol : float — limiter threshold error bound, V
    lim_knee : float — soft-knee width of the limiters, V; 0 = hard clip
    rail : float — output saturation of every op-amp (±rail), V; inf = ideal
    scale : "auto" or float — signal scaling, V per problem unit; "auto" fits the ideal
        circuit's peak net into ``headroom × rail``
    headroom : float — fraction of the rail that "auto" scaling may use, (0, 1]
    """

    name: str = "custom"
    lam: float = 1e-6
    lam_tol: float = 0.0
    int_dc_gain: float = math.inf
    int_offset: float = 0.0
    slew_rate: float = math.inf
    sum_gain_tol: float = 0.0
    sum_offset: float = 0.0
    gbw: float = math.inf
    mul_gain_tol: float = 0.0
    mul_offset: float = 0.0
    lim_threshold_tol: float = 0.0
    lim_knee: float = 0.0
    rail: float = math.inf
    scale: object = "auto"
    headroom: float = 0.5

    def __post_init__(self):
        def num(f):
            v = getattr(self, f)
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ValueError(f"{_FIELD_KEY.get(f, f)}: must be a number, got {v!r}")
            if math.isnan(v):
                raise ValueError(f"{_FIELD_KEY.get(f, f)}: is NaN")
            object.__setattr__(self, f, float(v))
            return float(v)

        if not isinstance(self.name, str):
            raise ValueError(f"name: must be a string, got {self.name!r}")
        for f in ("lam", "int_dc_gain", "slew_rate", "gbw", "rail"):
            v = num(f)
            if not v > 0:
                raise ValueError(f"{_FIELD_KEY[f]}: must be > 0, got {v:g}")
        if not math.isfinite(self.lam):
            raise ValueError(f"{_FIELD_KEY['lam']}: must be finite")
        for f in ("lam_tol", "sum_gain_tol", "mul_gain_tol"):
            v = num(f)
            if not 0 <= v < 1:
                raise ValueError(f"{_FIELD_KEY[f]}: a relative tolerance must be in [0, 1) "
                                 f"(below 100%), got {v:g}")
        for f in ("int_offset", "sum_offset", "mul_offset", "lim_threshold_tol", "lim_knee"):
            v = num(f)
            if not (0 <= v < math.inf):
                raise ValueError(f"{_FIELD_KEY[f]}: must be finite and ≥ 0, got {v:g}")
        h = num("headroom")
        if not 0 < h <= 1:
            raise ValueError(f"{_FIELD_KEY['headroom']}: must be in (0, 1], got {h:g}")
        if isinstance(self.scale, str):
            if self.scale != "auto":
                raise ValueError(f"{_FIELD_KEY['scale']}: must be \"auto\" or a number > 0, got {self.scale!r}")
        else:
            v = num("scale")
            if not (0 < v < math.inf):
                raise ValueError(f"{_FIELD_KEY['scale']}: must be finite and > 0, got {v:g}")

    # ------------------------------------------------------------------ views
    @property
    def is_ideal(self) -> bool:
        """True when every non-ideality is off (the circuit is exactly eq. (32))."""
        ideal = CircuitSpec()
        return all(getattr(self, f.name) == getattr(ideal, f.name)
                   for f in fields(self) if f.name not in ("name", "lam", "scale", "headroom"))

    @property
    def has_tolerances(self) -> bool:
        """True when sampled (per-instance) values differ between seeds."""
        return any(getattr(self, f) > 0 for f in ("lam_tol", "int_offset", "sum_gain_tol", "sum_offset",
                                                  "mul_gain_tol", "mul_offset", "lim_threshold_tol"))

    def with_(self, **changes) -> "CircuitSpec":
        """A copy with some fields changed (validated)."""
        return replace(self, **changes)

    def scaled_tolerances(self, factor: float) -> "CircuitSpec":
        """A copy with every tolerance and offset multiplied by ``factor`` (Monte Carlo sweeps)."""
        ch = {f: getattr(self, f) * factor for f in ("lam_tol", "int_offset", "sum_gain_tol", "sum_offset",
                                                     "mul_gain_tol", "mul_offset", "lim_threshold_tol")}
        return replace(self, name=f"{self.name}x{factor:g}", **ch)

    def to_dict(self) -> dict:
        return asdict(self)

    def to_toml(self) -> str:
        """The spec as TOML text in the layout :func:`load_spec` reads."""
        def fmt(v):
            if isinstance(v, str):
                return f'"{v}"'
            if math.isinf(v):
                return "inf"
            return repr(float(v))

        out = [f'name = "{self.name}"']
        for sec, keys in _LAYOUT.items():
            out.append(f"\n[{sec}]")
            for key, f in keys.items():
                out.append(f"{key} = {fmt(getattr(self, f))}")
        return "\n".join(out) + "\n"

    @classmethod
    def from_mapping(cls, data: dict, *, source: str = "<mapping>") -> "CircuitSpec":
        """Build from the nested TOML layout; unknown sections/keys raise ``ValueError``."""
        kwargs = {}
        for key, val in data.items():
            if key == "name":
                kwargs["name"] = val
            elif key == "preset":
                continue
            elif key in _LAYOUT:
                if not isinstance(val, dict):
                    raise ValueError(f"{key}: expected a [{key}] table in {source}")
                for sub, v in val.items():
                    if sub not in _LAYOUT[key]:
                        raise ValueError(f"{key}.{sub}: unknown key in {source} "
                                         f"(allowed: {', '.join(_LAYOUT[key])})")
                    kwargs[_LAYOUT[key][sub]] = v
            else:
                raise ValueError(f"{key}: unknown key in {source} (allowed: name, preset, "
                                 f"{', '.join(_LAYOUT)})")
        base = PRESETS.get(data.get("preset", "ideal"))
        if base is None:
            raise ValueError(f"preset: unknown preset {data.get('preset')!r} in {source} "
                             f"(choose from {', '.join(PRESETS)})")
        kwargs.setdefault("name", os.path.splitext(os.path.basename(source))[0] if source[0] != "<" else "custom")
        return replace(base, **kwargs)


PRESETS = {
    "ideal": CircuitSpec(name="ideal"),
    # Representative precision parts (values as bounds, datasheet "max" class):
    #  integrators: R 0.1 % thin film, C 1 % C0G -> λ tolerance 1 %; λ = 1 µs
    #  op-amps (ADA4898-class high-speed precision): Vos 100 µV, A0 = 1e5 (100 dB),
    #    GBW 65 MHz, slew 55 V/µs, linear output swing ±10 V on ±12 V supplies
    #  summer weights: 0.1 % thin-film resistor ratios
    #  multipliers: 14-bit multiplying DACs programming M: gain error 0.05 %, offset 0.5 mV
    #  limiters: op-amp precision clamps, threshold error 1 mV, soft knee 5 mV
    "typical": CircuitSpec(
        name="typical", lam=1e-6, lam_tol=0.01, int_dc_gain=1e5, int_offset=1e-4,
        slew_rate=5.5e7, sum_gain_tol=1e-3, sum_offset=1e-4, gbw=65e6, mul_gain_tol=5e-4,
        mul_offset=5e-4, lim_threshold_tol=1e-3, lim_knee=5e-3, rail=10.0, scale="auto",
        headroom=0.5),
}


def load_spec(path) -> CircuitSpec:
    """Read a :class:`CircuitSpec` from a TOML file (layout in the module docstring).

    A ``preset = "typical"`` key starts from that preset; other keys override it.
    """
    path = os.fspath(path)
    return CircuitSpec.from_mapping(read_toml(path, "circuit file"), source=path)


def read_toml(path, what: str) -> dict:
    """The table of a TOML file; ``ValueError`` naming the file if it is missing or invalid."""
    import tomllib

    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such {what}")
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not valid TOML (not UTF-8 text)") from None


def get_spec(circuit) -> CircuitSpec:
    """A spec from a preset name, a TOML path, a mapping or a :class:`CircuitSpec`."""
    if circuit is None:
        return PRESETS["ideal"]
    if isinstance(circuit, CircuitSpec):
        return circuit
    if isinstance(circuit, dict):
        return CircuitSpec.from_mapping(circuit)
    if isinstance(circuit, (str, os.PathLike)):
        s = os.fspath(circuit)
        if s in PRESETS:
            return PRESETS[s]
        if s.endswith(".toml") or os.path.sep in s:
            return load_spec(s)
        raise ValueError(f"circuit: unknown preset {s!r} (choose from {', '.join(PRESETS)} or give a .toml file)")
    raise TypeError(f"circuit: expected a preset name, TOML path or CircuitSpec, got {type(circuit).__name__}")
