"""Scenarios from SUMO route files: the ego, its lead, cut-ins and other traffic.

Three modules: :mod:`~sumo_acc.traffic.network` reads the network, :mod:`~sumo_acc.traffic.
routefile` the route file's elements, this one puts them together into a checked
:class:`Scenario` and the SUMO command line that runs it.

A scenario is an ordinary SUMO route file (``routes/*.rou.xml``): ``vType``, ``route``,
``vehicle`` and ``flow`` elements that ``sumo``/``sumo-gui`` read as they are. The study's extras
are SUMO ``<param>`` entries, which SUMO itself ignores:

On the ``ego`` vehicle:

- ``network`` (path): network file, relative to the route file; default
  ``../networks/highway.net.xml``.
- ``x0`` ("e e_v a" [m, m/s, m/s^2]): initial ACC state; default ``5 5 0``.
- ``sensorRange`` [m]: range of the ego's leader sensor; default 250.
- ``cruiseSpeed`` [m/s]: speed of the virtual leader when none is in range; default the lane's
  speed limit.
- ``duration`` [s]: episode length; default 20 (a lead cycle sets its own).
- ``setSpeed`` [m/s]: the driver's set speed; when given the controllers run the ACC modes
  (cruise without a leader in range, ``docs/observation.md`` section 4) instead of following
  the virtual leader, and the lead may start beyond the sensor range (an approach from cruise).

On the ``lead`` vehicle: ``cycle`` (name): the drive cycle it replays (``routes/cycles/<name>.csv``
or ``cycles/<name>.csv`` beside the route file); without it the lead keeps its initial speed.
``leaveAt`` [s]: the lead changes to the next lane to the left at this time (the leader leaving
the ego's lane, ``docs/observation.md`` section 4).

On any other vehicle: ``cutin.gapError`` [m]: cut into the ego's lane once this vehicle's gap
error to the ego (as if it led the ego) has reached this value; ``cutin.after`` [s]: not before
this time (default 0); a condition met earlier fires at ``after`` (``docs/traffic.md``,
"Cut-ins"). Other vehicles and flows are SUMO's to drive.

The checks made at load and before an episode starts are listed in ``routes/README.md``
("Checks"); each failure is a one-line :class:`~sumo_acc.errors.UserInputError`.

The vehicle with id ``ego`` is the controlled vehicle and ``lead`` its initial leader; both depart
at t = 0 on the same lane of one straight edge. The ego's ``departSpeed`` is the default initial
speed v0; the lead's initial position and speed follow from x0 and v0 (its ``departPos`` and
``departSpeed`` in the file only matter to ``sumo-gui``; tests keep them consistent).

Mapping onto the paper (docs/formulation.md section 1): SUMO positions are front bumpers, so the
paper's l_{i-1} - l_i - b_{i-1} is the lead's back minus the ego's front, b_{i-1} is the lead's
vType ``length``; the standstill distance d_0 is the ego's vType ``minGap`` (checked equal to
``ACCParams.d0``), so SUMO's own ``getLeader`` gap (which excludes the ego's minGap) is
gap - d_0 and the paper's e = getLeader gap - t_g v_i. The ego's vType ``tau`` is SUMO's ACC
time gap (used by the ``sumo-acc`` baseline), checked equal to ``ACCParams.t_g``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from sumo_acc.cycles import DriveCycle, find_cycle
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams, is_multiple, validate_state
from sumo_acc.traffic.network import Network, load_network
from sumo_acc.traffic.routefile import (
    DEFAULT_DURATION,
    DEFAULT_NETWORK,
    DEFAULT_SENSOR_RANGE,
    DEFAULT_X0,
    EGO_ID,
    LEAD_ID,
    CutIn,
    VehicleDef,
    VehicleType,
    check_edges,
    cutins_of,
    parse_float,
    resolve_route,
    vehicle_def,
    vehicle_types,
)
from sumo_acc.traffic.xmltree import parse

__all__ = [
    "EGO_ID",
    "LEAD_ID",
    "CutIn",
    "Scenario",
    "VehicleDef",
    "VehicleType",
    "load_scenario",
    "resolve_route",
    "sumo_args",
    "sumo_options",
]


@dataclass(frozen=True)
class Scenario:
    """A validated route file with its network."""

    route_file: Path
    network: Network
    edge: str  # the straight edge ego and lead drive on
    lane: int  # their lane index
    ego: VehicleDef
    lead: VehicleDef
    lead_cycle: DriveCycle | None
    cutins: tuple[CutIn, ...]
    x0: tuple[float, float, float]  # default initial ACC state [m, m/s, m/s^2]
    v0: float  # default ego initial speed [m/s]
    sensor_range: float  # [m]
    cruise_speed: float  # speed of the virtual leader when none is in range [m/s]
    duration: float  # episode length [s]
    vehicles: tuple[str, ...]  # ids of all vehicle elements
    lines: dict[str, int] = field(default_factory=dict)  # ego param -> its line, for messages
    set_speed: float | None = None  # the driver's set speed [m/s]; None: virtual leader
    lead_leaves_at: float | None = None  # the lead leaves the ego's lane at [s]

    @property
    def name(self) -> str:
        """File name without ``.rou.xml``."""
        return self.route_file.name.removesuffix(".xml").removesuffix(".rou")

    @property
    def road_length(self) -> float:
        """Length of the ego's road [m]: its lane, then every further edge of its route.

        A later edge counts with its shortest lane (the junctions between are left out), so on
        a route over several edges this is a lower bound of the distance SUMO can drive.
        """
        rest = sum(min(self.network.edges[e]) for e in self.ego.edges[1:])
        return self.network.edges[self.edge][self.lane] + rest

    @property
    def lane_id(self) -> str:
        """SUMO id of the ego's lane."""
        return f"{self.edge}_{self.lane}"

    def n_steps(self, dt: float) -> int:
        """Control steps in one episode."""
        return round(self.duration / dt)

    def where(self, node_line: int) -> str:
        """``file:line`` for messages."""
        return f"{self.route_file}:{node_line}"

    def lead_start(self, x0: tuple[float, float, float], v0: float, p: ACCParams) -> float:
        """Front position of the lead that gives gap error x0[0] at ego speed v0 [m]."""
        assert self.ego.pos is not None
        gap = x0[0] + p.d0 + p.t_g * v0
        return self.ego.pos + gap + self.lead.vtype.length

    @property
    def speed_limit(self) -> float:
        """Speed limit of the ego's lane [m/s]."""
        return self.network.speeds[self.edge][self.lane]

    def param_where(self, key: str) -> str:
        """``file:line`` of the ego's ``<param key>`` (the ego's line if it is not given)."""
        return self.where(self.lines.get(key, self.ego.line))

    def check(self, p: ACCParams, x0: tuple[float, float, float], v0: float) -> None:
        """Check the scenario against the problem parameters and the initial state.

        One-line errors (``routes/README.md``, "Checks"): the ego's minGap must be d_0 and its
        tau t_g; v0 >= 0 and the lead's speed v0 + e_v0 >= 0 (a lead cycle's first speed);
        a0 within [u_min, u_max]; the lead's start on the road, behind neither the ego
        nor the edge of the sensor range; ego and constant-speed lead within the lane's speed
        limit; and the lead (cycle or constant speed) on the road for the whole episode.
        """
        self._check_vtype(p)
        if not is_multiple(self.duration, p.dt):
            raise UserInputError(
                f"{self.route_file}: episode duration {self.duration} s is not a multiple of "
                f"dt {p.dt} s"
            )
        self._check_lead_speed(p, x0, v0)
        self._check_state(p, x0, v0)
        self._check_speeds(x0, v0)
        self._check_length(p, x0, v0)

    def _check_vtype(self, p: ACCParams) -> None:
        ego_t = self.ego.vtype
        if not math.isclose(ego_t.min_gap, p.d0, abs_tol=1e-9):
            raise UserInputError(
                f"{self.where(ego_t.line)}: ego vType {ego_t.id!r} minGap {ego_t.min_gap} m must "
                f"equal the standstill distance d0 = {p.d0} m"
            )
        if not math.isclose(ego_t.tau, p.t_g, abs_tol=1e-9):
            raise UserInputError(
                f"{self.where(ego_t.line)}: ego vType {ego_t.id!r} tau {ego_t.tau} s must equal "
                f"the time gap t_g = {p.t_g} s"
            )

    def _check_lead_speed(self, p: ACCParams, x0: tuple[float, float, float], v0: float) -> None:
        if not (math.isfinite(v0) and v0 >= 0):
            raise UserInputError(
                f"{self.route_file}: ego initial speed v0 must be >= 0 m/s, got {v0}"
            )
        v_lead = v0 + x0[1]
        if self.lead_cycle is None:
            if v_lead < 0:
                raise UserInputError(
                    f"{self.route_file}: lead speed v0 + e_v0 = {v_lead} m/s must be >= 0"
                )
            return
        first = float(self.lead_cycle.resample(p.dt)[0])
        if abs(v_lead - first) > 1e-9:
            raise UserInputError(
                f"{self.route_file}: the lead replays {self.lead_cycle.name!r} from "
                f"{first} m/s, so v0 + e_v0 must equal it (got {v0} + {x0[1]})"
            )
        if self.duration > self.lead_cycle.duration + 1e-9:
            raise UserInputError(f"{self.route_file}: episode longer than the lead's cycle")

    def _check_state(self, p: ACCParams, x0: tuple[float, float, float], v0: float) -> None:
        a0 = x0[2]
        if not p.u_min <= a0 <= p.u_max:
            raise UserInputError(
                f"{self.param_where('x0')}: x0 = {list(x0)}: initial acceleration a0 = {a0:g} "
                f"m/s^2 is outside the input range [u_min, u_max] = [{p.u_min:g}, {p.u_max:g}] "
                "(the powertrain lag cannot reach it)"
            )
        gap = x0[0] + p.d0 + p.t_g * v0
        if gap < 0:
            raise UserInputError(
                f"{self.route_file}: x0 = {list(x0)} with v0 = {v0} m/s means a gap of "
                f"{gap:.2f} m < 0 (the lead would overlap the ego); need e0 >= "
                f"{-(p.d0 + p.t_g * v0):.2f} m at this speed"
            )
        if gap > self.sensor_range and self.set_speed is None:
            raise UserInputError(
                f"{self.param_where('sensorRange')}: x0 = {list(x0)} with v0 = {v0} m/s puts "
                f"the lead {gap:.1f} m ahead, beyond sensorRange {self.sensor_range:g} m (the "
                f"controller would start on the virtual leader, not on x0); raise sensorRange "
                f"to >= {math.ceil(gap)} m or use e0 <= {self.sensor_range - gap + x0[0]:.1f} m"
            )
        start, length = self.lead_start(x0, v0, p), self.road_length
        if start > length:
            raise UserInputError(
                f"{self.where(self.lead.line)}: x0 = {list(x0)} with v0 = {v0} m/s puts the lead's "
                f"front at {start:.2f} m, outside lane {self.lane_id} (ego front at "
                f"{self.ego.pos} m, lane length {length:.2f} m)"
            )

    def _check_speeds(self, x0: tuple[float, float, float], v0: float) -> None:
        limit, fix = self.speed_limit, self.network.faster
        if v0 > limit + 1e-9:
            raise UserInputError(
                f"{self.where(self.ego.line)}: ego initial speed {v0:g} m/s is above the speed "
                f"limit {limit:g} m/s of lane {self.lane_id}; {fix(self.edge, v0)}"
            )
        if self.lead_cycle is None and v0 + x0[1] > limit + 1e-9:
            raise UserInputError(
                f"{self.where(self.lead.line)}: lead speed v0 + e_v0 = {v0 + x0[1]:g} m/s is "
                f"above the speed limit {limit:g} m/s of lane {self.lane_id}; "
                f"{fix(self.edge, v0 + x0[1])}"
            )

    def _check_length(self, p: ACCParams, x0: tuple[float, float, float], v0: float) -> None:
        start, length = self.lead_start(x0, v0, p), self.road_length
        if self.lead_cycle is not None:
            travel = self.lead_cycle.distance
            what = f"drive cycle {self.lead_cycle.name!r} ({self.lead_cycle.duration:g} s)"
        else:
            travel = max(v0 + x0[1], 0.0) * self.duration
            what = f"the constant-speed lead over {self.duration:g} s"
        if start + travel > length:
            raise UserInputError(
                f"{self.route_file}: {what} drives {travel / 1000:.2f} km from {start:.1f} m, "
                f"but lane {self.lane_id} of {self.network.path.name} is only "
                f"{length / 1000:.2f} km long; {self.network.longer(self.edge, start + travel)}"
            )


def load_scenario(route_file: str | Path, multi_edge: bool = False) -> Scenario:
    """Parse and validate a route file and its network (see the module docstring).

    ``multi_edge``: ego and lead may drive a route over several edges (the platoon scene,
    docs/traffic.md "Networks"); they still start on its first edge.
    """
    path = resolve_route(route_file)
    root = parse(path, "route file")
    if root.tag != "routes":
        raise UserInputError(
            f"{path}:{root.line}: expected a SUMO route file (<routes>), got <{root.tag}>"
        )
    vtypes = vehicle_types(root, path)
    routes = {
        n.attrib.get("id", ""): tuple(n.attrib.get("edges", "").split()) for n in root.iter("route")
    }
    vehicles = {n.attrib.get("id", ""): n for n in root.iter("vehicle")}
    for needed, role in ((EGO_ID, "the controlled vehicle"), (LEAD_ID, "the ego's initial leader")):
        if needed not in vehicles:
            found = ", ".join(repr(v) for v in vehicles) or "none"
            raise UserInputError(
                f"{path}: no vehicle with id {needed!r} ({role}); vehicles found: {found}"
            )
    ego = vehicle_def(vehicles[EGO_ID], path, routes, vtypes)
    lead = vehicle_def(vehicles[LEAD_ID], path, routes, vtypes)
    net_rel = ego.params.get("network", (DEFAULT_NETWORK, ego.line))[0]
    network = load_network(
        (path.parent / net_rel).resolve() if not Path(net_rel).is_absolute() else Path(net_rel)
    )
    check_edges(root, network, path)
    for veh in (ego, lead):
        _check_start(veh, network, path, multi_edge)
    if (lead.edges, lead.lane) != (ego.edges, ego.lane):
        raise UserInputError(f"{path}:{lead.line}: the lead must start on the ego's edge and lane")
    edge, lane = ego.edges[0], ego.lane
    x0, sensor, cruise = _ego_settings(ego, network.speeds[edge][lane], path)
    cycle, duration = _episode_length(ego, lead, path)
    if cycle is not None:
        _check_cycle_speed(cycle, network, edge, lane, f"{path}:{lead.params['cycle'][1]}")
    return Scenario(
        route_file=path,
        network=network,
        edge=edge,
        lane=lane,
        ego=ego,
        lead=lead,
        lead_cycle=cycle,
        cutins=cutins_of(vehicles, path),
        x0=x0,
        v0=float(ego.speed if ego.speed is not None else 0.0),
        sensor_range=sensor,
        cruise_speed=cruise,
        duration=duration,
        vehicles=tuple(vehicles),
        lines={key: line for key, (_, line) in ego.params.items()},
        set_speed=_optional(ego, "setSpeed", path),
        lead_leaves_at=_optional(lead, "leaveAt", path),
    )


def _optional(veh: VehicleDef, key: str, path: Path) -> float | None:
    """The vehicle's ``<param key>`` as a number >= 0 [m/s or s], or None when absent."""
    if key not in veh.params:
        return None
    text, line = veh.params[key]
    return parse_float(text, f"{path}:{line}", key, 0.0)


def _check_start(veh: VehicleDef, network: Network, path: Path, multi_edge: bool) -> None:
    """Ego and lead: one edge (or a route), departing at 0 on an existing lane, inside it."""
    w = f"{path}:{veh.line}"
    if not veh.edges or (len(veh.edges) != 1 and not multi_edge):
        raise UserInputError(
            f"{w}: vehicle {veh.id!r} must drive on one straight edge, its route has "
            f"{len(veh.edges)}"
        )
    try:
        depart = float(veh.depart)
    except ValueError:
        depart = math.nan
    if depart != 0.0:
        raise UserInputError(f"{w}: vehicle {veh.id!r} must depart at 0, got depart={veh.depart!r}")
    n_lanes = len(network.edges[veh.edges[0]])
    if not 0 <= veh.lane < n_lanes:
        raise UserInputError(
            f"{w}: vehicle {veh.id!r} departLane "
            f"{veh.lane if veh.lane >= 0 else 'non-numeric'} does not exist: edge "
            f"{veh.edges[0]!r} of {network.path.name} has lanes 0..{n_lanes - 1}"
        )
    length = network.edges[veh.edges[0]][veh.lane]
    if veh.pos is None or not veh.vtype.length <= veh.pos <= length:
        raise UserInputError(
            f"{w}: vehicle {veh.id!r} needs a departPos between its length "
            f"{veh.vtype.length} m and the lane length {length:.2f} m, got {veh.pos}"
        )


def _ego_settings(
    ego: VehicleDef, speed_limit: float, path: Path
) -> tuple[tuple[float, float, float], float, float]:
    """The ego's ``x0``, ``sensorRange`` [m] and ``cruiseSpeed`` [m/s] params, checked."""
    params = ego.params

    def where(key: str) -> str:
        return f"{path}:{params[key][1] if key in params else ego.line}"

    x0_text = params.get("x0", (" ".join(str(v) for v in DEFAULT_X0), ego.line))[0]
    try:
        x0 = tuple(float(v) for v in validate_state([float(t) for t in x0_text.split()]))
    except (ValueError, UserInputError):
        raise UserInputError(
            f"{where('x0')}: x0 must be three numbers 'e e_v a', got {x0_text!r}"
        ) from None
    text = params.get("sensorRange", (str(DEFAULT_SENSOR_RANGE), 0))[0]
    sensor = parse_float(text, where("sensorRange"), "sensorRange", 0.0)
    if sensor <= 0:
        raise UserInputError(f"{where('sensorRange')}: sensorRange must be > 0 m")
    text = params.get("cruiseSpeed", (str(speed_limit), 0))[0]
    cruise = parse_float(text, where("cruiseSpeed"), "cruiseSpeed", 0.0)
    return x0, sensor, cruise  # type: ignore[return-value]


def _episode_length(
    ego: VehicleDef, lead: VehicleDef, path: Path
) -> tuple[DriveCycle | None, float]:
    """The lead's drive cycle (if any) and the episode length [s]: the cycle's or ``duration``."""
    if "cycle" in lead.params:
        value, line = lead.params["cycle"]
        cycle = find_cycle(value, path.parent, f"{path}:{line}")
        return cycle, cycle.duration
    key = "duration"
    where = f"{path}:{ego.params[key][1] if key in ego.params else ego.line}"
    duration = parse_float(ego.params.get(key, (str(DEFAULT_DURATION), 0))[0], where, key, 0.0)
    if duration <= 0:
        raise UserInputError(f"{where}: duration must be > 0 s")
    return None, duration


def _check_cycle_speed(
    cycle: DriveCycle, network: Network, edge: str, lane: int, where: str
) -> None:
    """A lead cycle must keep to the lane's speed limit (routes/README.md, "Checks")."""
    limit = network.speeds[edge][lane]
    k = int(cycle.speed.argmax())
    if cycle.speed[k] > limit + 1e-9:
        raise UserInputError(
            f"{where}: drive cycle {cycle.name!r} reaches {cycle.speed[k]:.2f} m/s at "
            f"t = {cycle.time[k]:g} s, above the speed limit {limit:g} m/s of lane "
            f"{edge}_{lane} in {network.path.name}; {network.faster(edge, float(cycle.speed[k]))}"
        )


def sumo_options(p: ACCParams, seed: int = 0) -> dict[str, str]:
    """SUMO options of every run (also written into the shipped ``.sumocfg`` files).

    Teleports off, collisions only reported (the episode ends on them, SUMO resolves nothing),
    a collision means touching bumpers (mingap factor 0), and the step is the control step.
    SUMO's warnings stay on (``--quiet`` turns them off, ``docs/traffic.md``, "SUMO options").
    """
    return {
        "step-length": f"{p.dt:g}",
        "begin": "0",
        "seed": str(int(seed)),
        "time-to-teleport": "-1",
        "collision.action": "warn",
        "collision.mingap-factor": "0",
        "collision.check-junctions": "true",
        "no-step-log": "true",
    }


def sumo_args(
    scenario: Scenario, p: ACCParams, seed: int = 0, extra: Mapping[str, str] | None = None
) -> list[str]:
    """Command-line arguments (without the binary) to run ``scenario``.

    ``extra``: the user's SUMO options, checked by :mod:`sumo_acc.traffic.options` (they may
    replace a reporting default such as ``no-step-log``, never an option the loop depends on).
    """
    args = [
        "--net-file",
        str(scenario.network.path),
        "--route-files",
        str(scenario.route_file.resolve()),
    ]
    for key, value in {**sumo_options(p, seed), **(extra or {})}.items():
        args += [f"--{key}", value]
    return args
