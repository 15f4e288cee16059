"""SUMO's own options: checked against SUMO's list, the loop's own refused, outputs written."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers import SumoBuiltinACC
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.traffic import EGO_ID, SumoSetup, sumo_episode
from sumo_acc.traffic.options import LOOP_OPTIONS, check_options, parse_options
from sumo_acc.traffic.scenario import sumo_options

from .conftest import ROUTES

P = ACCParams()


@pytest.mark.parametrize("key", sorted(LOOP_OPTIONS))
def test_every_option_the_loop_sets_is_refused_in_one_line(key: str) -> None:
    with pytest.raises(UserInputError, match=f"'{key}' is set by sumo-acc") as err:
        parse_options([f"{key}=1"], "--sumo-option")
    assert "\n" not in str(err.value)


def test_the_scene_s_own_options_are_all_refused() -> None:
    """Every option the scene writes except reporting ones is in the refused list."""
    reporting = {"no-step-log"}
    for key in set(sumo_options(P)) - reporting:
        with pytest.raises(UserInputError, match="is set by sumo-acc"):
            check_options({key: "1"}, "x")


@pytest.mark.parametrize(
    ("item", "match"),
    [
        ("fcd", "takes KEY=VALUE"),
        ("=1", "takes KEY=VALUE"),
        ("fcd-outptu=a.xml", "'fcd-outptu' is not a SUMO option"),
        ("n=net.xml", "'net-file' is set by sumo-acc"),  # a synonym: resolved to its option
        ("time-to-teleport.highways=3", "'time-to-teleport.highways' is set by sumo-acc"),
    ],
)
def test_bad_options_are_user_errors(item: str, match: str) -> None:
    with pytest.raises(UserInputError, match=match):
        parse_options([item], "--sumo-option")


def test_output_and_input_files_are_checked_before_work(tmp_path: Path) -> None:
    for item, match in (
        (f"fcd-output={tmp_path}", "is a folder"),
        ("tripinfo-output=/proc/trips.xml", "tripinfo-output"),
        (f"additional-files={tmp_path / 'none.add.xml'}", "none.add.xml does not exist"),
    ):
        with pytest.raises(UserInputError, match=match) as err:
            parse_options([item], "--sumo-option")
        assert str(err.value).startswith("--sumo-option") and "\n" not in str(err.value)
    assert list(tmp_path.iterdir()) == []  # nothing written by the checks


def test_synonyms_and_values_become_sumo_s_spelling() -> None:
    got = check_options({"--tripinfo": "t.xml", "W": True, "precision": 4}, "x")
    assert got == {"tripinfo-output": "t.xml", "no-warnings": "true", "precision": "4"}


def _run(tmp_path: Path, options: dict[str, str], backend: str = "libsumo", **setup):
    res = sumo_episode(
        SumoBuiltinACC(P),
        ROUTES / "cutin.rou.xml",
        COMConfig(),
        seed=2,
        sumo=SumoSetup(backend, options=tuple(check_options(options, "test").items()), **setup),
    )
    assert res.summary["status"] == "ok"
    return res


def _steps(path: Path, tag: str = "timestep") -> list[ET.Element]:
    return list(ET.parse(path).getroot().iter(tag))


@pytest.mark.parametrize("backend", ["libsumo", "traci"])
def test_fcd_output_is_the_loop_s_trajectory(tmp_path: Path, backend: str) -> None:
    """The ego in SUMO's fcd file stands where the plant put it (fcd rounds to 1 cm)."""
    res = _run(tmp_path, {"fcd-output": str(tmp_path / "fcd.xml")}, backend)
    steps = _steps(tmp_path / "fcd.xml")
    ego = [float(v.get("pos")) for ts in steps for v in ts if v.get("id") == EGO_ID]
    s_ego = res.trajectory["s_ego"].to_numpy()
    assert len(ego) == len(s_ego) + 1  # the last row is the state after the last step
    np.testing.assert_allclose(ego[: len(s_ego)], s_ego, atol=0.006)


def test_tripinfo_writes_the_unfinished_ego(tmp_path: Path) -> None:
    out = tmp_path / "tripinfo.xml"
    _run(tmp_path, {"tripinfo-output": str(out), "tripinfo-output.write-unfinished": "true"})
    trips = {t.get("id"): t for t in _steps(out, "tripinfo")}
    assert {EGO_ID, "lead", "cutter"} <= set(trips)  # nobody arrives in 20 s
    assert float(trips[EGO_ID].get("routeLength")) > 300.0  # 20 s at about 20 m/s


def test_emission_output_has_every_step_of_the_ego(tmp_path: Path) -> None:
    out = tmp_path / "emission.xml"
    res = _run(tmp_path, {"emission-output": str(out)})
    co2 = [float(v.get("CO2")) for ts in _steps(out) for v in ts if v.get("id") == EGO_ID]
    assert len(co2) == res.summary["steps"] + 1 and min(co2) >= 0.0 and max(co2) > 0.0


def test_edge_data_from_an_additional_file(tmp_path: Path) -> None:
    add = tmp_path / "edgedata.add.xml"
    out = tmp_path / "edgedata.xml"
    add.write_text(f'<additional><edgeData id="all" file="{out}" period="10"/></additional>')
    _run(tmp_path, {"additional-files": str(add)})
    intervals = _steps(out, "interval")
    begins = [float(i.get("begin")) for i in intervals]
    # SUMO's clock runs from the insertion step (t = 0) to the end of the last step (20.1 s)
    assert begins == [0.0, 10.0, 20.0]
    edges = [e for i in intervals for e in i.iter("edge") if e.get("id") == "road"]
    assert edges and all(float(e.get("sampledSeconds")) > 0 for e in edges)


def test_warnings_are_on_unless_quiet(tmp_path: Path, capfd: pytest.CaptureFixture) -> None:
    """An ego collision: SUMO warns about it (collision.action warn) unless quiet."""
    for quiet in (False, True):
        res = sumo_episode(
            SumoBuiltinACC(P),
            ROUTES / "constant.rou.xml",
            x0=[-20.0, -15.0, 0.0],
            sumo=SumoSetup("libsumo", quiet=quiet),
        )
        assert res.summary["collision"]
        err = capfd.readouterr().err
        assert ("Warning: Vehicle 'ego'" in err) is not quiet, err


def test_batch_sumo_options_reach_sumo(tmp_path: Path) -> None:
    kind = SCENARIO_KINDS["sumo"]
    fcd = tmp_path / "batch.fcd.xml"
    table = {
        "name": "s",
        "kind": "sumo",
        "route": str(ROUTES / "cutin.rou.xml"),
        "sumo_options": {"fcd-output": str(fcd), "fcd-output.acceleration": True},
    }
    (case,) = kind.expand(table, "b.toml [[scenarios]] s", tmp_path, P)
    assert case.config()["sumo_options"].startswith("fcd-output=")
    res = kind.episode(case, SumoBuiltinACC(P), COMConfig(), P, 0)
    assert res.summary["status"] == "ok"
    assert all(v.get("acceleration") is not None for ts in _steps(fcd) for v in ts)
    bad = {**table, "sumo_options": {"step-length": 0.2}}
    with pytest.raises(UserInputError, match=r"b.toml \[\[scenarios\]\] s: sumo_options"):
        kind.expand(bad, "b.toml [[scenarios]] s", tmp_path, P)
