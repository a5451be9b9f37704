"""Scenario files: one TOML per closed-loop experiment (read with ``tomllib``).

Layout (unknown keys are errors naming the key)::

    name = "paper_circle"                 # a plain file name: results go to results/<name>/
    duration = 40.0                       # s
    [trajectory]
    kind = "circle"                       # circle | lane_change | figure_eight | csv
    radius = 2.0                          # the kind's own parameters (see trajectory.py)
    # file = "path.csv"                   # for kind = "csv", relative to the scenario file
    # hold_last = true                    # csv: hold the last point after the data
    [initial_pose]
    x = 2.3                               # m
    y = -0.2                              # m
    theta = 1.5                           # rad
    [mpc]                                 # MPCConfig fields: N, Nu, q, r, tau, u_min ...
    N = 3
    Nu = 2
    # prediction = "paper"                # "condensed" (default) or the paper's printed G
    [solver]
    backend = "fmu"                       # fmu | emulator | slsqp | osqp
    tol = 1e-6                            # circuit settling tolerance
    programming = "scaled"                # scaled | raw: how the circuit is programmed
    engine = "auto"                       # auto | compiled | numpy: what runs an emulator board
    [circuit]
    preset = "ideal"                      # or "typical"; further CircuitSpec tables may
    seed = 0                              # override it, as in a circuit TOML file

For ``kind = "csv"`` the duration defaults to the end of the CSV's data; a longer
duration is an error unless ``hold_last = true`` (the reference then stands still at
the last point). The run starts at t = 0, so the data must start at t ≤ 0. The work
limits of :mod:`pdnn_circuit.core.limits` bound ``duration / mpc.tau`` (``MAX_COSIM_SAMPLES``)
and the MPC QP's size ``6 N + 6 Nu`` (``MAX_K``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace

from pdnn_circuit.core import limits
from pdnn_circuit.loop.backends import BACKENDS
from pdnn_circuit.loop.mpc import MPCConfig
from pdnn_circuit.circuit.spec import CircuitSpec, get_spec
from pdnn_circuit.loop.trajectory import TRAJECTORIES, CsvTrajectory, make_trajectory

__all__ = ["Scenario", "load_scenario", "default_scenario_path", "SCENARIO_DIR"]

SCENARIO_DIR = os.path.join(os.path.dirname(__file__), "scenarios")

_TOP = {"name", "duration", "trajectory", "initial_pose", "mpc", "solver", "circuit", "description"}
_MPC_KEYS = set(MPCConfig.__dataclass_fields__)


@dataclass(frozen=True)
class Scenario:
    """A closed-loop experiment.

    Attributes
    ----------
    name : str
    duration : float — s
    trajectory : str — kind
    trajectory_params : dict — the kind's parameters (or ``file`` for csv)
    pose0 : tuple — (x, y, θ)
    mpc : MPCConfig
    solver : str — backend
    tol : float — circuit settling tolerance
    programming : str — ``"scaled"`` or ``"raw"`` (:func:`pdnn_circuit.circuit.board.lower`)
    engine : str — what runs the ``emulator`` backend's board: ``"auto"``, ``"compiled"``
        or ``"numpy"`` (:func:`pdnn_circuit.native.engine.resolve_engine`)
    circuit : CircuitSpec
    seed : int
    description : str
    """

    name: str = "scenario"
    duration: float = 40.0
    trajectory: str = "circle"
    trajectory_params: dict = field(default_factory=dict)
    pose0: tuple = (2.3, -0.2, 1.5)
    mpc: MPCConfig = MPCConfig()
    solver: str = "fmu"
    tol: float = 1e-6
    circuit: CircuitSpec = CircuitSpec(name="ideal")
    seed: int = 0
    description: str = ""
    programming: str = "scaled"
    engine: str = "auto"

    def __post_init__(self):
        check_name(self.name, "name")

    def make_trajectory(self):
        if self.trajectory == "csv":
            if "file" not in self.trajectory_params:
                raise ValueError("trajectory.file: a csv trajectory needs a file")
            return CsvTrajectory.from_file(self.trajectory_params["file"],
                                           hold_last=bool(self.trajectory_params.get("hold_last", False)))
        return make_trajectory(self.trajectory, **self.trajectory_params)

    def with_(self, **changes) -> "Scenario":
        return replace(self, **changes)

    def to_dict(self) -> dict:
        return {"name": self.name, "duration": self.duration, "trajectory": self.trajectory,
                "trajectory_params": dict(self.trajectory_params), "pose0": list(self.pose0),
                "mpc": self.mpc.to_dict(), "solver": self.solver, "tol": self.tol,
                "circuit": self.circuit.name, "seed": self.seed, "programming": self.programming,
                "engine": self.engine}


def check_name(name, key: str = "name") -> str:
    """A scenario name is a plain file name (it names the results folder ``results/<name>/``).

    Raises
    ------
    ValueError — naming ``key``: not a string, empty, ``.`` or ``..``, or containing a
    path separator (``/`` or ``\\``), NUL or another control character
    """
    if not isinstance(name, str):
        raise ValueError(f"{key}: must be a string, got {name!r}")
    bad = [c for c in name if c in "/\\" or ord(c) < 32 or ord(c) == 127]
    if not name or name in (".", "..") or bad:
        raise ValueError(f"{key}: must be a plain file name (no path separators, not '.' or '..', "
                         f"no control characters), got {name!r}")
    return name


def _number(key, v, *, positive=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{key}: must be a number, got {v!r}")
    v = float(v)
    if v != v or v in (float("inf"), float("-inf")):
        raise ValueError(f"{key}: must be finite, got {v!r}")
    if positive and v <= 0:
        raise ValueError(f"{key}: must be > 0, got {v!r}")
    return v


def _mpc_value(key, v):
    """A TOML value of an [mpc] key: a number or a list of numbers (no strings, no booleans)."""
    items = v if isinstance(v, list) else [v]
    for x in items:
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise ValueError(f"mpc.{key}: must be a number or a list of numbers, got {v!r}")
    return v


def scenario_from_mapping(data: dict, *, source: str = "<mapping>", base_dir: str = ".") -> Scenario:
    """Build a :class:`Scenario` from the TOML layout, validating every key."""
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown key in {source} (allowed: {', '.join(sorted(_TOP))})")
    kw = {}
    if "name" in data:
        kw["name"] = check_name(data["name"], f"name (in {source})")
    else:
        kw["name"] = os.path.splitext(os.path.basename(source))[0] if source[0] != "<" else "scenario"
    if "description" in data:
        kw["description"] = str(data["description"])
    if "duration" in data:
        kw["duration"] = _number("duration", data["duration"], positive=True)
    tr = data.get("trajectory", {})
    if not isinstance(tr, dict):
        raise ValueError(f"trajectory: expected a [trajectory] table in {source}")
    if tr:
        kind = tr.get("kind", "circle")
        if kind not in TRAJECTORIES and kind != "csv":
            raise ValueError(f"trajectory.kind: unknown trajectory {kind!r} "
                             f"(choose from {', '.join(list(TRAJECTORIES) + ['csv'])})")
        params = {k: v for k, v in tr.items() if k != "kind"}
        if kind == "csv":
            extra = sorted(set(params) - {"file", "hold_last"})
            if extra:
                raise ValueError(f"trajectory.{extra[0]}: unknown key for a csv trajectory "
                                 f"(allowed: file, hold_last)")
            if "hold_last" in params and not isinstance(params["hold_last"], bool):
                raise ValueError(f"trajectory.hold_last: must be true or false, got {params['hold_last']!r}")
            if "file" in params:
                if not isinstance(params["file"], str):
                    raise ValueError(f"trajectory.file: must be a path string, got {params['file']!r}")
                params["file"] = os.path.join(base_dir, params["file"])
        else:
            allowed = set(TRAJECTORIES[kind].__dataclass_fields__)
            for k, v in params.items():
                if k not in allowed:
                    raise ValueError(f"trajectory.{k}: unknown parameter for {kind} "
                                     f"(allowed: {', '.join(sorted(allowed))})")
                params[k] = _number(f"trajectory.{k}", v)
        kw["trajectory"], kw["trajectory_params"] = kind, params
    pose = data.get("initial_pose", {})
    if not isinstance(pose, dict):
        raise ValueError(f"initial_pose: expected an [initial_pose] table in {source}")
    extra = sorted(set(pose) - {"x", "y", "theta"})
    if extra:
        raise ValueError(f"initial_pose.{extra[0]}: unknown key (allowed: x, y, theta)")
    if pose:
        d = Scenario().pose0
        kw["pose0"] = tuple(_number(f"initial_pose.{k}", pose.get(k, d[i])) for i, k in enumerate(("x", "y", "theta")))
    mpc = data.get("mpc", {})
    if not isinstance(mpc, dict):
        raise ValueError(f"mpc: expected an [mpc] table in {source}")
    extra = sorted(set(mpc) - _MPC_KEYS)
    if extra:
        raise ValueError(f"mpc.{extra[0]}: unknown key (allowed: {', '.join(sorted(_MPC_KEYS))})")
    for k, v in mpc.items():
        if k == "prediction":  # the one string key; MPCConfig names the allowed values
            if not isinstance(v, str):
                raise ValueError(f"mpc.prediction: must be a string (condensed or paper), got {v!r}")
            continue
        _mpc_value(k, v)
    try:
        kw["mpc"] = MPCConfig(**mpc)
    except ValueError as exc:
        raise ValueError(f"mpc.{exc}") from None
    except TypeError as exc:
        raise ValueError(f"mpc: {exc}") from None
    limits.check("MAX_K", limits.mpc_k(kw["mpc"].N, kw["mpc"].Nu),
                 f"mpc.N = {kw['mpc'].N}, mpc.Nu = {kw['mpc'].Nu} in {source}: the MPC QP has "
                 f"k = {limits.mpc_k(kw['mpc'].N, kw['mpc'].Nu)} neurons, which")
    sol = data.get("solver", {})
    if not isinstance(sol, dict):
        raise ValueError(f"solver: expected a [solver] table in {source}")
    extra = sorted(set(sol) - {"backend", "tol", "programming", "engine"})
    if extra:
        raise ValueError(f"solver.{extra[0]}: unknown key (allowed: backend, tol, programming, engine)")
    if "engine" in sol:
        from pdnn_circuit.native.engine import ENGINE_ALIASES, ENGINES

        if sol["engine"] not in ENGINES + tuple(ENGINE_ALIASES):
            raise ValueError(f"solver.engine: expected one of {', '.join(ENGINES)}, got {sol['engine']!r}")
        kw["engine"] = sol["engine"]
    if "programming" in sol:
        from pdnn_circuit.circuit.board import PROGRAMMINGS

        if sol["programming"] not in PROGRAMMINGS:
            raise ValueError(f"solver.programming: expected one of {', '.join(PROGRAMMINGS)}, "
                             f"got {sol['programming']!r}")
        kw["programming"] = sol["programming"]
    if "backend" in sol:
        if sol["backend"] not in BACKENDS:
            raise ValueError(f"solver.backend: unknown backend {sol['backend']!r} (choose from {', '.join(BACKENDS)})")
        kw["solver"] = sol["backend"]
    if "tol" in sol:
        kw["tol"] = _number("solver.tol", sol["tol"], positive=True)
    circ = data.get("circuit", {})
    if isinstance(circ, str):
        kw["circuit"] = get_spec(circ if circ in ("ideal", "typical") else os.path.join(base_dir, circ))
    elif isinstance(circ, dict):
        circ = dict(circ)
        if "seed" in circ:
            seed = circ.pop("seed")
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise ValueError(f"circuit.seed: must be an integer ≥ 0, got {seed!r}")
            kw["seed"] = seed
        try:
            kw["circuit"] = CircuitSpec.from_mapping(circ, source=f"{source} [circuit]")
        except ValueError as exc:
            raise ValueError(f"circuit.{exc}") from None
        if "name" not in circ:
            kw["circuit"] = kw["circuit"].with_(name=circ.get("preset", "ideal"))
    else:
        raise ValueError(f"circuit: expected a preset name or a [circuit] table in {source}")
    if kw.get("trajectory") == "csv" and "file" in kw["trajectory_params"]:
        traj = CsvTrajectory.from_file(kw["trajectory_params"]["file"],
                                       hold_last=kw["trajectory_params"].get("hold_last", False))
        if "duration" not in kw:  # default: the data's span
            if not traj.span > 0:
                raise ValueError(f"duration: the data of {traj.source} end at t = {traj.span:g} s; "
                                 f"give a duration")
            kw["duration"] = traj.span
    duration = kw.get("duration", Scenario.duration)
    tau = kw["mpc"].tau
    limits.check("MAX_COSIM_SAMPLES", duration / tau,
                 f"duration = {duration:g} s with mpc.tau = {tau:g} s in {source}: {duration / tau:.3g} samples, which")
    return Scenario(**kw)


def load_scenario(path) -> Scenario:
    """Read a scenario TOML file (see the module docstring)."""
    from pdnn_circuit.circuit.spec import read_toml

    path = os.fspath(path)
    data = read_toml(path, "scenario file")
    try:
        return scenario_from_mapping(data, source=path, base_dir=os.path.dirname(os.path.abspath(path)))
    except ValueError as exc:  # name the file in every message (the key is already in it)
        if path in str(exc):
            raise
        cls = limits.LimitError if isinstance(exc, limits.LimitError) else ValueError
        raise cls(f"{path}: {exc}") from None


def default_scenario_path(name: str = "paper_circle") -> str:
    """Path of a built-in scenario (``paper_circle``, ``paper_lane_change``, ...)."""
    path = os.path.join(SCENARIO_DIR, f"{name}.toml")
    if not os.path.isfile(path):
        names = sorted(f[:-5] for f in os.listdir(SCENARIO_DIR) if f.endswith(".toml"))
        raise ValueError(f"scenario: no built-in scenario {name!r} (choose from {', '.join(names)})")
    return path
