"""The SUMO scene in the one control loop: write-back, lead replay, leaders, collisions.

Real SUMO through libsumo; each test closes its simulation (one per process).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sumo_acc.controllers import MPC, SumoBuiltinACC
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants import PLANTS, make_plant, plant_config
from sumo_acc.plants.com import COMConfig
from sumo_acc.traffic import SumoScene, load_scenario, sumo_episode
from sumo_acc.traffic.runner import bind_scene, initial_speed, scenario_params

from .conftest import ROUTES, Scripted, route_text, write_cycle_route, write_route

P = ACCParams()


COM = COMConfig()


def _loop(route: Path | str, plant: Any = COM, seed: int = 0) -> ControlLoop:
    sc = load_scenario(route)
    p = scenario_params(sc, P)
    return ControlLoop(SumoScene(sc, seed=seed), make_plant(plant, p), p)


WRITE_BACK_PLANTS = [COMConfig(delay=0.2), COMConfig(delay=0.15)] + [
    plant_config(kind) for kind in sorted(PLANTS)
]


@pytest.mark.parametrize(
    "plant",
    WRITE_BACK_PLANTS,
    ids=[f"{PLANTS.kind_of(p)}-delay{p.delay}" for p in WRITE_BACK_PLANTS],
)
def test_sumo_ego_matches_the_plant_every_step(plant: Any) -> None:
    """SUMO's ego position and speed equal the plant's integration to 1 cm and 1e-6 m/s."""
    t = np.arange(200) * P.dt
    u = -0.5 + 2.0 * np.sin(2 * np.pi * t / 4.0)  # [m/s^2], within [-3, 2] once clipped
    u = np.clip(u, P.u_min, P.u_max)
    with _loop(ROUTES / "constant.rou.xml", plant) as loop:
        loop.reset([5.0, 5.0, 0.0], 20.0)
        scene = loop.scene
        worst_s = worst_v = 0.0
        for k in range(200):
            loop.step(float(u[k]))
            s, v, a = scene.sumo_ego()
            assert loop.ego.v > 0
            worst_s = max(worst_s, abs(s - loop.ego.s))
            worst_v = max(worst_v, abs(v - loop.ego.v))
            assert abs(s - loop.ego.s) < 0.01 and abs(v - loop.ego.v) < 1e-6, k
            assert a == pytest.approx(loop.ego.a, abs=1e-9)
        assert worst_s < 1e-9 and worst_v < 1e-9  # in fact equal to rounding


@pytest.mark.parametrize("name", ["hwfet", "ftp75", "us06"])
def test_lead_replays_its_cycle_exactly_and_the_cycle_completes(name: str) -> None:
    sc = load_scenario(ROUTES / f"{name}.rou.xml")
    p = scenario_params(sc, P)
    speeds = sc.lead_cycle.resample(p.dt)
    dist = np.concatenate([[0.0], np.cumsum(0.5 * (speeds[1:] + speeds[:-1]) * p.dt)])
    ctrl = SumoBuiltinACC(p)
    with ControlLoop(SumoScene(sc), make_plant(COMConfig(), p), p) as loop:
        bind_scene(ctrl, loop.scene)
        loop.reset(sc.x0, sc.v0)
        s0 = loop.scene.sumo_vehicle("lead")[0]
        n = sc.n_steps(p.dt)
        assert n == len(speeds) - 1 == round(sc.lead_cycle.duration / p.dt)
        err_v = err_s = 0.0
        for k in range(n):
            out = loop.step(ctrl.act(loop.observe()))
            assert not out.events.collision, out.events.detail
            s, v, _ = loop.scene.sumo_vehicle("lead")
            err_v = max(err_v, abs(v - speeds[k + 1]))
            err_s = max(err_s, abs(s - s0 - dist[k + 1]))
        assert err_v < 1e-9 and err_s < 1e-6
        assert loop.scene.time == pytest.approx(sc.lead_cycle.duration)


def test_consistency_with_the_pure_com_episode_mpc() -> None:
    """Constant-speed lead, COM plant, MPC h = 5 s: SUMO cost = pure-COM cost within 0.1 %."""
    mpc = MPC(P, horizon=5.0)
    x0 = [5.0, 5.0, 0.0]
    sumo = sumo_episode(mpc, ROUTES / "constant.rou.xml", COMConfig(), x0, 20.0)
    com = com_episode(mpc, x0, COMConfig(), v0=20.0)
    assert sumo.summary["status"] == "ok" and sumo.summary["steps"] == com.summary["steps"] == 200
    rel = abs(sumo.summary["cost"] - com.summary["cost"]) / com.summary["cost"]
    assert rel < 1e-3
    np.testing.assert_allclose(sumo.trajectory["e"], com.trajectory["e"], atol=1e-8)


@pytest.mark.parametrize(
    "plant",
    [COMConfig(delay=0.2), *(plant_config(k) for k in sorted(PLANTS) if k != "com")],
    ids=lambda p: f"{PLANTS.kind_of(p)}-delay{p.delay}",
)
def test_consistency_with_other_plants_scripted_commands(plant: Any) -> None:
    """Same check with a delayed COM or the HFM and a fixed command sequence (no solver)."""
    u = list(-0.4 + 0.6 * np.sin(np.arange(200) * 0.07))  # [m/s^2], the ego falls back: no contact
    x0 = [2.0, -1.0, 0.5]
    sumo = sumo_episode(Scripted(u), ROUTES / "constant.rou.xml", plant, x0, 20.0)
    com = com_episode(Scripted(u), x0, plant, v0=20.0)
    assert sumo.summary["status"] == "ok" and sumo.summary["steps"] == 200
    assert sumo.summary["cost"] == pytest.approx(com.summary["cost"], rel=1e-9)


@pytest.mark.parametrize("controller", ["mpc", "sumo-acc"])
def test_cut_in_leaves_the_cut_in_range_and_is_survived(controller: str) -> None:
    ctrl = MPC(P, horizon=5.0) if controller == "mpc" else SumoBuiltinACC(P)
    res = sumo_episode(ctrl, ROUTES / "cutin.rou.xml")
    s = res.summary
    assert s["status"] == "ok" and not s["collision"] and s["steps"] == 200
    (change,) = s["leader_changes"]
    assert (change["from"], change["to"]) == ("lead", "cutter")
    assert -20.0 <= s["cutin_e"] <= -10.0
    # The logged state right after the change is the one the controller saw.
    k = round(s["cutin_t"] / P.dt)
    assert res.trajectory["e"].iloc[k] == pytest.approx(s["cutin_e"])
    assert res.trajectory["e"].iloc[k - 1] > -5.0  # before: following the lead


def test_no_leader_in_range_gives_the_virtual_leader(tmp_path: Path) -> None:
    """The ego falls back until the lead leaves its 50 m range, then closes in again: out of
    range it sees the virtual leader (gap = range, cruise speed), in range the lead itself."""
    text = route_text("constant").replace(
        '<param key="sensorRange" value="250"/>',
        '<param key="sensorRange" value="50"/>\n        <param key="cruiseSpeed" value="30"/>',
    )
    route = write_route(tmp_path, text)
    with _loop(route) as loop:
        loop.reset([45.0 - P.d0 - P.t_g * 20.0, 0.0, 0.0], 20.0)  # lead 45 m ahead at 20 m/s
        assert loop.scene.observe().vehicle == "lead"
        seen = []
        for k in range(200):
            loop.step(P.u_min if k < 15 else P.u_max)
            gap_true = loop.scene.sumo_vehicle("lead")[0] - 5.0 - loop.ego.s
            view = loop.scene.observe()
            assert (view.vehicle == "lead") == (gap_true <= 50.0), k
            if view.vehicle:
                assert view.gap == pytest.approx(gap_true, abs=1e-9)
            else:
                assert (view.gap, view.v, view.a) == (50.0, 30.0, 0.0)
                np.testing.assert_allclose(
                    loop.state, [50.0 - P.d0 - P.t_g * loop.ego.v, 30.0 - loop.ego.v, loop.ego.a]
                )
            seen.append(view.vehicle)
        assert "" in seen and seen[-1] == "lead"
        changes = [(c.old, c.new) for c in loop.scene.leader_changes]
        assert changes == [("lead", ""), ("", "lead")]


def test_lead_beyond_the_sensor_range_at_the_start_is_refused(tmp_path: Path) -> None:
    """x0 is the state toward the lead; with the lead out of range the controller would start
    on the virtual leader instead, so the start is refused (routes/README.md, "Checks")."""
    text = route_text("constant").replace(
        '<param key="sensorRange" value="250"/>', '<param key="sensorRange" value="50"/>'
    )
    sc = load_scenario(write_route(tmp_path, text))
    for e0 in (100.0, 50.0 - P.d0 - P.t_g * 20.0 + 0.5):
        with pytest.raises(UserInputError, match="beyond sensorRange 50 m") as err:
            sc.check(P, (e0, 0.0, 0.0), 20.0)
        assert "\n" not in str(err.value) and "test.rou.xml:" in str(err.value)
    sc.check(P, (50.0 - P.d0 - P.t_g * 20.0, 0.0, 0.0), 20.0)  # exactly at the range: seen


def test_collision_ends_the_episode_and_sumo_resolves_nothing() -> None:
    with _loop(ROUTES / "constant.rou.xml") as loop:
        # Lead at 5 m/s, 2.5 m ahead of an ego at 20 m/s that does not brake.
        res = run_episode(Scripted([0.0]), loop, [-20.0, -15.0, 0.0], 20.0)
        s = res.summary
        assert s["status"] == "collision" and s["collision"]
        assert s["collision_vehicles"] == ["ego", "lead"]
        # Closed form: the gap 2.5 m closes at 15 m/s -> contact during the 2nd step.
        assert s["collision_time"] == pytest.approx(0.2) and s["steps"] == 2
        assert "collision at t = 0.2 s" in s["detail"]
        ls = loop.scene._ls
        assert {"ego", "lead"} <= set(ls.vehicle.getIDList())  # not removed, not teleported
        assert ls.simulation.getStartingTeleportNumber() == 0


def test_sumo_acc_holds_steady_state_and_needs_a_sumo_scene() -> None:
    res = sumo_episode(SumoBuiltinACC(P), ROUTES / "constant.rou.xml", x0=[0.0, 0.0, 0.0], v0=20.0)
    assert res.summary["status"] == "ok"
    assert np.abs(res.trajectory["e"]).max() < 1e-6
    assert np.abs(res.trajectory["u"]).max() < 1e-6
    with pytest.raises(UserInputError, match="needs a SUMO scenario"):
        com_episode(SumoBuiltinACC(P), [0.0, 0.0, 0.0])


def test_sumo_acc_reacts_like_an_acc(tmp_path: Path) -> None:
    """Starting too close to a slower lead, SUMO's ACC brakes, and opens the gap without contact."""
    res = sumo_episode(
        SumoBuiltinACC(P), ROUTES / "constant.rou.xml", x0=[-10.0, -3.0, 0.0], v0=20.0
    )
    traj = res.trajectory
    assert res.summary["status"] == "ok"
    assert traj["u"].iloc[0] < 0 and traj["e"].iloc[-1] > traj["e"].iloc[0]


def test_runs_are_deterministic() -> None:
    a = sumo_episode(SumoBuiltinACC(P), ROUTES / "cutin.rou.xml", seed=3)
    b = sumo_episode(SumoBuiltinACC(P), ROUTES / "cutin.rou.xml", seed=3)
    assert a.summary["cost"] == b.summary["cost"]


def test_lead_speed_must_match_the_cycle_start() -> None:
    with pytest.raises(UserInputError, match="v0 \\+ e_v0 must equal it"):
        sumo_episode(SumoBuiltinACC(P), ROUTES / "us06.rou.xml", x0=[0.0, 0.0, 0.0], v0=5.0)


def test_traffic_added_with_a_flow_runs_beside_the_ego_loop(tmp_path: Path) -> None:
    """A user adds traffic with an ordinary SUMO <flow> (README); SUMO drives it, the loop's
    write-back stays exact and the episode completes."""
    flow = (
        '    <flow id="left" type="leadCar" route="highway" begin="0" end="20" period="2" '
        'departLane="1" departPos="60" departSpeed="24"/>\n</routes>'
    )
    route = write_route(tmp_path, route_text("constant").replace("</routes>", flow))
    res = sumo_episode(SumoBuiltinACC(P), route)
    assert res.summary["status"] == "ok" and res.summary["steps"] == 200
    with _loop(route) as loop:
        loop.reset([5.0, 5.0, 0.0], 20.0)
        ids = set()
        for _ in range(50):
            loop.step(0.0)
            ids |= set(loop.scene._ls.vehicle.getIDList())
            s, v, _ = loop.scene.sumo_ego()
            assert abs(s - loop.ego.s) < 0.01 and abs(v - loop.ego.v) < 1e-6
        # Departures at 0, 2 and 4 s within the first 5 s (period 2 s).
        assert sorted(i for i in ids if i.startswith("left.")) == ["left.0", "left.1", "left.2"]


def test_cycle_start_speed_sets_the_default_ego_speed() -> None:
    sc = load_scenario(ROUTES / "us06.rou.xml")
    assert initial_speed(sc, [0.0, -2.0, 0.0]) == 2.0
    with pytest.raises(UserInputError, match="e_v0 = 1 m/s needs a negative ego speed"):
        initial_speed(sc, [0.0, 1.0, 0.0])


def test_a_cutter_departing_later_cuts_in_too(tmp_path: Path) -> None:
    """Same geometry 3 s later: the cutter departs at t = 3 s, 10 m behind the ego's front."""
    text = route_text("cutin").replace(
        'depart="0" departLane="1" departPos="45"', 'depart="3" departLane="1" departPos="105"'
    )
    res = sumo_episode(SumoBuiltinACC(P), write_route(tmp_path, text))
    s = res.summary
    assert s["status"] == "ok" and -20.0 <= s["cutin_e"] <= -10.0
    assert s["cutin_t"] == pytest.approx(8.9 + 3.0, abs=0.15)


@pytest.mark.parametrize(
    "plant", [plant_config(k) for k in sorted(PLANTS)] + [COMConfig(delay=0.2)]
)
def test_stop_and_go_never_reverses_in_the_plant_or_in_sumo(tmp_path: Path, plant: Any) -> None:
    """Stop-and-go lead, SUMO's ACC: the ego stops and is held (v = 0, a = 0), never backwards,
    and SUMO's ego shows the same standstill (docs/plants.md, "Standstill")."""
    stops = [(0, 0), (6, 8), (10, 8), (16, 0), (24, 0), (30, 6), (34, 0), (40, 0)]
    sc = load_scenario(write_cycle_route(tmp_path, stops))
    p = scenario_params(sc, P)
    ctrl = SumoBuiltinACC(p)
    with ControlLoop(SumoScene(sc), make_plant(plant, p), p) as loop:
        bind_scene(ctrl, loop.scene)
        loop.reset(sc.x0, sc.v0)
        held = 0
        for _ in range(sc.n_steps(p.dt)):
            before = loop.ego
            out = loop.step(ctrl.act(loop.observe()))
            assert not out.events.collision, out.events.detail
            ego = loop.ego
            assert ego.v >= 0.0 and ego.s >= before.s
            s, v, a = loop.scene.sumo_ego()
            assert (s, v, a) == pytest.approx((ego.s, ego.v, ego.a), abs=1e-9)
            if ego.v == 0.0 and before.v == 0.0 and out.row["u"] <= 0.0:
                held += 1
                assert s == pytest.approx(before.s, abs=1e-9) and v == 0.0
        assert held > 50  # the ego did stand still behind the stopped lead
