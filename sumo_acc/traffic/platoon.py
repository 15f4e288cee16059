"""N controlled vehicles from a route file, in SUMO: the platoon scene (docs/platoons.md 5.1).

A platoon route file is a scenario file (``routes/README.md``: ``ego``, ``lead``, their params)
in which more vehicles carry ``<param key="controller" value="NAME"/>``. Those are controlled
too: ``ego`` is the first (it may name its controller the same way), the others follow it in
its lane, ordered front to back by ``departPos``. Each follower may give its initial ACC state
relative to the car ahead as ``<param key="x0" value="e e_v a"/>`` (default 0 0 0, the
equilibrium); the scene places it there at t = 0 as it places the lead.

Every controlled vehicle is driven like the one ego of :class:`~sumo_acc.traffic.SumoScene`
(SUMO's checks off, the average speed of the step commanded, the plant's speed and
acceleration written back) and sees whatever SUMO reports as its leader within the sensor
range (a virtual leader at the range when none). SUMO is reached only through the session's
handle (:meth:`SumoSession.load`), so the session's backend applies.

The platoon may drive a route over several edges (it starts on the first; docs/traffic.md,
"Networks"). Every leader change and every collision between any two cars is logged
(:mod:`sumo_acc.traffic.platoon_events`); a collision of a controlled car ends the episode.
A lead with ``<param key="yield" value="true"/>`` keeps SUMO's safe-speed checks, so it brakes
for a car changing in front of it (docs/traffic.md, "Mixed traffic").
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import make_plant
from sumo_acc.plants.base import Plant
from sumo_acc.plants.com import COMConfig
from sumo_acc.platoon import PlatoonLoop, PlatoonResult, run_platoon
from sumo_acc.platoon.disturbance import LeadDisturbance, parse_disturbance
from sumo_acc.platoon.scene import Leaders, Motion
from sumo_acc.scene import NO_EVENTS, StepEvents
from sumo_acc.sensor import PERFECT, SensorConfig
from sumo_acc.traffic.options import check_options
from sumo_acc.traffic.platoon_events import Collision, LeaderChange, PlatoonEvents
from sumo_acc.traffic.runner import initial_speed, scenario_params
from sumo_acc.traffic.scenario import EGO_ID, LEAD_ID, Scenario, load_scenario, sumo_args
from sumo_acc.traffic.scene import CONTROLLED_COLOURS
from sumo_acc.traffic.session import SumoSession
from sumo_acc.traffic.xmltree import parse

CONTROLLER_PARAM = "controller"
PLANT_PARAM = "plant"
DISTURBANCE_PARAM = "disturbance"
YIELD_PARAM = "yield"  # on the lead: true = SUMO keeps it from running into cars cutting in
# SUMO's default speed mode (every safety check on): the yielding lead brakes for cut-ins
_SAFE_SPEED_MODE = 31


def _typed(text: str) -> Any:
    """A param's text as the TOML value it spells (bool, int, float), else the text."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            continue
    return text


def _component(
    params: dict[str, tuple[str, int]], role: str, default: str, where: str
) -> tuple[str, Any]:
    """``(kind, config)`` from ``role`` and ``role.FIELD`` params (config None: no fields given)."""
    from sumo_acc.controllers import CONTROLLERS
    from sumo_acc.plants import PLANTS

    registry = CONTROLLERS if role == CONTROLLER_PARAM else PLANTS
    kind = params.get(role, (default, 0))[0]
    prefix = role + "."
    data = {k[len(prefix) :]: _typed(v) for k, (v, _) in params.items() if k.startswith(prefix)}
    if not kind:
        if data:
            raise UserInputError(f"{where}: {prefix}* params need a {role} param naming the kind")
        return "", None
    registry.entry(kind, where)
    return kind, registry.load(kind, data, f"{where}: {role} {kind}")


def _lead_disturbance(sc: Scenario) -> tuple[Scenario, LeadDisturbance | None]:
    """The scenario with the lead's ``disturbance`` param turned into its speed schedule."""
    entry = sc.lead.params.get(DISTURBANCE_PARAM)
    if entry is None:
        return sc, None
    where = sc.where(entry[1])
    if sc.lead_cycle is not None:
        raise UserInputError(f"{where}: the lead has a cycle and a disturbance; give one")
    dist = parse_disturbance(entry[0], where)
    dt = ACCParams().dt
    cycle = dist.cycle(sc.v0 + sc.x0[1], dt, round(sc.duration / dt), name=dist.kind)
    top = float(cycle.speed.max())
    if top > sc.speed_limit + 1e-9:
        raise UserInputError(
            f"{where}: the disturbed lead reaches {top:g} m/s above the lane's speed limit "
            f"{sc.speed_limit:g} m/s; lower depth"
        )
    return dataclasses.replace(sc, lead_cycle=cycle), dist


@dataclass(frozen=True)
class PlatoonScenario:
    """A validated platoon route file: the ego/lead scenario plus the other controlled cars."""

    scenario: Scenario
    vehicles: tuple[str, ...]  # controlled vehicles, ego first, front to back
    controllers: tuple[str, ...]  # each one's controller name ('' = not named)
    x0: np.ndarray  # initial ACC states, row i relative to the car ahead, shape (N, 3)
    # each car's controller and plant configs ('' = the episode's default), from its params
    controller_configs: tuple[Any, ...] = ()
    plant_configs: tuple[Any, ...] = ()
    disturbance: LeadDisturbance | None = None  # the lead's scripted disturbance, if any
    lead_yields: bool = False  # the lead's ``yield`` param (docs/traffic.md, "Mixed traffic")


def _follower_x0(params: dict[str, tuple[str, int]], where: str) -> list[float]:
    text = params.get("x0", ("0 0 0", 0))[0]
    try:
        return [float(v) for v in validate_state([float(t) for t in text.split()])]
    except (ValueError, UserInputError):
        raise UserInputError(f"{where}: x0 must be three numbers 'e e_v a', got {text!r}") from None


def _check_between(sc: Scenario, others: list[Any], front: float, back: float) -> None:
    """Refuse a SUMO-driven car starting between two controlled ones.

    Each follower is placed relative to the controlled car ahead of it, so a human driver
    goes behind the last one.
    """
    for node in others:
        a = node.attrib
        if a.get("depart") != "0" or a.get("departLane", "0") != str(sc.lane):
            continue
        pos = float(a.get("departPos", "0"))
        if back < pos < front:
            raise UserInputError(
                f"{sc.where(node.line)}: SUMO-driven vehicle {a.get('id')!r} starts between "
                f"controlled cars (departPos {pos:g} m in ({back:g}, {front:g})); put it behind "
                "the last controlled car or give it a controller"
            )


def load_platoon(route_file: str | Path) -> PlatoonScenario:
    """Read a platoon route file (see the module docstring); one-line errors naming the line."""
    sc, disturbance = _lead_disturbance(load_scenario(route_file, multi_edge=True))
    nodes = parse(sc.route_file, "route file").iter("vehicle")
    ego_route = next(n.attrib.get("route", "") for n in nodes if n.attrib.get("id") == EGO_ID)
    found: list[tuple[Any, ...]] = []
    others = []
    for node in nodes:
        vid, params = node.attrib.get("id", ""), node.params()
        where = sc.where(node.line)
        if vid == LEAD_ID and CONTROLLER_PARAM in params:
            raise UserInputError(f"{where}: the lead is scripted, not controlled")
        if vid != EGO_ID and CONTROLLER_PARAM not in params:
            others.append(node)
            continue
        start = (node.attrib.get("departLane", "0"), node.attrib.get("depart", ""))
        if vid != EGO_ID and (
            start != (str(sc.lane), "0") or node.attrib.get("route") != ego_route
        ):
            raise UserInputError(
                f"{where}: controlled vehicle {vid!r} must depart at 0 on the ego's route "
                f"{ego_route!r} and lane {sc.lane}"
            )
        pos = float(node.attrib.get("departPos", "0"))
        name, ctrl = _component(params, CONTROLLER_PARAM, "", where)
        plant = _component(params, PLANT_PARAM, "", where)[1]
        x0 = list(sc.x0) if vid == EGO_ID else _follower_x0(params, where)
        found.append((-pos, vid, name, x0, ctrl, plant))
    found.sort(key=lambda f: (f[0], f[1]))
    if found[0][1] != EGO_ID:
        raise UserInputError(f"{sc.route_file}: controlled vehicle {found[0][1]!r} is ahead of ego")
    _check_between(sc, others, -found[0][0], -found[-1][0])
    yields = _lead_yields(sc)
    return PlatoonScenario(
        sc,
        tuple(f[1] for f in found),
        tuple(f[2] for f in found),
        np.array([f[3] for f in found]),
        tuple(f[4] for f in found),
        tuple(f[5] for f in found),
        disturbance,
        yields,
    )


def _lead_yields(sc: Scenario) -> bool:
    """The lead's ``yield`` param: ``true`` or ``false`` (default)."""
    text, line = sc.lead.params.get(YIELD_PARAM, ("false", sc.lead.line))
    value = _typed(text)
    if not isinstance(value, bool):
        raise UserInputError(
            f"{sc.where(line)}: lead param yield must be true or false, got {text!r}"
        )
    return value


class SumoPlatoonScene:
    """The :class:`~sumo_acc.platoon.PlatoonScene` of a platoon route file, in SUMO."""

    def __init__(
        self,
        platoon: PlatoonScenario,
        seed: int = 0,
        session: SumoSession | None = None,
        sumo_options: Mapping[str, str] | None = None,
    ) -> None:
        self.platoon = platoon
        self.sumo_options = dict(sumo_options or {})
        self.vehicles = platoon.vehicles
        self.seed = int(seed)
        self.session = session or SumoSession()
        self._index = {LEAD_ID: 0, **{v: i + 1 for i, v in enumerate(self.vehicles)}}
        self._ls: Any = None
        self._k = 0
        self._dt = 0.1
        n = len(self.vehicles)
        self._motion = Motion(np.zeros(n), np.zeros(n), np.zeros(n))
        self._leaders = Leaders(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, dtype=int))
        self._lead_speeds: np.ndarray | None = None
        self._lead_v0 = 0.0
        self._min_gap = np.zeros(n)
        self._ids: tuple[str, ...] = ("",) * n  # the leaders' ids now ('' = virtual)
        self.leaders: list[tuple[str, ...]] = []  # the leaders' ids at the start of each step
        self.events = PlatoonEvents(self.vehicles)  # leader changes and collisions

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> Motion:
        """Load SUMO and place every controlled car and the lead so the states are ``x0``."""
        sc = self.platoon.scenario
        x0 = np.asarray(x0, dtype=float).reshape(len(self.vehicles), 3)
        sc.check(params, (float(x0[0, 0]), float(x0[0, 1]), float(x0[0, 2])), v0)
        self._dt, self._k, self._params = params.dt, 0, params
        self._ls = ls = self.session.load(sumo_args(sc, params, self.seed, self.sumo_options))
        ls.simulationStep()  # inserts the vehicles departing at 0: episode time 0
        missing = set(self.vehicles) | {LEAD_ID}
        missing -= set(ls.vehicle.getIDList())
        if missing:
            raise UserInputError(
                f"{sc.route_file}: SUMO did not insert {sorted(missing)} at t = 0; give them "
                'insertionChecks="none" or free their departPos'
            )
        s, v = self._place(x0, float(v0), params)
        self._lead_speeds = None if sc.lead_cycle is None else sc.lead_cycle.resample(params.dt)
        self._lead_v0 = v[0] + x0[0, 1]
        lead = (float(x0[0, 0]), float(x0[0, 1]), float(x0[0, 2]))
        self._drive(LEAD_ID, sc.lead_start(lead, float(v0), params), self._lead_v0, 0.0)
        if self.platoon.lead_yields:
            ls.vehicle.setSpeedMode(LEAD_ID, _SAFE_SPEED_MODE)
        if self.session.gui:
            for vid in (LEAD_ID, *self.vehicles):
                ls.vehicle.setColor(vid, CONTROLLED_COLOURS.get(vid, CONTROLLED_COLOURS[EGO_ID]))
        self._motion = Motion(s, v, x0[:, 2].copy())
        self._leaders = self._read_leaders()
        self.leaders = [self._ids]
        self.events = PlatoonEvents(self.vehicles)
        return self._motion

    def _place(self, x0: np.ndarray, v0: float, p: ACCParams) -> tuple[np.ndarray, np.ndarray]:
        """Positions [m] and speeds [m/s] of the controlled cars; each one set in SUMO."""
        sc, vehicle = self.platoon.scenario, self._ls.vehicle
        n = len(self.vehicles)
        s, v = np.empty(n), np.empty(n)
        assert sc.ego.pos is not None
        s[0], v[0] = sc.ego.pos, v0
        self._min_gap = np.array([vehicle.getMinGap(vid) for vid in self.vehicles])
        lengths = [vehicle.getLength(vid) for vid in self.vehicles]
        for i, vid in enumerate(self.vehicles):
            if abs(self._min_gap[i] - p.d0) > 1e-9:
                raise UserInputError(
                    f"{sc.route_file}: controlled vehicle {vid!r} needs minGap = d0 = {p.d0:g} m "
                    f"in its vType, got {self._min_gap[i]:g}"
                )
            if i:
                v[i] = v[i - 1] - x0[i, 1]
                s[i] = s[i - 1] - lengths[i - 1] - (x0[i, 0] + p.d0 + p.t_g * v[i])
            if s[i] - lengths[i] < 0 or v[i] < 0:
                raise UserInputError(
                    f"{sc.route_file}: x0 puts {vid!r} at {s[i]:.1f} m, speed {v[i]:.2f} m/s; "
                    "move the platoon's departPos forward or lower its gaps"
                )
            self._drive(vid, float(s[i]), float(v[i]), float(x0[i, 2]))
        return s, v

    def _drive(self, vid: str, pos: float, v: float, a: float) -> None:
        vehicle = self._ls.vehicle
        vehicle.setSpeedMode(vid, 0)
        vehicle.setLaneChangeMode(vid, 0)
        vehicle.moveTo(vid, self.platoon.scenario.lane_id, pos)
        vehicle.setPreviousSpeed(vid, v, a)

    def _read_leaders(self) -> Leaders:
        sc, vehicle = self.platoon.scenario, self._ls.vehicle
        rng = sc.sensor_range
        n = len(self.vehicles)
        gap, v, a = np.full(n, rng), np.full(n, sc.cruise_speed), np.zeros(n)
        sender = np.full(n, -1)
        ids = [""] * n
        for i, vid in enumerate(self.vehicles):
            lid, g = vehicle.getLeader(vid, rng) or ("", 0.0)
            if lid and g + self._min_gap[i] <= rng:
                gap[i], v[i], a[i] = (
                    g + self._min_gap[i],
                    vehicle.getSpeed(lid),
                    vehicle.getAcceleration(lid),
                )
                sender[i], ids[i] = self._index.get(lid, -1), lid
        self._ids = tuple(ids)
        return Leaders(gap, v, a, sender)

    def observe(self) -> Leaders:
        """Each controlled vehicle's leader (read at the end of the last step)."""
        return self._leaders

    def lead_accel(self) -> float:
        """The lead's acceleration over this step [m/s^2] (its cycle's, or 0).

        A yielding lead broadcasts its acceleration of the last step, as SUMO drove it.
        """
        if self.platoon.lead_yields:
            return float(self._ls.vehicle.getAcceleration(LEAD_ID))
        speeds = self._lead_speeds
        if speeds is None:
            return 0.0
        return float((speeds[self._k + 1] - speeds[self._k]) / self._dt)

    def advance(self, motion: Motion) -> StepEvents:
        """Write every controlled car's motion, drive the lead, step SUMO, detect collisions."""
        ls, dt, k = self._ls, self._dt, self._k
        sc = self.platoon.scenario
        step = motion.s - self._motion.s
        if np.any(step < 0) or np.any(motion.v < 0):
            raise RuntimeError(f"a plant drove backwards at t = {(k + 1) * dt:.1f} s")
        if np.any(motion.s >= sc.road_length):
            raise UserInputError(
                f"{sc.route_file}: a controlled car reached the end of lane {sc.lane_id} "
                f"({sc.road_length:.1f} m) at t = {(k + 1) * dt:.1f} s"
            )
        vehicle = ls.vehicle
        for vid, speed in zip(self.vehicles, (step / dt).tolist(), strict=True):
            vehicle.setSpeed(vid, speed)
        speeds = self._lead_speeds
        vehicle.setSpeed(
            LEAD_ID, self._lead_v0 if speeds is None else 0.5 * (speeds[k] + speeds[k + 1])
        )
        ls.simulationStep()
        for vid, v, a in zip(self.vehicles, motion.v.tolist(), motion.a.tolist(), strict=True):
            vehicle.setPreviousSpeed(vid, v, a)
        if speeds is not None and not self.platoon.lead_yields:
            vehicle.setPreviousSpeed(LEAD_ID, speeds[k + 1], (speeds[k + 1] - speeds[k]) / dt)
        self._k, self._motion = k + 1, motion
        events = self._collisions() if ls.simulation.getCollidingVehiclesNumber() else NO_EVENTS
        old_ids, old_gap = self._ids, self._leaders.gap
        self._leaders = self._read_leaders()
        self.leaders.append(self._ids)
        if old_ids != self._ids:
            gaps = (old_gap, self._leaders.gap)
            self.events.leaders(self._k, self._k * dt, old_ids, self._ids, gaps)
        return events

    def _collisions(self) -> StepEvents:
        """Every collision logged; one of a controlled car ends the episode (collider first)."""
        t = self._k * self._dt
        mine = self.events.contacts(self._ls.simulation.getCollisions(), t)
        if not mine:
            return NO_EVENTS
        c = mine[0]
        return StepEvents(
            True,
            (c.collider, c.victim),
            f"collision at t = {t:.1f} s: {c.collider} hit {c.victim} ({c.kind}, {c.fault} fault)",
        )

    def follow_speed(self, i: int) -> tuple[float, float]:
        """SUMO's car-following model for controlled vehicle ``i``: (speed now, next) [m/s]."""
        vehicle, vid = self._ls.vehicle, self.vehicles[i]
        lead = self._leaders
        lid = self._ids[i]
        v = float(self._motion.v[i])
        decel = vehicle.getDecel(lid) if lid else vehicle.getDecel(vid)
        v_next = vehicle.getFollowSpeed(
            vid, v, lead.gap[i] - self._min_gap[i], lead.v[i], decel, lid
        )
        cap = min(vehicle.getMaxSpeed(vid), vehicle.getAllowedSpeed(vid))
        return v, float(min(v_next, cap))

    def close(self) -> None:
        """End the SUMO simulation."""
        self.session.close()


def route_controllers(
    platoon: PlatoonScenario, default: str, params: ACCParams
) -> list[Controller]:
    """One controller per car from the route file's params.

    DRL cars of one config share an actor (called once for all of them, ``act_batch``).
    """
    from sumo_acc.controllers import CONTROLLERS, make_controller

    shared: dict[Any, Controller] = {}
    out = []
    configs = platoon.controller_configs or (None,) * len(platoon.vehicles)
    for name, config in zip(platoon.controllers, configs, strict=True):
        config = config if config is not None else CONTROLLERS.config_class(name or default)()
        if CONTROLLERS.kind_of(config) == "drl":
            out.append(shared.setdefault(config, make_controller(config, params)))
        else:
            out.append(make_controller(config, params))
    return out


def route_plants(platoon: PlatoonScenario, default: Any, params: ACCParams) -> list[Plant]:
    """Each car's plant from its ``plant`` params, ``default`` (a plant config) otherwise."""
    configs = platoon.plant_configs or (None,) * len(platoon.vehicles)
    return [make_plant(default if c is None else c, params) for c in configs]


def sumo_platoon_episode(
    route: str | Path | PlatoonScenario,
    controllers: Sequence[Controller] | None = None,
    plant: Any = None,
    params: ACCParams | None = None,
    seed: int = 0,
    sensor: SensorConfig = PERFECT,
    default_controller: str = "mpc",
    sumo_options: Mapping[str, str] | None = None,
) -> SumoPlatoonResult:
    """Run the platoon of ``route`` for the scenario's length (docs/platoons.md section 5.1).

    ``controllers`` (one per controlled vehicle, in :attr:`PlatoonScenario.vehicles` order)
    default to the route file's ``controller`` params (``default_controller`` where a vehicle
    names none); every car gets its own ``plant`` (default: its ``plant`` params, else the
    COM). ``seed`` is SUMO's seed too. ``sumo_options``: SUMO's own options and outputs
    (``fcd-output`` ...), checked as for ``sumo-acc sumo --sumo-option`` (docs/traffic.md,
    "SUMO options and outputs"). The result carries every leader change and collision
    (:class:`SumoPlatoonResult`); the summaries their counts (docs/traffic.md, "Platoons in
    traffic").
    """
    platoon = route if isinstance(route, PlatoonScenario) else load_platoon(route)
    sc = platoon.scenario
    p = scenario_params(sc, params)
    ctrls = (
        list(controllers)
        if controllers is not None
        else route_controllers(platoon, default_controller, p)
    )
    options = check_options(sumo_options, "sumo_platoon_episode sumo_options")
    scene = SumoPlatoonScene(platoon, seed=seed, sumo_options=options)
    for i, ctrl in enumerate(ctrls):
        bind = getattr(ctrl, "bind_follow_speed", None)
        if bind is not None:
            bind(functools.partial(scene.follow_speed, i))
    plants = (
        [make_plant(plant, p) for _ in ctrls]
        if plant is not None
        else route_plants(platoon, COMConfig(), p)
    )
    v0 = initial_speed(sc, platoon.x0[0])
    with PlatoonLoop(scene, ctrls, plants, p, sensor) as loop:
        res = run_platoon(loop, platoon.x0, v0, n_steps=sc.n_steps(p.dt), seed=seed)
    res.summary["scenario"] = sc.name
    res.summary["seed"] = int(seed)
    if platoon.disturbance is not None:
        res.summary["disturbance"] = platoon.disturbance.describe()
    return with_events(res, scene.events, p.dt)


@dataclass
class SumoPlatoonResult(PlatoonResult):
    """A SUMO platoon's :class:`PlatoonResult` with its event logs (docs/traffic.md).

    ``leader_log``: every leader change of every controlled car, in time order;
    ``collisions``: every collision SUMO reported, attributed (:class:`Collision`). Their counts
    are in the summaries (``leader_changes``, ``collisions_at_fault``, ...).
    """

    leader_log: tuple[LeaderChange, ...] = ()
    collisions: tuple[Collision, ...] = ()

    def leader_changes(self, vehicle: str) -> list[LeaderChange]:
        """``vehicle``'s leader changes in time order."""
        return [c for c in self.leader_log if c.vehicle == vehicle]


def with_events(res: PlatoonResult, events: PlatoonEvents, dt: float) -> SumoPlatoonResult:
    """``res`` with the scene's event logs and their counts in the summaries."""
    for vid in res.vehicles:
        res.summaries[vid].update(events.vehicle_summary(vid))
    res.summary.update(events.episode_summary(res.summary["steps"] * dt))
    base = {f.name: getattr(res, f.name) for f in dataclasses.fields(PlatoonResult)}
    return SumoPlatoonResult(
        **base, leader_log=tuple(events.leader_changes), collisions=tuple(events.collisions)
    )


__all__ = [
    "CONTROLLER_PARAM",
    "PlatoonScenario",
    "SumoPlatoonResult",
    "SumoPlatoonScene",
    "load_platoon",
    "route_controllers",
    "route_plants",
    "sumo_platoon_episode",
    "with_events",
]
