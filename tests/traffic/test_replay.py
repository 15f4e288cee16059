"""``sumo-acc replay``: a stored episode's fcd output played back by SUMO's fcd-replay device."""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sumo_acc.cli import main
from sumo_acc.controllers import SumoBuiltinACC
from sumo_acc.traffic import EGO_ID, LEAD_ID, SumoSetup, sumo_episode
from sumo_acc.traffic.replay import REPLAY_TYPE, write_replay
from sumo_acc.traffic.scene import CONTROLLED_COLOURS
from sumo_acc.traffic.session import sumo_binary, sumo_env

from .conftest import ROUTES


def _positions(path: Path) -> dict[tuple[float, str], tuple[float, str]]:
    out = {}
    for ts in ET.parse(path).getroot().iter("timestep"):
        for v in ts:
            out[(round(float(ts.get("time")), 3), v.get("id"))] = (
                float(v.get("pos")),
                v.get("lane"),
            )
    return out


@pytest.fixture(scope="module")
def fcd(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The cut-in episode (three cars, one lane change) with its fcd output."""
    path = tmp_path_factory.mktemp("episode") / "cutin.fcd.xml"
    sumo_episode(
        SumoBuiltinACC(),
        ROUTES / "cutin.rou.xml",
        sumo=SumoSetup("libsumo", options=(("fcd-output", str(path)),)),
    )
    return path


def test_the_replay_moves_every_car_as_recorded(fcd: Path, tmp_path: Path) -> None:
    cfg = write_replay(fcd, ROUTES / "cutin.rou.xml", tmp_path / "replay")
    again = tmp_path / "again.fcd.xml"
    subprocess.run(
        [str(sumo_binary("sumo")), "-c", str(cfg), "--fcd-output", str(again)],
        env=sumo_env(),
        check=True,
        capture_output=True,
    )
    recorded, replayed = _positions(fcd), _positions(again)
    assert set(replayed) == set(recorded)
    for key, (pos, lane) in recorded.items():
        assert replayed[key][1] == lane, key
        assert abs(replayed[key][0] - pos) <= 0.011, key  # fcd's 2 decimals, twice


def test_the_controlled_cars_get_their_own_colours(fcd: Path, tmp_path: Path) -> None:
    cfg = write_replay(fcd, ROUTES / "cutin.rou.xml", tmp_path)
    add = ET.parse(cfg.with_name("cutin.fcd.replay.add.xml")).getroot()
    types = {t.get("id"): t for t in add.iter("vType")}
    for vid in (EGO_ID, LEAD_ID):
        colour = ",".join(str(c) for c in CONTROLLED_COLOURS[vid])
        assert types[REPLAY_TYPE.format(vid)].get("color") == colour
    replayed = ET.parse(cfg.with_name("cutin.fcd.replay.fcd.xml")).getroot()
    kinds = {v.get("id"): v.get("type") for v in replayed.iter("vehicle")}
    assert kinds == {EGO_ID: "sumo_acc.ego", LEAD_ID: "sumo_acc.lead", "cutter": "cutterCar"}


def test_replay_command_writes_or_needs_a_display(
    fcd: Path, tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    args = ["replay", "--fcd", str(fcd), "--route", str(ROUTES / "cutin.rou.xml")]
    assert main([*args, "--out", str(tmp_path)]) == 0
    command = capsys.readouterr().out.split()
    assert command[0].endswith("sumo-gui") and Path(command[2]).is_file()
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "needs a display" in err and "--out DIR" in err and "\n" not in err
    assert main([*args[:2], str(tmp_path / "none.xml"), *args[3:]]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_a_platoon_replays_with_every_controlled_car_coloured(tmp_path: Path) -> None:
    """A SUMO platoon over three edges, recorded and replayed: same lanes and positions."""
    from sumo_acc.controllers.linear import LinearACC
    from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode

    route = ROUTES / "platoon5_onramp.rou.xml"
    platoon = load_platoon(route)
    fcd = tmp_path / "onramp.fcd.xml"
    ctrls = [LinearACC() for _ in platoon.vehicles]
    sumo_platoon_episode(platoon, ctrls, seed=1, sumo_options={"fcd-output": str(fcd)})
    cfg = write_replay(fcd, route, tmp_path / "replay")
    again = tmp_path / "again.fcd.xml"
    subprocess.run(
        [str(sumo_binary("sumo")), "-c", str(cfg), "--fcd-output", str(again)],
        env=sumo_env(),
        check=True,
        capture_output=True,
    )
    recorded, replayed = _positions(fcd), _positions(again)
    for key, (pos, lane) in recorded.items():
        if key[1] in platoon.vehicles:
            assert replayed[key][1] == lane, key
            assert abs(replayed[key][0] - pos) <= 0.011, key
    kinds = {
        v.get("id"): v.get("type")
        for v in ET.parse(cfg.with_name("onramp.fcd.replay.fcd.xml")).getroot().iter("vehicle")
    }
    red = ",".join(str(c) for c in CONTROLLED_COLOURS[EGO_ID])
    add = ET.parse(cfg.with_name("onramp.fcd.replay.add.xml")).getroot()
    types = {t.get("id"): t for t in add.iter("vType")}
    for vid in platoon.vehicles:
        assert kinds[vid] == REPLAY_TYPE.format(vid)
        assert types[kinds[vid]].get("color") == red
    assert any(t == "human" for t in kinds.values())  # the traffic keeps its own vType
