"""SUMO platoons in mixed traffic: leader-change log, collisions, routes over several edges."""

import xml.etree.ElementTree as ET

import pytest

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode
from sumo_acc.traffic.platoon_events import PlatoonEvents

from .conftest import NETWORKS, ROUTES, route_text, write_route


def _shortened(tmp_path, name, seconds, network="highway"):
    text = route_text(name).replace(
        '<param key="duration" value="600"/>', f'<param key="duration" value="{seconds}"/>'
    )
    return write_route(tmp_path, text, network=NETWORKS / f"{network}.net.xml")


def _linear(platoon):
    p = ACCParams()
    return [LinearACC(p) for _ in platoon.vehicles]


def _lanes(fcd, vehicles):
    """Every lane each of ``vehicles`` was on, from SUMO's fcd output."""
    lanes = {v: set() for v in vehicles}
    for veh in ET.parse(fcd).getroot().iter("vehicle"):
        if veh.get("id") in lanes and not veh.get("lane", "").startswith(":"):  # not junctions
            lanes[veh.get("id")].add(veh.get("lane"))
    return lanes


def test_mixed_traffic_leader_changes_are_logged(tmp_path):
    """Humans change into the platoon's lane; every change is logged with the gaps around it."""
    route = _shortened(tmp_path, "mixed5", 90)
    platoon = load_platoon(route)
    fcd = tmp_path / "fcd.xml"
    res = sumo_platoon_episode(
        platoon, _linear(platoon), seed=0, sumo_options={"fcd-output": str(fcd)}
    )
    assert res.summary["status"] == "ok"
    assert len(res.leader_log) >= 1
    gap = res.columns["gap"]
    for c in res.leader_log:
        i = res.vehicles.index(c.vehicle)
        assert c.old != c.new
        assert c.gap_before == gap[i, c.k - 1] and c.gap_after == gap[i, c.k]
        assert c.t == pytest.approx(c.k * 0.1)
    humans = {c.new for c in res.leader_log} - {"", "lead", *res.vehicles}
    assert humans, "no SUMO-driven car became a leader"
    for vid in res.vehicles:
        assert res.summaries[vid]["leader_changes"] == len(res.leader_changes(vid))
    assert res.summary["leader_changes"] == len(res.leader_log)
    # the controlled cars keep their lane (SUMO's lane changes are off for them)
    assert all(lanes == {"road_1"} for lanes in _lanes(fcd, res.vehicles).values())


@pytest.mark.parametrize(
    ("name", "edges", "lanes"),
    [
        (
            "onramp",
            ("main_in", "merge_zone", "main_out"),
            {"main_in_0", "merge_zone_1", "main_out_0"},
        ),
        ("lanedrop", ("wide", "narrow"), {"wide_1", "narrow_0"}),
    ],
)
def test_platoon_over_several_edges(tmp_path, name, edges, lanes):
    """Routes over several edges: the platoon crosses the merge; merging cars cut in."""
    route = ROUTES / f"platoon5_{name}.rou.xml"
    platoon = load_platoon(route)
    assert platoon.scenario.ego.edges == edges
    fcd = tmp_path / "fcd.xml"
    res = sumo_platoon_episode(
        platoon, _linear(platoon), seed=0, sumo_options={"fcd-output": str(fcd)}
    )
    assert res.summary["status"] == "ok" and res.summary["completed"]
    seen = _lanes(fcd, res.vehicles)
    assert all(seen[v] == lanes for v in res.vehicles)  # through every edge, never a change
    merged = {c.new for c in res.leader_log} - {"", "lead", *res.vehicles}
    assert merged, "no merging car became a controlled car's leader"
    # the road is the route: the platoon drove past the first edge's end
    assert res.columns["s_ego"][0, -1] > platoon.scenario.network.edges[edges[0]][0]


def test_onramps_net_matches_a_fresh_netconvert_build(tmp_path):
    import subprocess

    from sumo_acc.traffic.session import sumo_binary, sumo_env

    out = tmp_path / "rebuilt.net.xml"
    cmd = [sumo_binary("netconvert"), "-c", NETWORKS / "onramps.netccfg", "--output-file", out]
    subprocess.run([str(c) for c in cmd], env=sumo_env(), check=True, capture_output=True)
    canonical = [
        [(el.tag, sorted(el.attrib.items())) for el in ET.parse(f).getroot().iter()]
        for f in (out, NETWORKS / "onramps.net.xml")
    ]
    assert canonical[0] == canonical[1]


def test_ramp_traffic_merges_into_the_platoon_which_keeps_its_lane(tmp_path):
    """mixed5_onramps: ramp cars leave the acceleration lane into the platoon's gaps (SUMO's own
    decisions) and pass on the left; every controlled car stays in the motorway's right lane."""
    text = route_text("mixed5_onramps").replace(
        '<param key="duration" value="600"/>', '<param key="duration" value="40"/>'
    )
    net = NETWORKS / "onramps.net.xml"
    route = write_route(
        tmp_path, text.replace('value="../networks/onramps.net.xml"', f'value="{net}"')
    )
    platoon = load_platoon(route)
    assert len(platoon.scenario.ego.edges) == 33  # m0, then sixteen merge zones and main edges
    fcd = tmp_path / "fcd.xml"
    res = sumo_platoon_episode(
        platoon, _linear(platoon), seed=0, sumo_options={"fcd-output": str(fcd)}
    )
    assert res.summary["status"] == "ok" and res.summary["collisions_controlled_fault"] == 0
    ramp_cars = {c.new for c in res.leader_log if c.new.startswith("rf1.")}
    assert ramp_cars, "no car from the first ramp became a controlled car's leader"
    left = [c for c in res.leader_log if c.old in ramp_cars]  # it moved on: another change
    assert left and all(c.new != c.old for c in left)
    for lanes in _lanes(fcd, res.vehicles).values():
        assert lanes <= {"m0_0", "z1_1", "m1_0"} and "m0_0" in lanes


def test_every_ramp_the_platoon_passes_feeds_random_arrivals_while_it_passes():
    """mixed5_onramps: each ramp the platoon reaches in its episode has a Poisson flow (random
    arrivals) that runs from before a car leaving the ramp then can reach the merge zone ahead of
    the platoon's front until at least 10 s after its rear has left the zone, at the platoon's
    speed (docs/traffic.md, "Mixed traffic")."""
    route = ROUTES / "mixed5_onramps.rou.xml"
    platoon = load_platoon(route)
    sc = platoon.scenario
    net = sc.network
    root = ET.parse(route).getroot()
    depart = {v.get("id"): float(v.get("departPos")) for v in root.iter("vehicle")}
    front, rear, speed = depart["lead"], depart[platoon.vehicles[-1]], sc.v0
    flows = {f.get("route"): f for f in root.iter("flow") if f.get("route") != "main"}
    start, reached = 0.0, []
    for edge in sc.ego.edges:
        if edge.startswith("z"):  # a merge zone: its ramp ends where the zone starts
            t_front = (start - front) / speed
            if t_front < sc.duration:
                ramp = f"ramp{edge[1:]}"
                reached.append(ramp)
                f = flows[ramp]
                assert f.get("period", "").startswith("exp(")  # random arrivals
                to_zone = max(net.edges[ramp]) / max(net.speeds[ramp])
                assert float(f.get("begin")) <= max(0.0, t_front - to_zone)
                t_rear = (start + max(net.edges[edge]) - rear) / speed
                assert float(f.get("end")) >= min(sc.duration, t_rear + 10.0)
        start += min(net.edges[edge])
    assert len(reached) >= 15 and set(flows) == set(reached)


def test_one_edge_is_still_required_for_one_ego(tmp_path):
    from sumo_acc.traffic.scenario import load_scenario

    route = ROUTES / "platoon5_onramp.rou.xml"
    with pytest.raises(UserInputError, match="must drive on one straight edge"):
        load_scenario(route)


def test_bad_yield_param_is_one_line(tmp_path):
    text = route_text("mixed5").replace(
        '<param key="yield" value="true"/>', '<param key="yield" value="maybe"/>'
    )
    with pytest.raises(UserInputError, match="lead param yield must be true or false"):
        load_platoon(write_route(tmp_path, text))


class _Hit:
    def __init__(self, collider, victim):
        self.collider, self.victim, self.type, self.lane, self.pos = (
            collider,
            victim,
            "collision",
            "road_0",
            1.0,
        )


def test_collisions_are_attributed_and_counted_once():
    """SUMO's collider is at fault; a contact over several steps is one collision."""
    ev = PlatoonEvents(("ego", "car2"))
    assert ev.contacts([_Hit("h1", "h2")], 1.0) == []  # background: logged, episode goes on
    assert ev.contacts([_Hit("h1", "h2")], 1.1) == []  # the same contact
    mine = ev.contacts([_Hit("h1", "h2"), _Hit("car2", "h3")], 1.2)
    assert [(c.collider, c.fault) for c in mine] == [("car2", "controlled")]
    assert ev.contacts([_Hit("h4", "ego")], 1.3)[0].fault == "background"
    s = ev.episode_summary(60.0)
    assert s["background_collisions"] == 1
    assert s["collisions_controlled_fault"] == 1 and s["collisions_background_fault"] == 1
    assert ev.vehicle_summary("car2")["collisions_at_fault"] == 1
    assert ev.vehicle_summary("ego")["collisions_as_victim"] == 1


def test_a_controlled_collision_ends_the_episode_attributed(tmp_path):
    """A controlled car at full throttle runs into the one ahead: the collision is its fault."""
    route = _shortened(tmp_path, "mixed5", 120)
    platoon = load_platoon(route)
    ctrls = _linear(platoon)
    ctrls[3] = _Throttle(ACCParams())
    res = sumo_platoon_episode(platoon, ctrls, seed=0)
    assert res.summary["status"] == "collision"
    hits = [c for c in res.collisions if c.controlled]
    assert hits and hits[0].collider == "car4" and hits[0].fault == "controlled"
    assert res.summaries["car4"]["collisions_at_fault"] == 1
    assert res.summary["collisions_controlled_fault"] == 1
    assert res.summaries["car4"]["impact_speed"] > 0


class _Throttle(LinearACC):
    """Full throttle whatever it sees (u_max)."""

    def act(self, obs):
        return self.params.u_max
