"""The batch scenario kind ``platoon``: N controlled cars in one scene (docs/batch.md "Platoons").

A ``[[scenarios]]`` table with ``kind = "platoon"`` is a :class:`PlatoonConfig` (loaded by the one
loader, :func:`sumo_acc.configs.from_mapping`) plus two optional per-car lists:

- a **COM platoon** (``n`` cars behind a point lead; ``n`` and ``v0`` may be lists, a sweep):
  the lead follows ``disturbance`` (a table of :class:`~sumo_acc.platoon.disturbance.
  LeadDisturbance` fields: a speed dip, a hard brake or a sinusoid) or a drive cycle
  (``lead_cycle``), or keeps its speed; every car starts from ``x0`` relative to the car ahead
  (default the equilibrium [0, 0, 0]);
- a **SUMO platoon** (``route``: a platoon route file, docs/platoons.md section 5.1): cars, their
  initial states, the lead's disturbance and each car's controller and plant come from the
  route's params.

``sensor`` is a table of :class:`~sumo_acc.sensor.SensorConfig` fields (noise, drops, V2V delay
and loss). ``controllers`` and ``plants`` (COM platoon) are lists of one table per car, each a
registered component's config with its ``kind``, or ``{}`` for the batch's entry; without them
(and in a route file, for a car that names none) every car runs the episode's controller and
plant, each car its own instance (one shared DRL actor, called once for all cars).

An episode gives one row per vehicle (the vehicle table, ``vehicles.parquet``) and one episode
row: the string-stability ratios of docs/platoons.md section 1, pass/fail, collisions and
saturation (:func:`episode_summary`). Nothing here imports SUMO: the SUMO episode does.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from sumo_acc.batch.case import ScenarioCase, resolve_path
from sumo_acc.configs import from_mapping
from sumo_acc.errors import UserInputError
from sumo_acc.params import MAX_SPEED, PARAM_RANGES, ACCParams, validate_state
from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.sensor import SensorConfig
from sumo_acc.validation import numbers

_BOUND_TOL = 1e-9  # [m/s^2]: a command this close to u_min or u_max is at the bound


@dataclass(frozen=True)
class PlatoonConfig:
    """One platoon scenario of a batch file (docs/batch.md "Platoons"); give ``n`` or ``route``."""

    n: int | None = field(default=None, metadata={"help": "COM platoon size", "unit": "-"})
    route: Path | None = field(default=None, metadata={"help": "SUMO platoon route file"})
    v0: float | None = field(
        default=None, metadata={"help": "first car's initial speed (COM default 20)", "unit": "m/s"}
    )
    x0: tuple[float, float, float] = field(
        default=(0.0, 0.0, 0.0), metadata={"help": "each car's state [e, e_v, a] (COM)"}
    )
    disturbance: LeadDisturbance | None = None  # the lead's scripted speed profile (COM)
    lead_cycle: Path | None = field(default=None, metadata={"help": "lead drive cycle (COM)"})
    duration_s: float | None = field(default=None, metadata={"help": "episode", "unit": "s"})
    length: float = field(default=5.0, metadata={"help": "car length (COM)", "unit": "m"})
    stop_at_collision: bool = False  # COM: a gap <= 0 ends the episode (SUMO always detects)
    sensor: SensorConfig = SensorConfig()

    def __post_init__(self) -> None:
        if (self.n is None) == (self.route is None):
            raise UserInputError("give exactly one of n (a COM platoon) or route (a SUMO one)")
        if self.n is not None and self.n < 1:
            raise UserInputError(f"n must be an integer >= 1, got {self.n!r}")
        com_only = ("disturbance", "lead_cycle", "v0")
        if self.route is not None and any(getattr(self, k) is not None for k in com_only):
            raise UserInputError(
                f"{', '.join(com_only)} are the COM platoon's; a route file sets its own"
            )
        if self.disturbance is not None and self.lead_cycle is not None:
            raise UserInputError("give at most one of disturbance or lead_cycle")
        validate_state(self.x0, "x0")
        if not (math.isfinite(self.length) and self.length >= 0):
            raise UserInputError(f"length must be >= 0 m, got {self.length!r}")


@dataclass(frozen=True)
class PlatoonCase(ScenarioCase):
    """A case of kind ``platoon``: the common fields, the platoon and its per-car entries."""

    platoon: PlatoonConfig = PlatoonConfig(n=1)
    controllers: tuple[Any, ...] = ()  # per car: a ComponentEntry, or None for the batch's
    plants: tuple[Any, ...] = ()

    def config(self) -> dict[str, Any]:
        """The common columns plus ``platoon_*`` and ``sensor_*`` (one per config field)."""
        out = super().config()
        p = self.platoon
        out["platoon_vehicles"] = p.n if p.n is not None else len(self.controllers) or None
        out["platoon_disturbance"] = p.disturbance.describe() if p.disturbance else None
        out["platoon_lead_cycle"] = p.lead_cycle.stem if p.lead_cycle else None
        out["platoon_length"] = p.length if p.n is not None else None
        out["platoon_mixed"] = any(c is not None for c in (*self.controllers, *self.plants))
        for f in dataclasses.fields(SensorConfig):
            out[f"sensor_{f.name}"] = getattr(p.sensor, f.name)
        return out


# ---------------------------------------------------------------- parsing

_LISTS = ("controllers", "plants")
KEYS = frozenset({f.name for f in dataclasses.fields(PlatoonConfig)} | set(_LISTS))


def _sweep(table: Mapping[str, Any], key: str, where: str) -> list[Any]:
    """``n`` or ``v0``: one value or a list (a sweep)."""
    value = table.get(key)
    if value is None:
        return [None]
    if key == "v0":
        return list(numbers(value, where, "v0", minimum=0.0, maximum=MAX_SPEED))
    values = value if isinstance(value, list) else [value]
    if not values or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 for v in values):
        raise UserInputError(f"{where}: n must be an integer >= 1 or a list of them, got {value!r}")
    return values


def _entries(
    table: Mapping[str, Any], key: str, n: int, where: str, params: ACCParams
) -> tuple[Any, ...]:
    """The per-car ``controllers`` or ``plants`` list: one entry (or None) per car."""
    from sumo_acc.batch.model import ComponentEntry, label_of
    from sumo_acc.controllers import CONTROLLERS
    from sumo_acc.plants import PLANTS

    if key not in table:
        return ()
    rows = table[key]
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise UserInputError(f"{where}: {key} must be a list of tables, one per car")
    if len(rows) != n:
        raise UserInputError(f"{where}: {key} has {len(rows)} tables, the platoon {n} cars")
    registry = CONTROLLERS if key == "controllers" else PLANTS
    out: list[Any] = []
    for i, row in enumerate(rows):
        at = f"{where}: {key}[{i}]"
        if not row:
            out.append(None)
            continue
        data = {k: v for k, v in row.items() if k != "kind"}
        if "kind" not in row:
            raise UserInputError(f"{at}: kind is required (or {{}} for the batch's entry)")
        config = registry.load(row["kind"], data, at)
        registry.check(config, params, at)
        out.append(ComponentEntry(row["kind"], config, label_of(row["kind"], config, ()), ()))
    return tuple(out)


def _load(table: Mapping[str, Any], where: str, base: Path) -> dict[str, Any]:
    """The table's PlatoonConfig keys, files resolved (sweeps and per-car lists left out)."""
    data = {k: v for k, v in table.items() if k in KEYS and k not in ("n", "v0", *_LISTS)}
    for key in ("route", "lead_cycle"):
        if key in data:
            data[key] = resolve_path(data[key], where, key, base)
    return data


def _lead_speeds(cfg: PlatoonConfig, v0: float, params: ACCParams, where: str) -> np.ndarray:
    """The COM lead's speed at every step [m/s] (checked: never negative)."""
    steps = params.n_steps
    try:
        if cfg.disturbance is not None:
            return cfg.disturbance.speeds(v0 + cfg.x0[1], params.dt, steps)
        if cfg.lead_cycle is not None:
            from sumo_acc.cycles import load_cycle

            speeds = load_cycle(cfg.lead_cycle).resample(params.dt)
            if len(speeds) < steps + 1:
                raise UserInputError(
                    f"lead_cycle {cfg.lead_cycle.name} lasts {len(speeds) - 1} steps, the "
                    f"episode {steps}; set duration_s"
                )
            return np.asarray(speeds[: steps + 1], dtype=float)
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None
    return np.full(steps + 1, v0 + cfg.x0[1])


def _duration(cfg: PlatoonConfig, params: ACCParams, where: str) -> float | None:
    """``duration_s`` checked; a lead cycle's own length without it; None: ``episode_s``."""
    if cfg.duration_s is None and cfg.lead_cycle is not None:
        from sumo_acc.cycles import load_cycle

        try:
            return float(load_cycle(cfg.lead_cycle).steps(params.dt) * params.dt)
        except UserInputError as exc:
            raise UserInputError(f"{where}: {exc}") from None
    if cfg.duration_s is None:
        return None
    longest = PARAM_RANGES["episode_s"][1]
    if not (params.dt <= cfg.duration_s <= longest):
        raise UserInputError(f"{where}: duration_s must be in [{params.dt:g}, {longest:g}] s")
    params.steps(cfg.duration_s, f"{where}: duration_s")
    return cfg.duration_s


def _com_v0(cfg: PlatoonConfig, v0: float | None) -> float:
    """The first car's speed: as given, else the cycle's first speed - e_v0, else 20 m/s."""
    if v0 is not None:
        return float(v0)
    if cfg.lead_cycle is not None:
        from sumo_acc.cycles import load_cycle

        return max(0.0, float(load_cycle(cfg.lead_cycle).speed[0]) - cfg.x0[1])
    return 20.0


def _check_com(
    cfg: PlatoonConfig, v0: float, duration: float | None, params: ACCParams, where: str
) -> None:
    """Every car's initial speed and the lead's profile, before any episode runs."""
    n = cfg.n or 1
    if v0 - (n - 1) * cfg.x0[1] < 0 or v0 + cfg.x0[1] < 0:
        raise UserInputError(f"{where}: x0 {list(cfg.x0)} with v0 {v0:g} gives a negative speed")
    p = params if duration is None else dataclasses.replace(params, episode_s=duration)
    _lead_speeds(cfg, v0, p, where)


def expand(
    table: Mapping[str, Any], where: str, base: Path, params: ACCParams
) -> list[ScenarioCase]:
    """One case per platoon size and first speed; each platoon and per-car entry checked now."""
    data = _load(table, where, base)
    cases: list[ScenarioCase] = []
    for n in _sweep(table, "n", where):
        for v0 in _sweep(table, "v0", where):
            values = {**data, **({"n": n} if n is not None else {})}
            if v0 is not None:
                values["v0"] = v0
            cfg = from_mapping(PlatoonConfig, values, where)
            cfg.sensor.check(params.dt)
            duration = _duration(cfg, params, where)
            if cfg.route is not None:
                cases.append(_sumo_case(table, cfg, duration, where, params))
                continue
            speed = _com_v0(cfg, cfg.v0)
            _check_com(cfg, speed, duration, params, where)
            ctrls = _entries(table, "controllers", n, where, params)
            plants = _entries(table, "plants", n, where, params)
            case = PlatoonCase(
                table["name"],
                "platoon",
                cfg.x0,
                speed,
                duration_s=duration,
                collisions=cfg.stop_at_collision,
            )
            cases.append(dataclasses.replace(case, platoon=cfg, controllers=ctrls, plants=plants))
    return cases


def _sumo_case(
    table: Mapping[str, Any],
    cfg: PlatoonConfig,
    duration: float | None,
    where: str,
    params: ACCParams,
) -> PlatoonCase:
    """The case of a platoon route file (read and checked now; its params give each car's)."""
    from sumo_acc.traffic.platoon import load_platoon
    from sumo_acc.traffic.runner import initial_speed

    for key in _LISTS:
        if key in table:
            raise UserInputError(f"{where}: {key} of a SUMO platoon are its route file's params")
    assert cfg.route is not None
    try:
        platoon = load_platoon(cfg.route)
    except UserInputError as exc:
        raise UserInputError(f"{where}: route {cfg.route.name}: {exc}") from None
    entries = _route_entries(platoon, where, params)
    e0, ev0, a0 = (float(v) for v in platoon.x0[0])
    v0 = float(initial_speed(platoon.scenario, platoon.x0[0]))
    case = PlatoonCase(
        table["name"],
        "platoon",
        (e0, ev0, a0),
        v0,
        route=str(cfg.route),
        duration_s=duration,
    )
    return dataclasses.replace(case, platoon=cfg, controllers=entries[0], plants=entries[1])


def _route_entries(
    platoon: Any, where: str, params: ACCParams
) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """Each car's controller and plant entry from its route params (None: the batch's)."""
    from sumo_acc.batch.model import ComponentEntry, label_of
    from sumo_acc.controllers import CONTROLLERS
    from sumo_acc.plants import PLANTS
    from sumo_acc.registry import given_fields

    out: list[tuple[Any, ...]] = []
    for registry, configs in (
        (CONTROLLERS, platoon.controller_configs),
        (PLANTS, platoon.plant_configs),
    ):
        row: list[ComponentEntry | None] = []
        for i, config in enumerate(configs or (None,) * len(platoon.vehicles)):
            if config is None:
                row.append(None)
                continue
            kind = registry.kind_of(config)
            registry.check(config, params, f"{where}: vehicle {platoon.vehicles[i]}")
            given = tuple(given_fields(config))
            row.append(ComponentEntry(kind, config, label_of(kind, config, given), given))
        out.append(tuple(row))
    return out[0], out[1]


# ---------------------------------------------------------------- running


class PlatoonOutcome(NamedTuple):
    """What a platoon episode gives the runner (docs/batch.md "Platoons")."""

    summary: dict[str, Any]  # the episode's row (string stability, collisions, ...)
    vehicles: list[tuple[dict[str, Any], dict[str, Any]]]  # per car: (config columns, summary)
    rows: list[dict[str, Any]]  # the per-step log, one row per (step, vehicle)
    build_s: float  # time to build the controllers [s]


def _per_car(episode: Any, n: int) -> list[tuple[Any, Any]]:
    """(controller entry, plant entry) of every car: its own, else the episode's."""
    case = episode.case
    ctrls = case.controllers or (None,) * n
    plants = case.plants or (None,) * n
    return [
        (c or episode.controller, p or episode.plant) for c, p in zip(ctrls, plants, strict=True)
    ]


def _build(cars: Sequence[tuple[Any, Any]], params: ACCParams) -> list[Any]:
    """One controller per car (bound to its plant's delay); one DRL actor for equal configs."""
    from sumo_acc.controllers import make_controller, with_plant_delay

    shared: dict[Any, Any] = {}
    out = []
    for ctrl, plant in cars:
        config = with_plant_delay(ctrl.config, getattr(plant.config, "delay", None))
        built = shared.get(config) or make_controller(config, params)
        if hasattr(built, "act_batch"):  # stateless: one instance acts for all its cars
            shared[config] = built
        out.append(built)
    return out


def _com_result(episode: Any, cars: list[tuple[Any, Any]], ctrls: list[Any]) -> Any:
    from sumo_acc.plants import make_plant
    from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon

    case, cfg = episode.case, episode.case.platoon
    p = episode.params
    if case.duration_s is not None:
        p = dataclasses.replace(p, episode_s=case.duration_s)
    speeds = _lead_speeds(cfg, case.v0, p, "platoon")
    lead = np.diff(speeds) / p.dt if cfg.disturbance or cfg.lead_cycle else None
    scene = ComPlatoonScene(len(cars), lead, cfg.length, case.collisions)
    plants = [make_plant(pl.config, p) for _, pl in cars]
    with PlatoonLoop(scene, ctrls, plants, p, cfg.sensor) as loop:
        return run_platoon(loop, case.x0, case.v0, seed=episode.seed), p


def _sumo_result(episode: Any, cars: list[tuple[Any, Any]], ctrls: list[Any]) -> Any:
    from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode

    case = episode.case
    platoon = load_platoon(case.route)
    sc = platoon.scenario
    if case.duration_s is not None and case.duration_s < sc.duration:
        platoon = dataclasses.replace(
            platoon, scenario=dataclasses.replace(sc, duration=case.duration_s)
        )
    platoon = dataclasses.replace(platoon, plant_configs=tuple(pl.config for _, pl in cars))
    res = sumo_platoon_episode(
        platoon, ctrls, None, episode.params, episode.seed, case.platoon.sensor
    )
    return res, episode.params


def run(episode: Any) -> PlatoonOutcome:
    """One platoon episode of the batch (the runner's entry for this kind)."""
    case = episode.case
    n = case.platoon.n if case.platoon.n is not None else len(case.controllers)
    cars = _per_car(episode, n)
    t0 = time.perf_counter()
    ctrls = _build(cars, episode.params)
    build = time.perf_counter() - t0
    res, p = (_sumo_result if case.route else _com_result)(episode, cars, ctrls)
    summary = episode_summary(res, p)
    vehicles = []
    for i, vid in enumerate(res.vehicles):
        ctrl, plant = cars[i]
        s = dict(res.summaries[vid])
        s["saturated_steps"] = saturated(res.columns["u"][i], p)
        s.update(_car_ratios(summary, i))
        vehicles.append((vehicle_columns(vid, i, ctrl, plant), s))
    summary["solver_failures"] = sum(int(s.get("solver_failures", 0)) for _, s in vehicles)
    return PlatoonOutcome(summary, vehicles, trajectory_rows(res), build)


def _car_ratios(summary: Mapping[str, Any], i: int) -> dict[str, float | None]:
    """Car ``i``'s (0-based) own ratios to its predecessor; None where it has none."""
    if "r_e" not in summary:
        return {"r_e": None, "r_v": None, "r_dv": None}
    pred = i - 1  # r_e and r_v start at the second car
    return {
        "r_e": summary["r_e"][pred] if pred >= 0 else None,
        "r_v": summary["r_v"][pred] if pred >= 0 else None,
        "r_dv": summary["r_dv"][i],
    }


def saturated(u: np.ndarray, params: ACCParams) -> int:
    """Steps whose command is at u_min or u_max [-]."""
    u = np.asarray(u, dtype=float)
    return int(((u >= params.u_max - _BOUND_TOL) | (u <= params.u_min + _BOUND_TOL)).sum())


def vehicle_columns(vid: str, i: int, ctrl: Any, plant: Any) -> dict[str, Any]:
    """A vehicle row's configuration: id, index, its controller's and plant's columns."""
    from sumo_acc.batch.model import component_columns

    return {"vehicle": vid, "vehicle_index": i, **component_columns(ctrl, plant)}


def episode_summary(res: Any, params: ACCParams) -> dict[str, Any]:
    """The episode row: totals, collisions, saturation and string stability (N >= 2).

    Ratios (docs/platoons.md section 1): ``r_e`` the spacing-error L2 ratios of cars 2..N,
    ``r_v`` the speed-error L-infinity ratios, ``r_dv`` the speed-deviation ratios of cars
    1..N (the first follower included); ``string_stable`` when none of ``r_e``, ``r_v``
    exceeds 1.
    """
    from sumo_acc.string_stability import speed_deviation_ratios, string_stability

    s = dict(res.summary)
    for key in ("string_ratio_max", "string_worst_car", "string_stable"):
        s.pop(key, None)
    c = res.columns
    s["saturated_steps"] = sum(saturated(u, params) for u in c["u"])
    s["peak_e"] = np.abs(c["e"]).max(axis=1).tolist() if c["e"].size else []
    n, steps = c["e"].shape
    if n < 2 or steps < 2:
        return s
    e = np.vstack([np.full(steps, np.nan), c["e"]])
    v = np.vstack([c["v_lead"][0], c["v_ego"]])
    ss = string_stability(c["t"][0], e, v)
    s.update(
        r_e=ss.error_ratios.tolist(),
        r_v=ss.speed_ratios.tolist(),
        r_dv=speed_deviation_ratios(v).tolist(),
        r_e_max=float(ss.error_ratios.max()),
        r_v_max=float(ss.speed_ratios.max()),
        string_ratio_max=ss.largest,
        string_worst_car=ss.worst_car,
        string_stable=ss.stable,
    )
    return s


def trajectory_rows(res: Any) -> list[dict[str, Any]]:
    """The per-step log in long form: one row per (vehicle, step), ``vehicle`` first."""
    cols = res.columns
    names = list(cols)
    out = []
    for i, vid in enumerate(res.vehicles):
        per = [cols[c][i].tolist() for c in names]
        for k in range(len(per[0]) if per else 0):
            row: dict[str, Any] = {"vehicle": vid, "vehicle_index": i}
            row.update({c: per[j][k] for j, c in enumerate(names)})
            out.append(row)
    return out
