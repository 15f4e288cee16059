"""HighwayScene over real highway-env: equality with the COM scene, traffic, leaders, collisions."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from sumo_acc.controllers import Controller, controller_config, make_controller
from sumo_acc.errors import UserInputError
from sumo_acc.highway import HighwayScenario
from sumo_acc.highway.runner import highway_episode, highway_params
from sumo_acc.highway.scene import HighwayScene, ScriptedVehicle
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant, plant_config
from sumo_acc.plants.com import COMConfig
from sumo_acc.plants.prius.params import HFMConfig
from sumo_acc.scene import PointLeadScene, Scene

CONTROLLERS = ("linear", "mpc", "drl")


def lead_profile(n: int = 100) -> tuple[float, ...]:
    """A lead that speeds up, then brakes: one acceleration per 0.1 s step [m/s^2]."""
    t = np.arange(n) * 0.1
    return tuple(float(a) for a in 1.5 * np.sin(2 * np.pi * t / 8.0))


def com_episode(
    kind: str,
    profile: tuple[float, ...] | None,
    x0: tuple[float, float, float],
    v0: float,
    plant: str = "com",
    params: ACCParams | None = None,
) -> EpisodeResult:
    """The same controller behind ``PointLeadScene`` with the scripted acceleration."""
    p = params or ACCParams()
    ctrl = _controller(kind, p)
    with ControlLoop(PointLeadScene(profile), make_plant(plant_config(plant), p), p) as loop:
        return run_episode(ctrl, loop, np.array(x0), v0)


X0, V0 = (5.0, 2.0, 0.0), 20.0
PROFILE = lead_profile(100)
EMPTY = HighwayScenario(vehicles=0, lead_accel=PROFILE, duration_s=10.0)
DENSE = HighwayScenario(vehicles=12, density=2.0, duration_s=6.0)


def _controller(kind: str, p: ACCParams) -> Controller:
    fields = {"horizon": 2.0} if kind == "mpc" else {}
    return make_controller(controller_config(kind, **fields), p)


def test_is_a_scene() -> None:
    assert isinstance(HighwayScene(EMPTY), Scene)


@pytest.mark.parametrize("kind", CONTROLLERS)
def test_equals_com_scene_on_an_empty_road(kind: str) -> None:
    """Ego written back from the plant, lead scripted: highway-env = PointLeadScene to rounding."""
    p = highway_params(EMPTY)
    ref = com_episode(kind, PROFILE, X0, V0, params=p)
    res = highway_episode(_controller(kind, p), EMPTY, COMConfig(), X0, V0, p)
    assert res.summary["status"] == "ok" and res.summary["steps"] == 100
    assert res.summary["cost"] == pytest.approx(ref.summary["cost"], rel=1e-9)
    for col in ("gap", "e", "e_v", "u", "v_lead", "v_ego"):
        a = np.array([r[col] for r in res.rows])
        b = np.array([r[col] for r in ref.rows])
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9, err_msg=col)
    for key in ("ttc_min", "gap_min"):
        if key in ref.summary:
            assert res.summary[key] == pytest.approx(ref.summary[key], rel=1e-9, nan_ok=True)


def test_hfm_plant_and_substeps_change_nothing_but_rounding() -> None:
    """The HFM ego, and highway-env at 30 Hz (3 substeps), still match the COM scene."""
    fine = replace(EMPTY, simulation_frequency=30)
    p = highway_params(fine)
    ref = com_episode("linear", PROFILE, X0, V0, plant="hfm", params=p)
    res = highway_episode(_controller("linear", p), fine, HFMConfig(), X0, V0, p)
    assert res.summary["cost"] == pytest.approx(ref.summary["cost"], rel=1e-9)


def test_lead_cycle_is_the_sumo_replay_profile() -> None:
    """A cycle's lead = the COM lead with the cycle's per-step accelerations (diff of speeds)."""
    sc = HighwayScenario(vehicles=0, lead_cycle="hwfet", duration_s=30.0)
    p = highway_params(sc)
    profile = sc.lead_profile(p)
    assert profile is not None
    speeds = sc.cycle_speeds(p)
    assert speeds is not None
    np.testing.assert_allclose(speeds[0] + np.cumsum(profile) * p.dt, speeds[1:], atol=1e-9)
    res = highway_episode(_controller("linear", p), sc, COMConfig(), (0.0, 0.0, 0.0), None, p)
    ref = com_episode("linear", tuple(profile), (0.0, 0.0, 0.0), float(speeds[0]), params=p)
    assert res.summary["cost"] == pytest.approx(ref.summary["cost"], rel=1e-9)
    np.testing.assert_allclose([r["v_lead"] for r in res.rows], speeds[:300], atol=1e-9)


def _loop(sc: HighwayScenario, seed: int) -> tuple[HighwayScene, ControlLoop]:
    p = highway_params(sc)
    scene = HighwayScene(sc, seed=seed)
    return scene, ControlLoop(scene, make_plant(COMConfig(), p), p)


def test_ego_in_highway_env_is_the_plant_and_leader_is_nearest_ahead() -> None:
    """Every step: highway-env's ego centre = plant front - L/2; no car in the lane is nearer."""
    scene, loop = _loop(DENSE, seed=3)
    ctrl = _controller("linear", loop.params)
    loop.reset(np.array(X0), V0)
    for _ in range(loop.params.n_steps):
        loop.step(float(ctrl.act(loop.observe())))
        world = scene.world
        assert world is not None and world.road is not None
        ego = world.ego
        assert ego.position[0] + ego.LENGTH / 2 == pytest.approx(loop.ego.s, abs=1e-9)
        assert ego.speed == pytest.approx(loop.ego.v, abs=1e-12)
        view = scene.observe()
        in_lane = [
            v
            for v in world.road.vehicles
            if v is not ego
            and v.lane_index[2] == DENSE.ego_lane
            and v.position[0] >= ego.position[0]
        ]
        nearest = min((ego.lane_distance_to(v) - v.LENGTH for v in in_lane), default=np.inf)
        assert view.gap <= min(nearest, DENSE.sensor_range) + 1e-9
        if view.vehicle:
            assert view.vehicle in {scene.vehicle_id(v) for v in world.road.vehicles}
    loop.close()


def test_traffic_is_seeded() -> None:
    """Same seed: the same episode; another seed: other traffic (its start positions differ)."""
    p = highway_params(DENSE)
    ctrl = _controller("linear", p)
    a = highway_episode(ctrl, DENSE, COMConfig(), X0, V0, p, seed=7)
    b = highway_episode(ctrl, DENSE, COMConfig(), X0, V0, p, seed=7)
    assert a.rows == b.rows
    starts = []
    for seed in (7, 8):
        scene, loop = _loop(DENSE, seed)
        loop.reset(np.array(X0), V0)
        assert scene.world is not None and scene.world.road is not None
        starts.append(sorted(float(v.position[0]) for v in scene.world.road.vehicles))
        loop.close()
    assert starts[0] != starts[1]


def test_leader_ids_logged_and_changes_recorded() -> None:
    """The lead (IDM/MOBIL) leaves the lane: the log's leader column shows the change."""
    sc = HighwayScenario(vehicles=10, density=2.0, duration_s=10.0)
    found = False
    for seed in range(8):  # highway-env decides; some seeds give a lane change in 10 s
        res = highway_episode(
            _controller("linear", ACCParams()),
            sc,
            COMConfig(),
            (20.0, 5.0, 0.0),
            20.0,
            seed=seed,
        )
        leaders = [r["leader"] for r in res.rows]
        assert leaders[0] == "lead"
        changes = sum(x != y for x, y in zip(leaders[:-1], leaders[1:], strict=True))
        events = res.summary.get("leader_changes", [])
        # a change at the last step shows in the final state, after the last row
        assert len(events) in (changes, changes + 1)
        for ev in events:
            k = round(ev["t"] / 0.1)
            if k < len(leaders):
                assert (leaders[k - 1], leaders[k]) == (ev["from"], ev["to"])
        found = changes > 0
        if found:
            break
    assert found


def test_ego_collision_ends_the_episode() -> None:
    """Closing at 15 m/s from a 2.5 m gap: no controller within [-3, 2] m/s^2 stops in time."""
    sc = HighwayScenario(vehicles=0, lead_model="scripted", duration_s=5.0)
    res = highway_episode(
        _controller("linear", ACCParams()), sc, COMConfig(), (-20.0, -15.0, 0.0), 20.0
    )
    s = res.summary
    assert s["status"] == "collision" and s["collision_vehicles"] == ["ego", "lead"]
    assert s["steps"] < s["steps_planned"]
    assert s["impact_speed"] > 10.0


def test_background_collision_recorded_once_and_episode_goes_on() -> None:
    """Two traffic cars made to overlap: highway-env crashes them; the scene records the pair."""
    scene, loop = _loop(DENSE, seed=1)
    ctrl = _controller("linear", loop.params)
    loop.reset(np.array(X0), V0)
    world = scene.world
    assert world is not None and world.road is not None
    others = [v for v in world.road.vehicles if scene.vehicle_id(v).startswith("hw")]
    a, b = others[0], others[1]
    b.position = a.position.copy() + np.array([1.0, 0.0])
    b.heading = a.heading
    for _ in range(5):
        out = loop.step(float(ctrl.act(loop.observe())))
        assert not out.events.collision
    pairs = [tuple(c["vehicles"]) for c in scene.background_collisions]
    assert pairs == [tuple(sorted((scene.vehicle_id(a), scene.vehicle_id(b))))]
    loop.close()


def test_scripted_lead_never_reverses() -> None:
    """A braking profile longer than the speed lasts: the lead stops exactly and stays."""
    sc = HighwayScenario(vehicles=0, lead_accel=-3.0, duration_s=4.0)
    scene = HighwayScene(sc)
    p = replace(ACCParams(), episode_s=4.0)
    with pytest.raises(UserInputError, match="backwards"):
        scene.reset(np.array([50.0, -15.0, 0.0]), 20.0, p)
    lead = ScriptedVehicle(None, np.zeros(2), 1.0)
    lead.accel = -3.0
    lead.step(1.0)
    assert lead.speed == 0.0 and lead.position[0] == pytest.approx(1.0 / 6.0)
