"""Route-file parsing and the one-line errors for bad scenarios (no simulation needed)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.traffic.scenario import load_scenario

from .conftest import ROUTES, SCENARIOS, route_text, write_route


@pytest.mark.parametrize("name", SCENARIOS)
def test_shipped_routes_load_and_pass_their_checks(name: str) -> None:
    sc = load_scenario(ROUTES / f"{name}.rou.xml")
    sc.check(ACCParams(), sc.x0, sc.v0)
    assert (sc.edge, sc.lane) == ("road", 0)
    assert (sc.lead_cycle is not None) == (name in ("hwfet", "ftp75", "us06"))


def test_cutin_route_declares_its_manoeuvre() -> None:
    sc = load_scenario(ROUTES / "cutin.rou.xml")
    (cut,) = sc.cutins
    assert cut.vehicle == "cutter" and -20 <= cut.gap_error <= -10


def _one_line(err: pytest.ExceptionInfo, start: str) -> str:
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith(start), msg
    return msg


def test_malformed_xml_names_file_and_line(tmp_path: Path) -> None:
    text = route_text("constant").replace(
        '<route id="highway" edges="road"/>', '<route id="highway" edges="road">'
    )
    path = write_route(tmp_path, text)
    line = text.splitlines().index("</routes>") + 1
    with pytest.raises(UserInputError, match="malformed XML") as err:
        load_scenario(path)
    _one_line(err, f"{path}:{line}:")


def test_route_without_ego(tmp_path: Path) -> None:
    path = write_route(tmp_path, route_text("constant").replace('id="ego"', 'id="me"'))
    with pytest.raises(UserInputError, match="no vehicle with id 'ego'.*'me', 'lead'") as err:
        load_scenario(path)
    _one_line(err, str(path))


def test_unknown_cycle_name_names_the_param_line(tmp_path: Path) -> None:
    text = route_text("hwfet").replace('value="hwfet"', 'value="nedc"')
    path = write_route(tmp_path, text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if 'value="nedc"' in s)
    with pytest.raises(UserInputError, match="unknown drive cycle 'nedc'") as err:
        load_scenario(path)
    _one_line(err, f"{path}:{line}:")


def test_bad_cycle_csv_beside_the_route(tmp_path: Path) -> None:
    (tmp_path / "cycles").mkdir()
    bad = tmp_path / "cycles" / "rev.csv"
    bad.write_text("time_s,speed_mps\n0,0\n1,1\n0.5,1\n")
    path = write_route(tmp_path, route_text("hwfet").replace('value="hwfet"', 'value="rev"'))
    with pytest.raises(UserInputError, match="time must increase") as err:
        load_scenario(path)
    _one_line(err, f"{bad}:4:")


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        ('edges="road"', 'edges="road nowhere"', "edge 'nowhere' is not in highway.net.xml"),
        (
            'departLane="0" departPos="50"',
            'departLane="2" departPos="50"',
            "departLane 2 does not exist",
        ),
        ('departPos="50"', 'departPos="25000"', "departPos between"),
    ],
)
def test_route_that_does_not_fit_the_network(
    tmp_path: Path, old: str, new: str, words: str
) -> None:
    path = write_route(tmp_path, route_text("constant").replace(old, new, 1))
    with pytest.raises(UserInputError, match=words) as err:
        load_scenario(path)
    _one_line(err, f"{path}:")


def test_cycle_longer_than_the_road_names_both_lengths(tmp_path: Path, short_network: Path) -> None:
    path = write_route(tmp_path, route_text("hwfet"), network=short_network)
    sc = load_scenario(path)
    with pytest.raises(UserInputError, match=r"drives 16\.51 km .* only 1\.00 km long") as err:
        sc.check(ACCParams(), sc.x0, sc.v0)
    _one_line(err, str(path))


def test_ego_min_gap_must_be_the_standstill_distance(tmp_path: Path) -> None:
    text = route_text("constant").replace('tau="1.0" minGap="2.5"', 'tau="1.0" minGap="1.0"')
    path = write_route(tmp_path, text)
    sc = load_scenario(path)
    with pytest.raises(
        UserInputError, match="minGap 1.0 m must equal the standstill distance d0 = 2.5"
    ):
        sc.check(ACCParams(), sc.x0, sc.v0)


def test_bad_x0_param(tmp_path: Path) -> None:
    path = write_route(tmp_path, route_text("constant").replace('value="5 5 0"', 'value="5 five"'))
    with pytest.raises(UserInputError, match="x0 must be three numbers"):
        load_scenario(path)


def test_initial_state_with_overlapping_vehicles_is_refused() -> None:
    sc = load_scenario(ROUTES / "hwfet.rou.xml")
    with pytest.raises(UserInputError, match="gap of -17.50 m < 0 .* need e0 >= -2.50 m"):
        sc.check(ACCParams(), (-20.0, 0.0, 0.0), 0.0)
