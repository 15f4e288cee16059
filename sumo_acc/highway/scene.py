"""The highway-env scene: the :class:`~sumo_acc.scene.Scene` protocol over highway-env.

Each control step (``ControlLoop.step``, docs/highway.md section 3):

1. :meth:`HighwayScene.observe` returns the ego's leader: the nearest vehicle ahead in the ego's
   lane by highway-env's own neighbour rule (``Road.neighbour_vehicles``), within the sensor
   range; else a virtual leader at the range, as in the SUMO scene. The leader's id is logged
   every step, so a cut-in shows as a leader change.
2. :meth:`HighwayScene.advance` writes the plant's ego motion into highway-env and steps its
   road ``substeps`` times (``simulation_frequency`` x dt, 1 by default: highway-env then runs
   at the control rate, 10 Hz). The ego is a :class:`PlantVehicle`: highway-env never decides
   its motion; its centre lands on the plant's position at every control instant (linearly in
   between when there are substeps). The other vehicles are highway-env's ``IDMVehicle``: IDM
   for speed, MOBIL for lane changes (their cut-ins are their own decisions).
3. The first leader is a :class:`ScriptedVehicle` replaying the scenario's acceleration profile
   (exactly: constant acceleration over each control step), or, without a profile (the default
   ``lead_model``), one more IDM/MOBIL vehicle keeping its initial speed as its target.
4. Collisions are highway-env's (rectangle overlap, ``Road.step``). One involving the ego ends
   the episode; one between two other vehicles is recorded as a background collision and the
   episode goes on (highway-env brakes crashed vehicles to a stop).

Coordinates: the ego's plant position ``s`` is its front bumper along the lane, highway-env's
positions are vehicle centres, so the centre is ``s - LENGTH / 2``; the bumper-to-bumper gap is
the centre distance minus the two half lengths.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from highway_env import utils as hw_utils
from highway_env.envs.highway_env import HighwayEnv
from highway_env.road.road import Road, RoadNetwork
from highway_env.vehicle.behavior import IDMVehicle
from highway_env.vehicle.kinematics import Vehicle

from sumo_acc.highway.config import HighwayScenario
from sumo_acc.params import MAX_SPEED, ACCParams
from sumo_acc.plants.base import EgoState
from sumo_acc.scene import NO_EVENTS, LeadView, StepEvents

EGO_ID, LEAD_ID = "ego", "lead"
MARGIN = 50.0  # road behind the last car placed [m]
BEHIND_SHARE = 1.0 / 3.0  # share of the traffic's expected stretch placed behind the ego [-]
CLEAR = 2.0  # free space kept around ego and lead when placing traffic [m]
EGO_COLOR, LEAD_COLOR = (50, 200, 0), (200, 200, 0)  # RGB, as highway-env colours its ego


class PlantVehicle(Vehicle):
    """The ego: moved to the plant's state, never by highway-env's models (docs/highway.md)."""

    def __init__(self, road: Road, position: Any, speed: float, target_speed: float) -> None:
        super().__init__(road, position, 0.0, speed)
        # MOBIL predicts a follower's reaction with IDM towards its target speed; without one
        # highway-env takes 0 m/s and no vehicle would ever change lanes in front of the ego
        self.target_speed = target_speed
        self._from = self._to = float(self.position[0])
        self._v_from = self._v_to = float(speed)
        self._n, self._i = 1, 1

    def act(self, action: dict | str | None = None) -> None:
        """No decision of its own: the controller and plant decide."""

    def plan(self, x_centre: float, v: float, a: float, n: int) -> None:
        """Reach centre ``x_centre`` [m] and speed ``v`` [m/s] after the next ``n`` substeps."""
        self._from, self._to = float(self.position[0]), x_centre
        self._v_from, self._v_to = self.speed, v
        self._n, self._i = n, 0
        self.action = {"steering": 0.0, "acceleration": a}

    def step(self, dt: float) -> None:
        """One highway-env substep along the plan (exact at the control instants)."""
        self._i += 1
        if self._i >= self._n:
            self.position[0], self.speed = self._to, self._v_to
        else:
            f = self._i / self._n
            self.position[0] = self._from + f * (self._to - self._from)
            self.speed = self._v_from + f * (self._v_to - self._v_from)
        self.impact = None  # highway-env's collision push never moves the plant's car
        self.on_state_update()


class ScriptedVehicle(Vehicle):
    """A lead replaying an acceleration profile exactly (constant over each control step)."""

    speed: float  # [m/s] (highway-env's attribute, untyped there)

    def __init__(self, road: Road, position: Any, speed: float) -> None:
        super().__init__(road, position, 0.0, speed)
        self.target_speed = speed
        self.accel = 0.0

    def act(self, action: dict | str | None = None) -> None:
        """The profile decides; the scene sets ``accel`` before each control step."""

    def step(self, dt: float) -> None:
        """Exact constant-acceleration motion over ``dt``, stopping at v = 0 (never reversing).

        Once crashed it brakes to a stop as highway-env's crashed vehicles do (a = -v per s).
        """
        v = float(self.speed)
        a = -v if self.crashed else self.accel
        if a < 0 and v + a * dt < 0:
            self.position[0] += v * v / (-2.0 * a)
            self.speed = 0.0
        else:
            self.position[0] += v * dt + 0.5 * a * dt * dt
            self.speed = v + a * dt
        self.action = {"steering": 0.0, "acceleration": a}
        self.target_speed = self.speed
        self.impact = None
        self.on_state_update()


@dataclass(frozen=True)
class Layout:
    """Where ego and lead start: what the world's ``_reset`` needs besides the config."""

    scenario: HighwayScenario
    ego_speed: float  # [m/s]
    gap: float  # bumper-to-bumper ego -> lead [m]
    lead_speed: float  # [m/s]
    ego_start: float  # ego front at t = 0 [m]
    behind: float  # the traffic chain starts this far behind the ego front [m]
    road_length: float  # [m]


def traffic_stretch(sc: HighwayScenario) -> float:
    """Expected road length highway-env's ``create_random`` chain fills with the traffic [m].

    Its spacing per car: (12 + v) exp(-5/40 lanes) / density at the mean initial speed
    v = 0.75 x the speed limit (``Vehicle.create_random``).
    """
    per_car = (12.0 + 0.75 * sc.speed_limit) * np.exp(-5.0 / 40.0 * sc.lanes) / sc.density
    return float(sc.vehicles * per_car)


def layout(sc: HighwayScenario, v0: float, gap: float, v_lead: float, duration: float) -> Layout:
    """Ego and lead for ``x0``; a third of the traffic behind the ego, the rest around and ahead."""
    behind = BEHIND_SHARE * traffic_stretch(sc)
    start = behind + MARGIN
    length = start + traffic_stretch(sc) + MAX_SPEED * duration + 2.0 * sc.sensor_range
    return Layout(sc, v0, gap, v_lead, start, behind, length)


class HighwayWorld(HighwayEnv):
    """highway-env's ``HighwayEnv`` as a container: its road, seeding and renderer.

    Never stepped through ``HighwayEnv.step`` (which would apply a meta-action to the ego): the
    scene moves the road itself. ``_reset`` builds the straight road and places ego, lead and
    traffic (:meth:`_place`).
    """

    def __init__(self, layout: Layout, config: dict[str, Any], render_mode: str | None) -> None:
        self.layout = layout  # before HighwayEnv.__init__, which resets (places) once
        super().__init__(config=config, render_mode=render_mode)

    def _create_road(self) -> None:
        lay = self.layout
        assert lay is not None
        sc = lay.scenario
        self.road = Road(
            network=RoadNetwork.straight_road_network(
                sc.lanes, length=lay.road_length, speed_limit=sc.speed_limit
            ),
            np_random=self.np_random,
            record_history=self.config["show_trajectories"],
        )

    def _create_vehicles(self) -> None:
        lay = self.layout
        assert lay is not None and self.road is not None
        self.ids: dict[int, str] = {}
        ego, lead = self._place(lay)
        self.controlled_vehicles = [ego]
        self.ego, self.lead = ego, lead

    def _place(self, lay: Layout) -> tuple[PlantVehicle, Vehicle]:
        """Traffic by highway-env's own ``create_random`` chain, then ego and lead in its gap."""
        road, sc = self.road, lay.scenario
        assert road is not None
        lane = road.network.get_lane(("0", "1", sc.ego_lane))
        half = Vehicle.LENGTH / 2
        x_ego = lay.ego_start - half
        x_lead = x_ego + lay.gap + Vehicle.LENGTH
        anchor = Vehicle(road, lane.position(lay.ego_start - lay.behind, 0.0), 0.0, 0.0)
        road.vehicles = [anchor]  # create_random places each car ahead of the last one
        for _ in range(sc.vehicles):
            v = IDMVehicle.create_random(road, spacing=1.0 / sc.density)
            v.randomize_behavior()
            road.vehicles.append(v)
        # the lead's IDM gap ahead kept free: the episode starts from x0, not from a placement jam
        ahead = IDMVehicle.DISTANCE_WANTED + IDMVehicle.TIME_WANTED * lay.lead_speed
        traffic = [v for v in road.vehicles[1:] if not _blocks(v, lane, x_ego, x_lead + ahead, sc)]
        ego = PlantVehicle(road, lane.position(x_ego, 0.0), lay.ego_speed, sc.speed_limit)
        ego.color = EGO_COLOR
        lead: Vehicle
        if not sc.scripted_lead:
            lead = IDMVehicle(road, lane.position(x_lead, 0.0), 0.0, lay.lead_speed)
            lead.target_speed = lay.lead_speed
        else:
            lead = ScriptedVehicle(road, lane.position(x_lead, 0.0), lay.lead_speed)
        lead.color = LEAD_COLOR
        road.vehicles = [ego, lead, *traffic]
        self.ids = {id(ego): EGO_ID, id(lead): LEAD_ID}
        self.ids.update({id(v): f"hw{i}" for i, v in enumerate(traffic)})
        return ego, lead


def _blocks(v: Vehicle, lane: Any, x_ego: float, x_end: float, sc: HighwayScenario) -> bool:
    """True for a car in the ego's lane between the ego's rear and ``x_end`` (centres) [m]."""
    if v.lane_index is None or v.lane_index[2] != sc.ego_lane:
        return False
    x = lane.local_coordinates(v.position)[0]
    reach = Vehicle.LENGTH + CLEAR
    return x_ego - reach < x < x_end + reach


class HighwayScene:
    """A highway-env road with an externally driven ego (see the module docstring)."""

    def __init__(
        self, scenario: HighwayScenario, seed: int = 0, render_mode: str | None = None
    ) -> None:
        self.scenario = scenario
        self.seed = int(seed)
        self.render_mode = render_mode
        self.params = ACCParams()
        self.world: HighwayWorld | None = None
        self._k = 0
        self._ego = EgoState(0.0, 0.0, 0.0)
        self._view = LeadView(0.0, 0.0, 0.0, "")
        self._profile: np.ndarray | None = None
        self._crashed: set[int] = set()
        self.leaders: list[str] = []  # the ego's leader at the start of each step k
        self.leader_changes: list[dict[str, Any]] = []  # t [s], from, to, state after
        self.background_collisions: list[dict[str, Any]] = []  # t [s], vehicles, lane, pos [m]
        self.step_s: list[float] = []  # wall time of highway-env's part of each step [s]

    # -- Scene protocol ------------------------------------------------------------------------

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> EgoState:
        """Build road and traffic (seeded by ``self.seed``); place ego and lead for ``x0``."""
        sc = self.scenario
        self.params = p = params
        e0, ev0, a0 = (float(v) for v in x0)
        sc.check(p, (e0, ev0, a0), v0)
        self._substeps = sc.substeps(p)
        self._profile = sc.lead_profile(p)
        lay = layout(sc, float(v0), e0 + p.d0 + p.t_g * v0, v0 + ev0, p.n_steps * p.dt)
        world = self._world()
        world.layout = lay
        world.reset(seed=self.seed)
        self._crashed = set()
        self.leader_changes, self.background_collisions, self.step_s = [], [], []
        self._k = 0
        self._ego = EgoState(lay.ego_start, float(v0), a0)
        world.ego.action = {"steering": 0.0, "acceleration": a0}
        self._view = self._read_leader()
        self.leaders = [self._view.vehicle]
        return self._ego

    def observe(self) -> LeadView:
        """The ego's leader as its sensor sees it (read at the end of the last step)."""
        return self._view

    def advance(self, ego: EgoState) -> StepEvents:
        """Write the ego's motion, script the lead, step highway-env, read collisions."""
        t_start = time.perf_counter()
        world = self.world
        assert world is not None and world.road is not None
        k, p = self._k, self.params
        if ego.s < self._ego.s or ego.v < 0.0:
            raise RuntimeError(
                f"plant drove backwards at t = {(k + 1) * p.dt:.1f} s (s {ego.s} m, v {ego.v} "
                "m/s); plants follow the standstill rule of docs/plants.md"
            )
        n = self._substeps
        world.ego.plan(ego.s - Vehicle.LENGTH / 2, ego.v, ego.a, n)
        lead = world.lead
        if isinstance(lead, ScriptedVehicle):
            prof = self._profile
            lead.accel = float(prof[k]) if prof is not None and k < len(prof) else 0.0
        road, h = world.road, p.dt / n
        for _ in range(n):
            road.act()
            road.step(h)
        world.time += p.dt
        self._k = k + 1
        self._ego = ego
        events = self._collisions()
        old = self._view.vehicle
        self._view = view = self._read_leader()
        self.leaders.append(view.vehicle)
        if view.vehicle != old:
            e = view.gap - p.d0 - p.t_g * ego.v
            change = {"t": self._k * p.dt, "from": old, "to": view.vehicle, "e": e}
            change.update({"e_v": view.v - ego.v, "a": ego.a})
            self.leader_changes.append(change)
        self.step_s.append(time.perf_counter() - t_start)
        return events

    def close(self) -> None:
        """Close highway-env's viewer (if any)."""
        if self.world is not None:
            self.world.close()
            self.world = None

    # -- helpers ---------------------------------------------------------------------------------

    def _world(self) -> HighwayWorld:
        if self.world is None:
            config = {
                "lanes_count": self.scenario.lanes,
                "vehicles_count": 0,  # our _place puts the traffic
                "simulation_frequency": self.scenario.simulation_frequency,
                "policy_frequency": self.scenario.simulation_frequency // self._substeps,
                "screen_width": 800,
                "screen_height": 200,
            }
            first = layout(self.scenario, 0.0, 10.0, 0.0, 0.0)
            self.world = HighwayWorld(first, config, self.render_mode)
        return self.world

    def vehicle_id(self, v: Vehicle) -> str:
        """The id the scene logs for highway-env vehicle ``v``."""
        assert self.world is not None
        return self.world.ids.get(id(v), "?")

    def _id_or_blank(self, v: Vehicle | None) -> str:
        return "" if v is None else self.vehicle_id(v)

    def _read_leader(self) -> LeadView:
        world = self.world
        assert world is not None and world.road is not None
        ego = world.ego
        front, _rear = world.road.neighbour_vehicles(ego, ego.lane_index)
        rng = self.scenario.sensor_range
        if front is not None:
            gap = ego.lane_distance_to(front) - 0.5 * (ego.LENGTH + front.LENGTH)
            if gap <= rng:
                a = float(front.action.get("acceleration", 0.0))
                return LeadView(float(gap), float(front.speed), a, self.vehicle_id(front))
        return LeadView(rng, self.scenario.speed_limit, 0.0, "")

    def _collisions(self) -> StepEvents:
        """The ego's collision as the step's event; background ones recorded (docs/highway.md)."""
        world = self.world
        assert world is not None and world.road is not None
        new = [v for v in world.road.vehicles if v.crashed and id(v) not in self._crashed]
        if not new:
            return NO_EVENTS
        self._crashed.update(id(v) for v in new)
        t = self._k * self.params.dt
        ego_hit: tuple[str, ...] | None = None
        seen: set[tuple[str, ...]] = set()
        for v in new:
            partner = self._partner(v)
            pair = tuple(sorted((self.vehicle_id(v), self._id_or_blank(partner))))
            if EGO_ID in pair:
                ego_hit = pair
            elif pair not in seen:  # a pair is recorded once
                seen.add(pair)
                lane = v.lane_index[2] if v.lane_index else -1
                self.background_collisions.append(
                    {"t": t, "vehicles": list(pair), "lane": lane, "pos": float(v.position[0])}
                )
        if ego_hit is None:
            return NO_EVENTS
        other = next((vid for vid in ego_hit if vid != EGO_ID), "")
        detail = f"collision at t = {t:.1f} s: ego and {other or 'an unknown vehicle'}"
        return StepEvents(True, (EGO_ID, other), detail, {"t": t})

    def _partner(self, v: Vehicle) -> Vehicle | None:
        """The vehicle ``v`` overlaps (the nearest one when it overlaps several)."""
        world = self.world
        assert world is not None and world.road is not None
        best, dist = None, np.inf
        for w in world.road.vehicles:
            if w is v:
                continue
            d = float(np.linalg.norm(w.position - v.position))
            if d < dist and d <= v.diagonal:
                hit = hw_utils.are_polygons_intersecting(
                    v.polygon(), w.polygon(), np.zeros(2), np.zeros(2)
                )[0]
                if hit:
                    best, dist = w, d
        return best

    # -- rendering -------------------------------------------------------------------------------

    def render(self) -> np.ndarray | None:
        """highway-env's picture of the road around the ego (``rgb_array``: H x W x 3 uint8)."""
        if self.world is None:
            return None
        return self.world.render()

    @property
    def time(self) -> float:
        """Episode time [s]."""
        return self._k * self.params.dt
