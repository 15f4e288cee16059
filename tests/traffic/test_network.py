"""The shipped network rebuilds from its plain-XML sources; every scenario has a .sumocfg."""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from sumo_acc.cycles import find_cycle
from sumo_acc.params import ACCParams
from sumo_acc.traffic.scenario import load_scenario, sumo_options
from sumo_acc.traffic.session import sumo_binary, sumo_env

from .conftest import NETWORKS, ROUTES, SCENARIOS


def _canonical(path: Path) -> list[tuple[str, tuple[tuple[str, str], ...]]]:
    """Elements and attributes in document order (comments, which hold a timestamp, dropped)."""
    return [(el.tag, tuple(sorted(el.attrib.items()))) for el in ET.parse(path).getroot().iter()]


def test_net_xml_matches_a_fresh_netconvert_build(tmp_path: Path) -> None:
    out = tmp_path / "rebuilt.net.xml"
    subprocess.run(
        [
            str(sumo_binary("netconvert")),
            "-c",
            str(NETWORKS / "highway.netccfg"),
            "--output-file",
            str(out),
        ],
        env=sumo_env(),
        check=True,
        capture_output=True,
    )
    assert _canonical(out) == _canonical(NETWORKS / "highway.net.xml")


def test_network_is_long_enough_for_every_shipped_cycle() -> None:
    sc = load_scenario(ROUTES / "hwfet.rou.xml")
    for name in ("hwfet", "ftp75", "us06"):
        cycle = find_cycle(name)
        assert sc.lead_start((0, 0, 0), 0.0, ACCParams()) + cycle.distance < sc.road_length


@pytest.mark.parametrize("name", SCENARIOS)
def test_sumocfg_runs_the_same_files_and_options(name: str) -> None:
    cfg = NETWORKS / f"{name}.sumocfg"
    root = ET.parse(cfg).getroot()
    values = {el.tag: el.attrib["value"] for group in root for el in group}
    assert (cfg.parent / values.pop("net-file")).resolve() == (
        NETWORKS / "highway.net.xml"
    ).resolve()
    assert (cfg.parent / values.pop("route-files")).resolve() == (
        ROUTES / f"{name}.rou.xml"
    ).resolve()
    assert values == sumo_options(ACCParams())


@pytest.mark.parametrize("name", SCENARIOS)
def test_route_file_departures_match_its_default_state(name: str) -> None:
    """What sumo-gui shows (departPos/departSpeed) is the default initial state sumo-acc runs."""
    sc = load_scenario(ROUTES / f"{name}.rou.xml")
    p = ACCParams()
    assert sc.lead.pos == pytest.approx(sc.lead_start(sc.x0, sc.v0, p), abs=1e-9)
    assert sc.lead.speed == pytest.approx(sc.v0 + sc.x0[1], abs=1e-9)
    assert sc.ego.vtype.min_gap == p.d0 and sc.ego.vtype.tau == p.t_g
    assert sc.ego.vtype.car_following == "ACC"
    if sc.lead_cycle is not None:
        assert sc.duration == sc.lead_cycle.duration
        assert np.isclose(sc.lead_cycle.speed[0], sc.v0 + sc.x0[1])


def test_sumo_cli_runs_a_shipped_config() -> None:
    """``sumo -c networks/<scenario>.sumocfg`` (what sumo-gui opens) loads and runs."""
    res = subprocess.run(
        [str(sumo_binary("sumo")), "-c", str(NETWORKS / "cutin.sumocfg"), "--end", "2"],
        env=sumo_env(),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stderr
