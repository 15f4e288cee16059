"""The batch scenario kind ``com``: a point lead on an empty road (docs/experiments.md 4.1-4.4).

A ``kind = "com"`` table is a :class:`ComScenario`: ``grid`` (a name of
:data:`sumo_acc.params.GRIDS`) or ``x0`` (one state [e, e_v, a] or a list of them), ``v0`` (ego
initial speed [m/s], one value or a list; the lead starts at ``v0 + e_v``), and an optional
``lead_accel``: a constant lead acceleration [m/s^2] or one value per control step, or
``lead_brake = [t_start, decel]`` [s, m/s^2]: the lead brakes from t_start to standstill
(docs/safety.md section 5). ``stop_at_collision = true`` ends an episode at a negative gap and
records the impact speed (by default the COM only records the gap).
``lead_ou = {std = 0.5, tau = 2.0}``: a seeded Ornstein-Uhlenbeck lead acceleration (stationary
std [m/s^2], correlation time [s]; drawn from the episode seed, docs/mpc.md section "Robust
MPC"). ``acc_modes = {set_speed = 30, sensor_range = 150, leader_leaves_at = 10,
virtual_leader = false}``: the ACC modes (docs/observation.md section 4): the driver's set speed
[m/s], the sensor range [m] (default 150; a lead beyond it is not seen: an approach from
cruise), the time the lead leaves the lane [s] (optional) and whether the controllers keep the
virtual-leader convention instead (default false).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.batch.case import ScenarioCase, ScenarioKind, initial_states, scenario_config
from sumo_acc.controllers import Controller
from sumo_acc.disturbance import OUConfig
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import GRIDS, MAX_SPEED, STATE_BOUND, ACCParams
from sumo_acc.plants import make_plant
from sumo_acc.scene import LeadAccel, PointLeadScene
from sumo_acc.validation import number, numbers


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


def _lead_accel_value(value: Any, where: str) -> float | tuple[float, ...]:
    """``lead_accel``: one acceleration [m/s^2] or one per control step, bounded."""
    if isinstance(value, list):
        return tuple(numbers(value, where, "lead_accel", -STATE_BOUND[2], STATE_BOUND[2]))
    return number(value, where, "lead_accel", -STATE_BOUND[2], STATE_BOUND[2])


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


KIND = ScenarioKind(
    keys=frozenset(f.name for f in dataclasses.fields(ComScenario)),
    expand=_expand_com,
    episode=com_episode_fn,
)
