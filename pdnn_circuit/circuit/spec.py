"""Circuit specifications: nominal component values, non-idealities and tolerances.

A :class:`CircuitSpec` is a frozen dataclass; presets ``ideal`` and ``typical`` are
built in and any spec can be read from a TOML file (standard-library ``tomllib``).
Every effect is independently switchable: its "off" value (0 for tolerances, offsets
and knees, ``inf`` for gains, bandwidths, slew rates and rails) gives the ideal
component. Per-instance values are drawn from a seed (uniform within ± the tolerance:
a tolerance is a bound, as on a datasheet, not a standard deviation).

TOML layout (every key optional; unknown keys are errors)::

    name = "my-board"
    [integrator]   lam = 1e-6, lam_tol = 0.01, dc_gain = 1e5, offset = 1e-4, slew_rate = 5.5e7, gbw = 65e6
    [summer]       gain_tol = 1e-3, offset = 1e-4, gbw = 65e6
    [multiplier]   kind = "mdac", gain_tol = 5e-4, offset = 5e-4, range = 1.0, bits = 14,
                   input_range = inf, bandwidth = 1e7, slew_rate = inf
    [limiter]      threshold_tol = 1e-3, knee = 5e-3, recovery = 0.0
    [signals]      rail = 10.0, scale = "auto", headroom = 0.5
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, fields, replace

__all__ = ["CircuitSpec", "PRESETS", "get_spec", "load_spec", "MULTIPLIER_KINDS", "ANALOG_SCALE_V", "MAX_BITS",
           "TOLERANCE_FIELDS"]

# TOML section -> {toml key: dataclass field}
_LAYOUT = {
    "integrator": {"lam": "lam", "lam_tol": "lam_tol", "dc_gain": "int_dc_gain",
                   "offset": "int_offset", "slew_rate": "slew_rate", "gbw": "int_gbw"},
    "summer": {"gain_tol": "sum_gain_tol", "offset": "sum_offset", "gbw": "gbw"},
    "multiplier": {"kind": "mul_kind", "gain_tol": "mul_gain_tol", "offset": "mul_offset",
                   "range": "mul_range", "bits": "mul_bits", "input_range": "mul_input_range",
                   "bandwidth": "mul_bandwidth", "slew_rate": "mul_slew_rate"},
    "limiter": {"threshold_tol": "lim_threshold_tol", "knee": "lim_knee", "recovery": "lim_recovery"},
    "signals": {"rail": "rail", "scale": "scale", "headroom": "headroom"},
}
_FIELD_KEY = {f: f"{sec}.{key}" for sec, keys in _LAYOUT.items() for key, f in keys.items()}

_UNITS = {"lam": "s", "int_offset": "V", "slew_rate": "V/s", "int_gbw": "Hz", "sum_offset": "V", "gbw": "Hz",
          "mul_offset": "V", "mul_input_range": "V", "mul_bandwidth": "Hz", "mul_slew_rate": "V/s",
          "lim_threshold_tol": "V", "lim_knee": "V", "lim_recovery": "s", "rail": "V", "scale": "V/unit",
          "mul_bits": "bits"}
_PART = {"integrator": "integrators", "summer": "summers", "multiplier": "multipliers", "limiter": "limiters",
         "signals": "signals"}

MULTIPLIER_KINDS = ("mdac", "analog")
"""``multiplier.kind``: a multiplying DAC (the weight is a digital code, the signal its
reference input) or a four-quadrant analog multiplier (the weight is a voltage ``Y``)."""
ANALOG_SCALE_V = 10.0
"""An analog multiplier's output scaling, V: ``W = X·Y / 10 V`` (AD633 class), so a weight
``w`` is programmed as the voltage ``Y = 10 V · w``."""
MAX_BITS = 52
"""Largest ``multiplier.bits`` accepted (a double's mantissa)."""
TOLERANCE_FIELDS = ("lam_tol", "int_offset", "sum_gain_tol", "sum_offset", "mul_gain_tol", "mul_offset",
                    "lim_threshold_tol")
"""The spec fields drawn per board (uniform within ± the bound): what differs between seeds."""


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
    int_gbw : float — integrator op-amp gain-bandwidth product, Hz: a first-order pole
        ``τ = 1/(2π GBW)`` in series with each integrator (its feedback factor tends to 1
        above the integrator's corner); inf = ideal
    sum_gain_tol : float — relative error bound of each summer input weight (resistor ratio)
    sum_offset : float — summer op-amp input offset bound, V (appears times the noise gain)
    gbw : float — summer op-amp gain-bandwidth product, Hz; gives a first-order pole
        ``τ = (1 + inputs)/(2π GBW)`` at each summer output; inf = ideal
    mul_kind : "mdac" or "analog" — the multiplier part (:data:`MULTIPLIER_KINDS`); an
        analog multiplier realises ``w·X`` as ``X·Y/10 V`` with ``Y = 10 V·w``, so its
        ``range`` is at most ``input_range / 10 V``
    mul_gain_tol : float — relative gain error bound of each multiplier
    mul_offset : float — multiplier output offset bound, V
    mul_range : float — largest |w| a multiplier realises (1 for a multiplying DAC, which
        only attenuates); a programmed weight beyond it is an error; inf = unbounded
    mul_bits : float — resolution of the programmed weights, bits including the sign:
        a weight is realised as ``q·rint(w/q)``, ``q = range / 2^(bits−1)``; inf = exact
        (finite bits need a finite range)
    mul_input_range : float — largest |x| at the signal input, V; beyond it the input
        clips; inf = unbounded
    mul_bandwidth : float — multiplier bandwidth, Hz: a first-order pole
        ``τ = 1/(2π f)`` at each multiplier output; inf = ideal
    mul_slew_rate : float — multiplier output slew-rate limit, V/s (acts on the output
        pole, so it needs a finite bandwidth); inf = ideal
    lim_threshold_tol : float — limiter threshold error bound, V
    lim_knee : float — soft-knee width of the limiters, V; 0 = hard clip
    lim_recovery : float — limiter overdrive recovery time, s: the overdrive (input beyond
        a threshold) is stored with this time constant and holds the output at the
        threshold until it has decayed (``τ q̇ = ov(s) − q``, output ``clip(s + q)``);
        0 = instant recovery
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
    int_gbw: float = math.inf
    sum_gain_tol: float = 0.0
    sum_offset: float = 0.0
    gbw: float = math.inf
    mul_kind: str = "mdac"
    mul_gain_tol: float = 0.0
    mul_offset: float = 0.0
    mul_range: float = math.inf
    mul_bits: float = math.inf
    mul_input_range: float = math.inf
    mul_bandwidth: float = math.inf
    mul_slew_rate: float = math.inf
    lim_threshold_tol: float = 0.0
    lim_knee: float = 0.0
    lim_recovery: float = 0.0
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
        for f in ("lam", "int_dc_gain", "slew_rate", "int_gbw", "gbw", "rail", "mul_range", "mul_bits",
                  "mul_input_range", "mul_bandwidth", "mul_slew_rate"):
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
        for f in ("int_offset", "sum_offset", "mul_offset", "lim_threshold_tol", "lim_knee", "lim_recovery"):
            v = num(f)
            if not (0 <= v < math.inf):
                raise ValueError(f"{_FIELD_KEY[f]}: must be finite and ≥ 0, got {v:g}")
        if self.mul_kind not in MULTIPLIER_KINDS:
            raise ValueError(f"{_FIELD_KEY['mul_kind']}: must be one of {', '.join(MULTIPLIER_KINDS)}, "
                             f"got {self.mul_kind!r}")
        bits = self.mul_bits
        if math.isfinite(bits):
            if bits != int(bits) or not 2 <= bits <= MAX_BITS:
                raise ValueError(f"{_FIELD_KEY['mul_bits']}: must be a whole number of bits in [2, {MAX_BITS}] "
                                 f"or inf (exact weights), got {bits:g}")
            if not math.isfinite(self.mul_range):
                raise ValueError(f"{_FIELD_KEY['mul_bits']}: quantised weights need a finite "
                                 f"{_FIELD_KEY['mul_range']} (the full scale the {bits:g} bits divide)")
        if self.mul_kind == "analog" and math.isfinite(self.mul_input_range):
            top = self.mul_input_range / ANALOG_SCALE_V
            if self.mul_range > top * (1 + 1e-12):
                raise ValueError(f"{_FIELD_KEY['mul_range']}: an analog multiplier with "
                                 f"{_FIELD_KEY['mul_input_range']} = {self.mul_input_range:g} V realises "
                                 f"|w| ≤ {top:g} (Y = {ANALOG_SCALE_V:g} V·w), got {self.mul_range:g}")
        if math.isfinite(self.mul_slew_rate) and not math.isfinite(self.mul_bandwidth):
            raise ValueError(f"{_FIELD_KEY['mul_slew_rate']}: a slew-rate limit acts on the multiplier's output "
                             f"pole; give a finite {_FIELD_KEY['mul_bandwidth']} too")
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
                   for f in fields(self) if f.name not in ("name", "lam", "scale", "headroom", "mul_kind"))

    @property
    def has_tolerances(self) -> bool:
        """True when sampled (per-instance) values differ between seeds."""
        return any(getattr(self, f) > 0 for f in TOLERANCE_FIELDS)

    @property
    def has_lags(self) -> bool:
        """True when some component has dynamics besides the integrators: summer, multiplier
        or integrator op-amp poles, or limiter overdrive recovery (then the circuit's state
        holds those nets too)."""
        return (math.isfinite(self.gbw) or math.isfinite(self.int_gbw) or math.isfinite(self.mul_bandwidth)
                or self.lim_recovery > 0)

    def with_(self, **changes) -> "CircuitSpec":
        """A copy with some fields changed (validated)."""
        return replace(self, **changes)

    def scaled_tolerances(self, factor: float) -> "CircuitSpec":
        """A copy with every tolerance and offset multiplied by ``factor`` (Monte Carlo sweeps)."""
        ch = {f: getattr(self, f) * factor for f in TOLERANCE_FIELDS}
        return replace(self, name=f"{self.name}x{factor:g}", **ch)

    def to_dict(self) -> dict:
        return asdict(self)

    def parts(self) -> list:
        """The spec as a parts list: one row per value, ``{"part", "key", "value", "unit",
        "ideal"}`` — ``key`` the TOML key (``multiplier.bandwidth``), ``ideal`` whether the
        value is the ideal component's (the effect is off; None for values that are not an
        effect: λ, the kind, the scaling)."""
        off = CircuitSpec()
        rows = []
        for sec, keys in _LAYOUT.items():
            for key, f in keys.items():
                v = getattr(self, f)
                rows.append({"part": _PART[sec], "key": f"{sec}.{key}", "value": v, "unit": _UNITS.get(f, ""),
                             "ideal": None if f in ("lam", "scale", "headroom", "mul_kind") else v == getattr(off, f)})
        return rows

    def parts_text(self) -> str:
        """:meth:`parts` as an aligned text table (``off`` marks an effect switched off)."""
        def fmt(v):
            if isinstance(v, str):
                return v
            if math.isinf(v):
                return "inf"
            return f"{v:g}"

        out = [f"circuit      {self.name}: parts and values (off = ideal, the effect is not modelled)"]
        for r in self.parts():
            mark = "  off" if r["ideal"] else ""
            out.append(f"  {r['part']:12s} {r['key']:26s} {fmt(r['value']):>12s} {r['unit']:7s}{mark}")
        return "\n".join(out)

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
    # High-speed precision parts; every value a datasheet bound ("max" class). The parts and
    # their sources are tabulated in docs/circuit-model.md ("Presets and the parts they stand for").
    #  integrators: R 0.1 % thin film, C 1 % C0G -> λ tolerance 1 %; λ = 1 µs
    #  op-amps (ADA4898 class): Vos 100 µV, A0 = 1e5 (100 dB), GBW 65 MHz, slew 55 V/µs,
    #    linear output swing ±10 V on ±12 V supplies
    #  summer weights: 0.1 % thin-film resistor ratios
    #  multipliers: 14-bit multiplying DACs (AD5453 class): |w| ≤ 1, gain error 0.05 %, offset
    #    0.5 mV (with their output op-amp), multiplying bandwidth 10 MHz
    #  limiters: op-amp precision clamps, threshold error 1 mV, soft knee 5 mV
    "typical": CircuitSpec(
        name="typical", lam=1e-6, lam_tol=0.01, int_dc_gain=1e5, int_offset=1e-4,
        slew_rate=5.5e7, int_gbw=65e6, sum_gain_tol=1e-3, sum_offset=1e-4, gbw=65e6, mul_kind="mdac",
        mul_gain_tol=5e-4, mul_offset=5e-4, mul_range=1.0, mul_bits=14, mul_bandwidth=1e7,
        lim_threshold_tol=1e-3, lim_knee=5e-3, rail=10.0, scale="auto", headroom=0.5),
    # Four-quadrant analog multipliers and precision op-amps (sources in docs/circuit-model.md):
    #  multipliers (AD633 class): W = X·Y/10 V, X and Y within ±10 V (so |w| ≤ 1), total
    #    gain error 2 % max, output offset 50 mV max, small-signal bandwidth 1 MHz, slew 20 V/µs;
    #    weight voltages Y = 10 V·w from 12-bit DACs
    #  op-amps (OP27 class): Vos 100 µV max, A0 = 1e6 (120 dB min), GBW 8 MHz, slew 2.8 V/µs,
    #    ±10 V linear swing on ±15 V supplies
    #  integrators: R 0.1 %, C 1 % -> λ tolerance 1 %; λ = 10 µs (the paper's 1 µs is unstable with
    #    1 MHz multipliers: `pdnn-circuit design` chooses λ)
    #  summer weights 0.1 %; limiters: op-amp clamps, threshold error 1 mV, knee 5 mV, output
    #    overload recovery 1 µs
    "analog-multiplier": CircuitSpec(
        name="analog-multiplier", lam=1e-5, lam_tol=0.01, int_dc_gain=1e6, int_offset=1e-4,
        slew_rate=2.8e6, int_gbw=8e6, sum_gain_tol=1e-3, sum_offset=1e-4, gbw=8e6, mul_kind="analog",
        mul_gain_tol=0.02, mul_offset=0.05, mul_range=1.0, mul_bits=12, mul_input_range=10.0,
        mul_bandwidth=1e6, mul_slew_rate=2e7, lim_threshold_tol=1e-3, lim_knee=5e-3, lim_recovery=1e-6,
        rail=10.0, scale="auto", headroom=0.5),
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
