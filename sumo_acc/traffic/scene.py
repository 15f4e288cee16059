"""The SUMO scene: the :class:`~sumo_acc.scene.Scene` protocol over libsumo or traci.

Each control step (``ControlLoop.step``):

1. :meth:`SumoScene.observe` asks SUMO for the ego's leader within the sensor range
   (``vehicle.getLeader``). Whatever vehicle is the leader at that step *is* the leader: a cut-in
   simply changes it. SUMO's gap excludes the ego's ``minGap``; with minGap = d_0 (checked by
   :meth:`Scenario.check`) the bumper-to-bumper gap is SUMO's gap + d_0, so the paper's
   e = gap - d_0 - t_g v_i is SUMO's gap - t_g v_i (docs/formulation.md section 1).
2. :meth:`SumoScene.advance` writes the plant's ego motion back and steps SUMO. Ego and lead are
   driven externally with every SUMO check off (speed mode 0, lane-change mode 0). SUMO moves a
   vehicle by (new speed) x dt in a step (Euler), so the scene commands the *average* speed of the
   step, (s_{k+1} - s_k) / dt, which lands SUMO's ego exactly on the plant's position, then sets
   the reported speed and acceleration to the plant's (``vehicle.setPreviousSpeed``). SUMO's ego
   then equals the plant's integration to rounding every step (tested to 1 cm and 1e-6 m/s).
   The lead replays its cycle the same way: speeds at k dt are the linearly interpolated cycle,
   positions are the exact integral of that piecewise-linear speed.
3. Cut-ins are triggered, checked and recorded by :class:`~sumo_acc.traffic.cutins.CutIns`
   (``docs/traffic.md``, "Cut-ins").
4. Collisions are read from SUMO (``simulation.getCollisions``); teleports are off and
   ``collision.action`` is ``warn``, so SUMO never resolves one. A collision involving the ego
   (the controller's) ends the episode with the time and the vehicles involved; a collision
   between two SUMO-driven cars is a *background collision*: it is recorded (once per pair and
   contact) and the episode goes on, SUMO driving both cars on (``docs/traffic.md``,
   "Collisions").

**No leader in sensor range.** The sensor then reports a virtual leader at the edge of its range
(gap = ``sensorRange``) driving at the scenario's ``cruiseSpeed`` with zero acceleration and
vehicle id ``""``: the ACC state stays finite and a controller closes in at most at its input
limit until a real vehicle appears, the usual "virtual target" convention of ACC cruise mode.
With the ego's ``setSpeed`` param the observation also says that no leader is present and
carries the set speed, and the controllers run the ACC modes (docs/observation.md section 4);
the lead's ``leaveAt`` param makes it change to the next lane at that time. Without
``setSpeed`` (the default) the virtual-leader convention holds, so the route files written
before the modes give the results they gave.

Limits: ego and lead drive on one straight edge (a lane position is the road coordinate). Plants
never reverse (the standstill rule, ``docs/plants.md``): at rest under a braking command SUMO's ego
stands with v = 0 and a = 0 exactly as the plant's; a plant that moved backwards is a bug and
stops the episode.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState
from sumo_acc.scene import LeadView, StepEvents
from sumo_acc.traffic.cutins import CutIns
from sumo_acc.traffic.scenario import EGO_ID, LEAD_ID, Scenario, sumo_args
from sumo_acc.traffic.session import SessionBusyError, SumoSession

_NO_EVENTS = StepEvents()
# the gap SUMO's ACC model is given for "no leader" [m]: beyond its gap-control thresholds
_NO_LEADER_GAP = 1e5
# sumo-gui colours (RGBA) of the vehicles the loop drives; the same in replays (docs/traffic.md)
CONTROLLED_COLOURS = {EGO_ID: (255, 0, 0, 255), LEAD_ID: (0, 0, 255, 255)}


@dataclass(frozen=True)
class LeaderChange:
    """The ego's leader changed (a cut-in, a vehicle leaving the lane) at the start of step k."""

    k: int  # control step [-]
    t: float  # episode time [s]
    old: str
    new: str
    state: tuple[float, float, float]  # ACC state [e, e_v, a] right after the change


class SumoScene:
    """A scenario from a route file, run in SUMO (libsumo or traci; see the module docstring)."""

    def __init__(
        self,
        scenario: Scenario,
        seed: int = 0,
        session: SumoSession | None = None,
        sumo_options: Mapping[str, str] | None = None,
    ) -> None:
        """Run ``scenario`` with SUMO's ``seed``.

        ``session``: where SUMO runs (default: a new one, backend ``auto``, docs/traffic.md
        "Backends"); ``sumo_options``: the user's SUMO options, already checked by
        :func:`sumo_acc.traffic.options.check_options` ("SUMO options and outputs").
        """
        self.scenario = scenario
        self.seed = int(seed)
        self.session = session or SumoSession()
        self.sumo_options = dict(sumo_options or {})
        self.params = ACCParams()
        self._ls: Any = None
        self._k = 0
        self._ego = EgoState(0.0, 0.0, 0.0)
        self._lead_speeds: np.ndarray | None = None
        self._lead_v0 = 0.0
        self._view = LeadView(0.0, 0.0, 0.0, "")
        self._ego_min_gap = scenario.ego.vtype.min_gap
        self.leader_changes: list[LeaderChange] = []
        self.cutins: CutIns | None = None
        # the ego's leader at the start of each step k ('' = the virtual leader)
        self.leaders: list[str] = []
        # collisions between SUMO-driven cars: t [s], collider, victim, type, lane, pos [m]
        self.background_collisions: list[dict[str, Any]] = []
        self._contacts: set[tuple[str, str]] = set()  # background pairs in contact last step
        # wall time of SUMO's part of each step (advance, which also reads the leader) [s]
        self.step_s: list[float] = []
        # the driver's set speed [m/s] the loop puts in the observation; NaN: virtual leader
        self.set_speed = math.nan if scenario.set_speed is None else scenario.set_speed
        self._leave_step = -1  # control step at which the lead changes lane (-1: never)

    # -- Scene protocol ------------------------------------------------------------------------

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> EgoState:
        """Load the scenario; place ego and lead so the ACC state is ``x0`` at ego speed ``v0``."""
        sc = self.scenario
        self.params = p = params
        e0, ev0, a0 = (float(v) for v in x0)
        sc.check(p, (e0, ev0, a0), v0)
        v_lead = v0 + ev0
        self._lead_speeds = None if sc.lead_cycle is None else sc.lead_cycle.resample(p.dt)
        self._lead_v0 = v_lead
        self._dt = p.dt
        self._road_length = sc.road_length
        self._range = sc.sensor_range
        try:
            self._ls = ls = self.session.load(sumo_args(sc, p, self.seed, self.sumo_options))
            # Bound backend functions: the step runs every 0.1 s of simulated time, keep it lean.
            self._set_speed = ls.vehicle.setSpeed
            self._set_previous = ls.vehicle.setPreviousSpeed
            self._get_leader = ls.vehicle.getLeader
            self._sim_step = ls.simulationStep
            self._n_colliding = ls.simulation.getCollidingVehiclesNumber
            ls.simulationStep()  # inserts the vehicles departing at 0: this is episode time 0
        except (UserInputError, SessionBusyError):
            raise
        except Exception as exc:  # libsumo and traci raise their own types with SUMO's message
            msg = " ".join(str(exc).split())
            raise UserInputError(f"{sc.route_file}: SUMO refused the scenario: {msg}") from None
        present = set(ls.vehicle.getIDList())
        for vid in (EGO_ID, LEAD_ID):
            if vid not in present:
                raise UserInputError(
                    f"{sc.route_file}: SUMO did not insert vehicle {vid!r} at t = 0; give it "
                    f'insertionChecks="none" or free its departPos'
                )
        lane = sc.lane_id
        for vid in (EGO_ID, LEAD_ID):
            ls.vehicle.setSpeedMode(vid, 0)
            ls.vehicle.setLaneChangeMode(vid, 0)
        assert sc.ego.pos is not None
        ls.vehicle.moveTo(EGO_ID, lane, sc.ego.pos)
        ls.vehicle.setPreviousSpeed(EGO_ID, v0, a0)
        ls.vehicle.moveTo(LEAD_ID, lane, sc.lead_start((e0, ev0, a0), v0, p))
        # Accelerations read from SUMO are those of the last step; before t = 0 the lead held still.
        ls.vehicle.setPreviousSpeed(LEAD_ID, v_lead, 0.0)
        if self.session.gui:
            for vid, colour in CONTROLLED_COLOURS.items():
                ls.vehicle.setColor(vid, colour)
        self.cutins = CutIns(ls, sc, p)
        self.leader_changes = []
        self.background_collisions = []
        self._contacts = set()
        self.step_s = []
        self._k = 0
        self._ego = EgoState(float(sc.ego.pos), float(v0), a0)
        self._view = self._read_leader()
        self.leaders = [self._view.vehicle]
        self._leave_step = self._leave_step_of(sc, p)
        self._ego_max_speed = ls.vehicle.getMaxSpeed(EGO_ID)
        return self._ego

    def _leave_step_of(self, sc: Scenario, p: ACCParams) -> int:
        """The step of the lead's ``leaveAt`` (-1: none); the lane to its left must exist."""
        if sc.lead_leaves_at is None:
            return -1
        if sc.lane + 1 >= len(sc.network.edges[sc.edge]):
            raise UserInputError(
                f"{sc.where(sc.lead.line)}: leaveAt needs a lane left of {sc.lane_id} to leave to"
            )
        return round(sc.lead_leaves_at / p.dt)

    @property
    def handle(self) -> Any:
        """The running simulation's API (libsumo's module or a traci connection)."""
        return self._ls

    def observe(self) -> LeadView:
        """The ego's leader as its sensor sees it (read at the end of the last step)."""
        return self._view

    def advance(self, ego: EgoState) -> StepEvents:
        """Write the ego's motion, drive the lead and cut-ins, step SUMO, detect collisions."""
        t_start = time.perf_counter()
        k = self._k
        dt = self._dt
        if ego.s >= self._road_length:
            sc = self.scenario
            raise UserInputError(
                f"{sc.route_file}: the ego reached the end of lane {sc.lane_id} "
                f"({sc.road_length:.1f} m) at t = {(k + 1) * dt:.1f} s; "
                f"{sc.network.longer(sc.edge, 2.0 * sc.road_length)}"
            )
        step = ego.s - self._ego.s
        if step < 0.0 or ego.v < 0.0:
            raise RuntimeError(
                f"plant drove backwards at t = {(k + 1) * dt:.1f} s (step {step} m, v {ego.v} "
                "m/s); plants follow the standstill rule of docs/plants.md"
            )
        set_speed = self._set_speed
        if k == self._leave_step:  # the leader leaves the ego's lane (docs/observation.md 4)
            self._ls.vehicle.changeLane(LEAD_ID, self.scenario.lane + 1, 3.0)
        set_speed(EGO_ID, step / dt)
        speeds = self._lead_speeds
        if speeds is None:
            set_speed(LEAD_ID, self._lead_v0)
        else:
            set_speed(LEAD_ID, 0.5 * (speeds[k] + speeds[k + 1]))
        self._sim_step()
        self._set_previous(EGO_ID, ego.v, ego.a)
        if speeds is not None:
            self._set_previous(LEAD_ID, speeds[k + 1], (speeds[k + 1] - speeds[k]) / dt)
        self._k = k + 1
        self._ego = ego
        cutins = self.cutins
        if cutins is not None and cutins.active:
            cutins.step(self._k * dt, ego)
        events = self._collisions() if self._n_colliding() else _NO_EVENTS
        old = self._view.vehicle
        self._view = view = self._read_leader()
        self.leaders.append(view.vehicle)
        if view.vehicle != old:
            p = self.params
            state = (view.gap - p.d0 - p.t_g * ego.v, view.v - ego.v, ego.a)
            self.leader_changes.append(
                LeaderChange(self._k, self._k * dt, old, view.vehicle, state)
            )
            if cutins is not None and view.vehicle:
                cutins.led(view.vehicle, self._k * dt, state)
        self.step_s.append(time.perf_counter() - t_start)
        return events

    def close(self) -> None:
        """End the SUMO simulation."""
        self.session.close()

    def __enter__(self) -> SumoScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- helpers ---------------------------------------------------------------------------------

    def _read_leader(self) -> LeadView:
        rng = self._range
        vid, gap = self._get_leader(EGO_ID, rng) or ("", 0.0)
        if vid:
            gap += self._ego_min_gap
            if gap <= rng:
                vehicle = self._ls.vehicle
                return LeadView(gap, vehicle.getSpeed(vid), vehicle.getAcceleration(vid), vid)
        return LeadView(rng, self.scenario.cruise_speed, 0.0, "")

    def _collisions(self) -> StepEvents:
        """The ego's collisions as the step's event; background ones recorded (docs/traffic.md)."""
        cols = self._ls.simulation.getCollisions()
        t = self._k * self.params.dt
        mine = [c for c in cols if EGO_ID in (c.collider, c.victim)]
        contacts = set()
        for c in cols:
            pair = (c.collider, c.victim)
            if EGO_ID in pair or pair in contacts:
                continue
            contacts.add(pair)
            if pair not in self._contacts:  # a new contact, not the same one still overlapping
                self.background_collisions.append(
                    {
                        "t": t,
                        "collider": c.collider,
                        "victim": c.victim,
                        "type": c.type,
                        "lane": c.lane,
                        "pos": c.pos,
                    }
                )
        self._contacts = contacts
        if not mine:
            return _NO_EVENTS
        vehicles = tuple(dict.fromkeys(v for c in mine for v in (c.collider, c.victim)))
        detail = "; ".join(
            f"{c.collider} hit {c.victim} ({c.type}) on {c.lane} at {c.pos:.2f} m" for c in mine
        )
        return StepEvents(True, vehicles, f"collision at t = {t:.1f} s: {detail}", {"t": t})

    # -- for the SUMO ACC baseline and for tests -------------------------------------------------

    def follow_speed(self) -> tuple[float, float]:
        """SUMO's car-following model of the ego: (ego speed now, its speed after one step) [m/s].

        SUMO's own choice when it drives a vehicle: the model's ``vehicle.getFollowSpeed`` for the
        leader the sensor sees now (the virtual leader when none; the ``ACC`` model with
        tau = t_g in the shipped routes), capped by the ego's maximum and allowed speed. SUMO's
        gap argument excludes the ego's minGap (= d_0), as ``getLeader`` does. The acceleration
        bound is left to the controller: SUMO would brake beyond ``decel`` (up to
        ``emergencyDecel``), the study's controllers all stay within [u_min, u_max].
        """
        ls, view = self._ls, self._view
        v = self._ego.v
        vehicle = ls.vehicle
        decel = vehicle.getDecel(view.vehicle) if view.vehicle else vehicle.getDecel(EGO_ID)
        if math.isfinite(self.set_speed):
            return v, self._mode_follow_speed(v, decel)
        v_next = vehicle.getFollowSpeed(
            EGO_ID, max(v, 0.0), view.gap - self._ego_min_gap, view.v, decel, view.vehicle
        )
        cap = min(vehicle.getMaxSpeed(EGO_ID), vehicle.getAllowedSpeed(EGO_ID))
        return v, float(min(v_next, cap))

    def _mode_follow_speed(self, v: float, decel: float) -> float:
        """SUMO's ACC model with the set speed as its desired speed (docs/observation.md 4).

        The model switches modes itself: with no leader (a gap beyond any threshold) it runs its
        speed control toward the ego's maximum speed, which is the set speed for this call.
        """
        view, vehicle = self._view, self._ls.vehicle
        gap = view.gap - self._ego_min_gap if view.vehicle else _NO_LEADER_GAP
        vehicle.setMaxSpeed(EGO_ID, self.set_speed)
        try:
            v_next = vehicle.getFollowSpeed(EGO_ID, max(v, 0.0), gap, view.v, decel, view.vehicle)
        finally:
            vehicle.setMaxSpeed(EGO_ID, self._ego_max_speed)
        cap = min(self.set_speed, vehicle.getAllowedSpeed(EGO_ID))
        return float(min(v_next, cap))

    def sumo_ego(self) -> tuple[float, float, float]:
        """SUMO's own view of the ego: lane position [m], speed [m/s], acceleration [m/s^2]."""
        ls = self._ls
        return (
            ls.vehicle.getLanePosition(EGO_ID),
            ls.vehicle.getSpeed(EGO_ID),
            ls.vehicle.getAcceleration(EGO_ID),
        )

    def sumo_vehicle(self, vid: str) -> tuple[float, float, int]:
        """SUMO's lane position [m], speed [m/s] and lane index of vehicle ``vid``."""
        ls = self._ls
        return (
            ls.vehicle.getLanePosition(vid),
            ls.vehicle.getSpeed(vid),
            ls.vehicle.getLaneIndex(vid),
        )

    @property
    def time(self) -> float:
        """Episode time [s] (SUMO's clock minus the insertion step)."""
        return self._k * self.params.dt
