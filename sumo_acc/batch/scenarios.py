"""Scenario kinds a batch file can name, and how one episode of each kind runs.

A scenario kind is an entry of :data:`SCENARIO_KINDS`: the keys it accepts in a batch file, a
function expanding one ``[[scenarios]]`` table into cases (one per initial state and ego speed),
a check that what it needs is installed, and the episode function. Kinds:

``com``
    A point lead on an empty road (docs/experiments.md sections 4.1-4.4): ``grid`` (a name of
    :data:`sumo_acc.params.GRIDS`) or ``x0`` (one state [e, e_v, a] or a list of them), ``v0``
    (ego initial speed [m/s], one value or a list; the lead starts at ``v0 + e_v``), and an optional
    ``lead_accel``: a constant lead acceleration [m/s^2] or one value per control step, or
    ``lead_brake = [t_start, decel]`` [s, m/s^2]: the lead brakes from t_start to standstill
    (docs/safety.md section 5). ``stop_at_collision = true`` ends an episode at a negative gap and
    records the impact speed (by default the COM only records the gap).
    ``lead_ou = {std = 0.5, tau = 2.0}``: a seeded Ornstein-Uhlenbeck lead acceleration
    (stationary std [m/s^2], correlation time [s]; drawn from the episode seed, docs/mpc.md
    section "Robust MPC"). ``acc_modes = {set_speed = 30, sensor_range = 150,
    leader_leaves_at = 10, virtual_leader = false}``: the ACC modes (docs/observation.md
    section 4): the driver's set speed [m/s], the sensor range [m] (default 150; a lead beyond
    it is not seen: an approach from cruise), the time the lead leaves the lane [s] (optional)
    and whether the controllers keep the virtual-leader convention instead (default false).
``sumo``
    A SUMO route file (``route``: one path or a list; relative paths are looked up beside the
    batch file, then in the project folder), with ``x0`` and ``v0`` as above (defaults: the
    route file's own). It runs through ``sumo_acc.traffic.sumo_episode`` (imported only when
    needed), i.e. the SUMO scene inside the same :class:`~sumo_acc.loop.ControlLoop` as every
    other episode. The episode lasts as long as the scenario says (a drive cycle sets its own
    length), or ``duration_s`` [s] if that is shorter. ``sumo_options``: a table of SUMO's own
    options passed through (``fcd-output = "fcd.xml"``; docs/traffic.md, "SUMO options").

``highway``
    A highway-env scene (docs/highway.md): ``x0``, ``v0`` as above, plus lanes, traffic and the
    lead's profile; its functions live in ``sumo_acc.highway.kind`` (imported when first used).

``platoon``
    N controlled cars: a COM platoon behind a scripted lead or a SUMO platoon route file, each
    car with its own controller and plant; one row per vehicle plus the episode's own
    (``sumo_acc.batch.platoon_kind``, docs/batch.md "Platoons").

Each kind's table is a frozen config (:class:`ComScenario`, :class:`SumoScenario`, the highway
and platoon modules' own) read by the one loader; its keys are the config's fields. Adding a
kind: its config, one :class:`ScenarioKind` and one entry in :data:`SCENARIO_KINDS`.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, TypeVar

import numpy as np

from sumo_acc.configs import from_mapping
from sumo_acc.controllers import Controller
from sumo_acc.disturbance import OUConfig
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import GRIDS, MAX_SPEED, PARAM_RANGES, STATE_BOUND, ACCParams, validate_state
from sumo_acc.paths import project_root
from sumo_acc.plants import make_plant
from sumo_acc.registry import RESERVED
from sumo_acc.scene import LeadAccel, PointLeadScene
from sumo_acc.validation import number, numbers

T = TypeVar("T")


@dataclass(frozen=True)
class ScenarioCase:
    """One initial condition of one scenario: what an episode starts from."""

    scenario: str  # the scenario's name in the batch file
    kind: str  # key of SCENARIO_KINDS
    x0: tuple[float, float, float]  # initial ACC state [m, m/s, m/s^2]
    v0: float  # ego initial speed [m/s]
    state_index: int = 0  # position of x0 in its grid or list [-]
    grid: str = ""  # grid name, when the states come from one
    route: str = ""  # route file (resolved path), for SUMO scenarios
    lead_accel: float | tuple[float, ...] | None = None  # lead acceleration [m/s^2]
    duration_s: float | None = None  # episode length [s]; None = the scene's or episode_s
    sumo_options: tuple[tuple[str, str], ...] = ()  # SUMO's own options (name, value), checked
    sumo_backend: str = "auto"  # libsumo, traci or auto (docs/traffic.md, "Backends")
    sumo_quiet: bool = False  # SUMO's warnings off
    sumo_gui: bool = False  # run it live in sumo-gui (traci; needs a display)
    collisions: bool = False  # COM: end the episode at a negative gap
    lead_brake: tuple[float, float] | None = None  # COM: [t_start s, decel m/s^2] to standstill
    lead_ou: tuple[float, float] | None = None  # OU lead acceleration (std [m/s^2], tau [s])
    # COM ACC modes: set speed [m/s], sensor range [m], lead leaves at [s] (NaN: never), virtual
    acc_modes: tuple[float, float, float, bool] | None = None

    def config(self) -> dict[str, Any]:
        """The case as plain values (for episode ids and result columns); absent = None."""
        la = self.lead_accel
        opts = " ".join(f"{k}={v}" for k, v in self.sumo_options)
        return {
            "sumo_options": opts or None,
            "scenario": self.scenario,
            "scenario_kind": self.kind,
            "grid": self.grid or None,
            "route": self.route or None,
            "state_index": self.state_index,
            "e0": self.x0[0],
            "ev0": self.x0[1],
            "a0": self.x0[2],
            "v0": self.v0,
            "lead_accel": _lead_label(la, self.lead_ou),
            "duration_s": self.duration_s,
            "stop_at_collision": self.collisions or None,
            "scenario_brake": brake_key(self.lead_brake),
            "acc_modes": modes_key(self.acc_modes),
        }

    @staticmethod
    def columns() -> tuple[str, ...]:
        """The names :meth:`config` returns."""
        return tuple(ScenarioCase("", "", (0.0, 0.0, 0.0), 0.0).config())


def brake_key(lead_brake: Any) -> str | None:
    """A braking lead [t_start s, decel m/s^2] as one cell ("2/6"); None for none."""
    if lead_brake is None:
        return None
    t_start, decel = lead_brake
    return f"{float(t_start):g}/{float(decel):g}"


def modes_key(modes: tuple[float, float, float, bool] | None) -> str | None:
    """The ACC modes of a case as one cell ("set=30/range=150/leave=10"); None for none."""
    if modes is None:
        return None
    v_set, rng, leave, virtual = modes
    text = f"set={v_set:g}/range={rng:g}" + ("" if math.isnan(leave) else f"/leave={leave:g}")
    return text + ("/virtual" if virtual else "")


@dataclass(frozen=True)
class ACCModesConfig:
    """``acc_modes = {...}`` of a COM table: the ACC modes (docs/observation.md section 4)."""

    set_speed: float = field(
        default=math.nan, metadata={"help": "the driver's set speed (required)", "unit": "m/s"}
    )
    sensor_range: float = field(default=150.0, metadata={"help": "sensor range", "unit": "m"})
    leader_leaves_at: float | None = field(
        default=None, metadata={"help": "the lead leaves the lane at (none: never)", "unit": "s"}
    )
    virtual_leader: bool = False  # keep the virtual-leader convention for the controllers

    def __post_init__(self) -> None:
        if isinstance(self.set_speed, float) and math.isnan(self.set_speed):
            raise UserInputError("acc_modes needs set_speed, the driver's set speed [m/s]")
        for name, lo, hi in (("set_speed", 0.0, MAX_SPEED), ("sensor_range", 1.0, 1e4)):
            number(getattr(self, name), "acc_modes", name, lo, hi)
        if self.leader_leaves_at is not None:
            number(self.leader_leaves_at, "acc_modes", "leader_leaves_at", 0.0, math.inf)


def _acc_modes(
    cfg: ComScenario, where: str, params: ACCParams
) -> tuple[float, float, float, bool] | None:
    """The case's ACC modes (set speed, range, leaves at or NaN, virtual), None without."""
    m = cfg.acc_modes
    if m is None:
        return None
    leave = math.nan
    if m.leader_leaves_at is not None:
        leave = number(
            m.leader_leaves_at, where, "acc_modes.leader_leaves_at", 0.0, params.episode_s
        )
    return (float(m.set_speed), float(m.sensor_range), leave, m.virtual_leader)


def _lead_label(la: float | tuple[float, ...] | None, ou: tuple[float, float] | None) -> Any:
    """The lead_accel column: a number, ``profile[n]``, ``ou(std=..,tau=..)`` or None."""
    if ou is not None:
        return f"ou(std={ou[0]:g},tau={ou[1]:g})"
    if la is None:
        return None
    return f"{la:g}" if isinstance(la, float) else f"profile[{len(la)}]"


# (case, controller, plant config, params, seed) -> result
EpisodeFn = Callable[[ScenarioCase, Controller, Any, ACCParams, int], EpisodeResult]
ExpandFn = Callable[[Mapping[str, Any], str, Path, ACCParams], list[ScenarioCase]]


@dataclass(frozen=True)
class ScenarioKind:
    """What a scenario kind accepts and how its episodes run."""

    keys: frozenset[str]  # keys allowed in its [[scenarios]] table besides name and kind
    expand: ExpandFn  # table -> cases; raises UserInputError naming the key
    episode: EpisodeFn | None = None  # (case, controller, plant config, params, seed) -> result
    # a kind of N controlled vehicles: (batch episode) -> its rows (sumo_acc.batch.platoon_kind)
    run: Callable[[Any], Any] | None = None


# ---------------------------------------------------------------- value parsing helpers


def initial_states(value: Any, where: str) -> list[tuple[float, float, float]]:
    """``x0`` as one state [e, e_v, a] or a list of states."""
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        rows = value
    elif isinstance(value, list):
        rows = [value]
    else:
        raise UserInputError(f"{where}: x0 must be [e, e_v, a] or a list of them, got {value!r}")
    out = []
    for i, row in enumerate(rows):
        key = "x0" if len(rows) == 1 else f"x0[{i}]"
        if len(row) != 3:
            raise UserInputError(f"{where}: {key} must have 3 values [e, e_v, a], got {row!r}")
        e, ev, a = (number(v, where, key) for v in row)
        validate_state((e, ev, a), f"{where}: {key}")  # magnitudes bounded (params.STATE_BOUND)
        out.append((e, ev, a))
    return out


def resolve_path(value: Any, where: str, key: str, base: Path) -> Path:
    """A file named in a batch file: absolute, beside the batch file, or in the project."""
    if not isinstance(value, str) or not value:
        raise UserInputError(f"{where}: {key} must be a file path, got {value!r}")
    path = Path(value).expanduser()
    candidates = [path] if path.is_absolute() else [base / path, project_root() / path]
    for cand in candidates:
        if cand.is_file():
            return cand.resolve()
    looked = ", ".join(str(c) for c in candidates)
    raise UserInputError(f"{where}: {key} file {value!r} not found (looked in {looked})")


# ---------------------------------------------------------------- kind "com"


@dataclass(frozen=True)
class ComScenario:
    """A ``kind = "com"`` table (the module docstring); its keys are these fields.

    ``x0`` and ``v0`` may be given as one value or a list; they are stored as lists.
    """

    grid: str | None = None  # a name of sumo_acc.params.GRIDS
    x0: tuple[tuple[float, float, float], ...] | None = None  # states [m, m/s, m/s^2]
    v0: tuple[float, ...] = (20.0,)  # ego initial speeds [m/s]
    lead_accel: float | tuple[float, ...] | None = None  # [m/s^2], constant or per step
    lead_brake: tuple[float, float] | None = None  # [t_start s, decel m/s^2] to standstill
    stop_at_collision: bool = False
    lead_ou: OUConfig | None = None  # a seeded Ornstein-Uhlenbeck lead acceleration
    acc_modes: ACCModesConfig | None = None  # the ACC modes (docs/observation.md section 4)


def _lead_accel_value(value: Any, where: str) -> float | tuple[float, ...]:
    """``lead_accel``: one acceleration [m/s^2] or one per control step, bounded."""
    if isinstance(value, list):
        return tuple(numbers(value, where, "lead_accel", -STATE_BOUND[2], STATE_BOUND[2]))
    return number(value, where, "lead_accel", -STATE_BOUND[2], STATE_BOUND[2])


def scenario_config(
    cls: type[T], table: Mapping[str, Any], where: str, shapes: Mapping[str, Callable[[Any], Any]]
) -> T:
    """A kind's typed config from its table, by the one loader (:mod:`sumo_acc.configs`).

    ``shapes`` first turns the keys that take one value or a list (``x0``, ``v0``, ...) into
    their list form, checking each value's range as it goes.
    """
    data = {k: v for k, v in table.items() if k not in RESERVED}
    for key, shape in shapes.items():
        if key in data:
            data[key] = shape(data[key])
    return from_mapping(cls, data, where)


def _com_config(table: Mapping[str, Any], where: str) -> ComScenario:
    shapes = {
        "x0": lambda v: tuple(initial_states(v, where)),
        "v0": lambda v: tuple(numbers(v, where, "v0", minimum=0.0, maximum=MAX_SPEED)),
        "lead_accel": lambda v: _lead_accel_value(v, where),
    }
    cfg = scenario_config(ComScenario, table, where, shapes)
    given = [k for k in ("lead_accel", "lead_ou", "lead_brake") if getattr(cfg, k) is not None]
    if len(given) > 1:
        raise UserInputError(f"{where}: give at most one of lead_accel, lead_ou or lead_brake")
    return cfg


def _com_states(cfg: ComScenario, where: str) -> tuple[str, list[tuple[float, float, float]]]:
    """The grid's name ('' for none) and the initial states: a named grid or ``x0``."""
    if (cfg.grid is None) == (cfg.x0 is None):
        raise UserInputError(f"{where}: give exactly one of grid (a name) or x0 (states)")
    if cfg.x0 is not None:
        return "", list(cfg.x0)
    if cfg.grid not in GRIDS:
        raise UserInputError(
            f"{where}: grid {cfg.grid!r} is not known; choose one of {', '.join(sorted(GRIDS))}"
        )
    return cfg.grid, [(float(e), float(ev), float(a)) for e, ev, a in GRIDS[cfg.grid].states()]


def _expand_com(
    table: Mapping[str, Any], where: str, base: Path, params: ACCParams
) -> list[ScenarioCase]:
    name = table["name"]
    cfg = _com_config(table, where)
    grid, states = _com_states(cfg, where)
    speeds, collisions = list(cfg.v0), cfg.stop_at_collision
    if cfg.lead_brake is not None:
        return _expand_braking(table, where, cfg, states, grid, params)
    lead = cfg.lead_accel
    ou = (cfg.lead_ou.std, cfg.lead_ou.tau) if cfg.lead_ou is not None else None
    modes = _acc_modes(cfg, where, params)
    if lead is None:
        dv_lead = 0.0
    elif isinstance(lead, tuple):
        dv_lead = min(0.0, float(np.min(np.cumsum(lead))) * params.dt)
    else:
        dv_lead = min(0.0, lead * params.episode_s)
    for v0 in speeds:
        for e, ev, _a in states:
            if v0 + ev < 0:
                raise UserInputError(
                    f"{where}: v0 {v0:g} with e_v0 {ev:g} gives a negative lead speed"
                )
            if v0 + ev + dv_lead < -1e-9:
                raise UserInputError(
                    f"{where}: lead_accel drives the lead backwards (from {v0 + ev:g} m/s it "
                    f"loses {-dv_lead:g} m/s in the episode)"
                )
            if e + params.d0 + params.t_g * v0 < 0:
                raise UserInputError(
                    f"{where}: x0 e {e:g} with v0 {v0:g} puts the lead behind the ego"
                )
    return [
        ScenarioCase(
            name,
            "com",
            x0,
            v0,
            i,
            grid=grid,
            lead_accel=lead,
            collisions=collisions,
            lead_ou=ou,
            acc_modes=modes,
        )
        for v0 in speeds
        for i, x0 in enumerate(states)
    ]


def _expand_braking(
    table: Mapping[str, Any],
    where: str,
    cfg: ComScenario,
    states: list[tuple[float, float, float]],
    grid: str,
    params: ACCParams,
) -> list[ScenarioCase]:
    """Cases of a lead braking to standstill: ``lead_brake = [t_start s, decel m/s^2]``."""
    from sumo_acc.safety import braking_profile

    assert cfg.lead_brake is not None
    if cfg.acc_modes is not None:
        raise UserInputError(f"{where}: acc_modes does not combine with lead_brake")
    t_start = number(cfg.lead_brake[0], where, "lead_brake[0]", 0.0, params.episode_s)
    decel = number(cfg.lead_brake[1], where, "lead_brake[1]", 1e-9, STATE_BOUND[2])
    out = []
    for v0 in cfg.v0:
        for i, (e, ev, a) in enumerate(states):
            if v0 + ev < 0 or e + params.d0 + params.t_g * v0 < 0:
                raise UserInputError(
                    f"{where}: x0 {[e, ev, a]} with v0 {v0:g} puts the lead behind the ego or "
                    "gives it a negative speed"
                )
            prof = braking_profile(v0 + ev, decel, t_start, params.dt, params.n_steps)
            out.append(
                ScenarioCase(
                    table["name"],
                    "com",
                    (e, ev, a),
                    v0,
                    i,
                    grid=grid,
                    lead_accel=prof,
                    collisions=cfg.stop_at_collision,
                    lead_brake=(t_start, decel),
                )
            )
    return out


def _lead_accel_fn(value: float | tuple[float, ...] | None) -> Any:
    if value is None or isinstance(value, tuple):
        return value
    const = float(value)
    return lambda t: const


def point_lead_episode(
    controller: Controller,
    x0: np.ndarray,
    plant: Any,
    v0: float,
    params: ACCParams,
    lead_accel: LeadAccel = None,
    detect_collisions: bool = False,
    acc_modes: tuple[float, float, float, bool] | None = None,
) -> EpisodeResult:
    """One episode of ``controller`` on ``plant`` behind a point lead starting at ``v0 + x0[1]``.

    The one implementation of a point-lead episode: the ``com`` kind's episodes and
    :func:`sumo_acc.experiment.com_episode` both run through it (docs/runner.md).
    """
    scene = PointLeadScene(lead_accel, detect_collisions=detect_collisions)
    if acc_modes is not None:  # the ACC modes (docs/observation.md section 4)
        v_set, rng, leave, virtual = acc_modes
        left = None if math.isnan(leave) else leave
        scene = PointLeadScene(lead_accel, detect_collisions, rng, left, v_set, virtual)
    with ControlLoop(scene, make_plant(plant, params), params) as loop:
        return run_episode(controller, loop, x0, v0)


def com_episode_fn(
    case: ScenarioCase, controller: Controller, plant: Any, params: ACCParams, seed: int
) -> EpisodeResult:
    """A point-lead episode (deterministic unless an OU lead draws from ``seed``)."""
    lead = _lead_accel_fn(case.lead_accel)
    if case.lead_ou is not None:
        from sumo_acc.disturbance import OUConfig, ou_lead_profile

        ou = OUConfig(*case.lead_ou)
        lead = ou_lead_profile(ou, params.n_steps, params.dt, seed, case.v0 + case.x0[1])
    return point_lead_episode(
        controller, np.array(case.x0), plant, case.v0, params, lead, case.collisions, case.acc_modes
    )


# ---------------------------------------------------------------- kind "sumo"


def _traffic() -> Any:
    """The SUMO traffic package (imported only when a SUMO scenario is parsed or run)."""
    return importlib.import_module("sumo_acc.traffic")


def _sumo_cases(
    path: Path,
    where: str,
    states: list[tuple[float, float, float]] | None,
    speeds: list[float] | None,
    duration: float | None,
    params: ACCParams,
) -> list[tuple[tuple[float, float, float], int, float]]:
    """(x0, state index, v0) of one route file, each checked against the route's start."""
    traffic = _traffic()
    try:
        scenario = traffic.load_scenario(path)
    except UserInputError as exc:
        raise UserInputError(f"{where}: route {path.name}: {exc}") from None
    short = duration is not None and duration < scenario.duration
    run = dataclasses.replace(scenario, duration=duration) if short else scenario
    out = []
    for i, x0 in enumerate(states or [tuple(scenario.x0)]):
        for v0 in speeds or [float(traffic.initial_speed(scenario, x0))]:
            try:  # the route's start checks, before any episode runs
                run.check(params, x0, v0)
            except UserInputError as exc:
                raise UserInputError(f"{where}: route {path.name}: {exc}") from None
            out.append((x0, i, v0))
    return out


@dataclass(frozen=True)
class SumoScenario:
    """A ``kind = "sumo"`` table (the module docstring); its keys are these fields.

    ``route``, ``x0`` and ``v0`` may be given as one value or a list; absent ``x0`` / ``v0``
    are the route file's own.
    """

    route: tuple[str, ...] = ()  # route files (.rou.xml), resolved against the batch file
    x0: tuple[tuple[float, float, float], ...] | None = None  # states [m, m/s, m/s^2]
    v0: tuple[float, ...] | None = None  # ego initial speeds [m/s]
    duration_s: float | None = None  # at most this long [s]
    sumo_options: Any = None  # SUMO's own options, a table (checked against SUMO's)
    sumo_backend: Literal["auto", "libsumo", "traci"] = "auto"
    quiet: bool = False  # SUMO's warnings off
    gui: bool = False  # live in sumo-gui (traci; needs a display)


def _sumo_config(table: Mapping[str, Any], where: str) -> SumoScenario:
    if "route" not in table:
        raise UserInputError(f"{where}: route (a .rou.xml file) is required for kind 'sumo'")
    shapes = {
        "route": lambda v: tuple(v) if isinstance(v, list) else (v,),
        "x0": lambda v: tuple(initial_states(v, where)),
        "v0": lambda v: tuple(numbers(v, where, "v0", minimum=0.0, maximum=MAX_SPEED)),
    }
    cfg = scenario_config(SumoScenario, table, where, shapes)
    if not cfg.route:
        raise UserInputError(f"{where}: route must not be an empty list")
    return cfg


def _expand_sumo(
    table: Mapping[str, Any], where: str, base: Path, params: ACCParams
) -> list[ScenarioCase]:
    """Route files x ego speeds x states; each route file is read and checked now.

    ``x0`` and ``v0`` default to the route file's own (its ``x0`` param and the ego's
    ``departSpeed``, or with a lead cycle the cycle's first speed minus e_v0).
    """
    cfg = _sumo_config(table, where)
    paths = [resolve_path(r, where, "route", base) for r in cfg.route]
    states = list(cfg.x0) if cfg.x0 is not None else None
    speeds = list(cfg.v0) if cfg.v0 is not None else None
    duration = None
    if cfg.duration_s is not None:
        longest = PARAM_RANGES["episode_s"][1]
        duration = number(cfg.duration_s, where, "duration_s", params.dt, longest)
        params.steps(duration, f"{where}: duration_s")
    options = _sumo_options(cfg, where)
    run = _sumo_run(cfg, where)
    return [
        ScenarioCase(
            table["name"],
            "sumo",
            x0,
            v0,
            i,
            route=str(path),
            duration_s=duration,
            sumo_options=options,
            **run,
        )
        for path in paths
        for x0, i, v0 in _sumo_cases(path, where, states, speeds, duration, params)
    ]


def _sumo_run(cfg: SumoScenario, where: str) -> dict[str, Any]:
    """How SUMO runs: ``sumo_backend``, ``quiet`` and ``gui`` (checked as the CLI checks them)."""
    if cfg.gui:
        if cfg.sumo_backend == "libsumo":
            raise UserInputError(f"{where}: gui runs sumo-gui through traci, not libsumo")
        from sumo_acc.traffic.session import check_display

        check_display(f"{where}: gui")
    return {"sumo_backend": cfg.sumo_backend, "sumo_quiet": cfg.quiet, "sumo_gui": cfg.gui}


def _sumo_options(cfg: SumoScenario, where: str) -> tuple[tuple[str, str], ...]:
    """The ``sumo_options`` table (SUMO option -> value), checked against SUMO's options."""
    value = {} if cfg.sumo_options is None else cfg.sumo_options
    if not isinstance(value, Mapping):
        raise UserInputError(f"{where}: sumo_options must be a table of SUMO option = value")
    if not value:
        return ()
    from sumo_acc.traffic.options import check_options

    return tuple(check_options(value, f"{where}: sumo_options").items())


def sumo_episode_fn(
    case: ScenarioCase, controller: Controller, plant: Any, params: ACCParams, seed: int
) -> EpisodeResult:
    """A SUMO episode through the SUMO helper's ``sumo_episode`` (the common control loop).

    Length: the scenario's (a drive cycle sets its own), cut to ``duration_s`` if the case has one.
    """
    traffic = _traffic()
    scenario = traffic.load_scenario(Path(case.route))
    if case.duration_s is not None and case.duration_s < scenario.duration:
        scenario = dataclasses.replace(scenario, duration=case.duration_s)
    setup = traffic.SumoSetup(case.sumo_backend, case.sumo_gui, case.sumo_options, case.sumo_quiet)
    return traffic.sumo_episode(
        controller, scenario, plant, np.array(case.x0), case.v0, params, seed, sumo=setup
    )


def _highway_kind() -> Any:
    return importlib.import_module("sumo_acc.highway.kind")  # it imports this module


def _platoon_kind() -> Any:
    return importlib.import_module("sumo_acc.batch.platoon_kind")  # it imports this module


# the keys of a kind = "platoon" table: sumo_acc.batch.platoon_kind.KEYS (tested equal)
_PLATOON_KEYS = frozenset(
    {"n", "route", "v0", "x0", "disturbance", "lead_cycle", "duration_s", "length"}
    | {"stop_at_collision", "sensor", "controllers", "plants"}
)


SCENARIO_KINDS: dict[str, ScenarioKind] = {
    "com": ScenarioKind(
        keys=frozenset(f.name for f in dataclasses.fields(ComScenario)),
        expand=_expand_com,
        episode=com_episode_fn,
    ),
    "sumo": ScenarioKind(
        keys=frozenset(f.name for f in dataclasses.fields(SumoScenario)),
        expand=_expand_sumo,
        episode=sumo_episode_fn,
    ),
    "highway": ScenarioKind(
        keys=frozenset(
            {"x0", "v0", "lanes", "ego_lane", "vehicles", "density", "duration_s", "lead_model"}
            | {"lead_accel", "lead_cycle", "speed_limit", "sensor_range", "simulation_frequency"}
        ),
        expand=lambda *args: _highway_kind().expand(*args),
        episode=lambda *args: _highway_kind().episode(*args),
    ),
    "platoon": ScenarioKind(
        keys=_PLATOON_KEYS,
        expand=lambda *args: _platoon_kind().expand(*args),
        run=lambda episode: _platoon_kind().run(episode),
    ),
}
