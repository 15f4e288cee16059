"""``sumo-acc sumo``: summary keys, JSON, and exit code 2 with one line for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sumo_acc.cli import main
from sumo_acc.commands.episode import SUMMARY_KEYS as EPISODE_KEYS

from .conftest import ROUTES, route_text, write_route


def test_json_summary_has_the_episode_keys_plus_collision_and_steps(
    capsys: pytest.CaptureFixture,
) -> None:
    rc = main(
        ["sumo", "--route", str(ROUTES / "cutin.rou.xml"), "--controller", "sumo-acc", "--json"]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    for key in [*EPISODE_KEYS, "collision", "steps"]:
        assert key in out, key
    assert out["collision"] is False and out["steps"] == 200 and out["status"] == "ok"
    assert -20 <= out["cutin_e"] <= -10
    assert out["config"]["route"].endswith("cutin.rou.xml") and "git_revision" in out


def test_table_output_with_delay_and_initial_state(capsys: pytest.CaptureFixture) -> None:
    rc = main(
        [
            "sumo",
            "--route",
            str(ROUTES / "constant.rou.xml"),
            "--controller",
            "sumo-acc",
            "--delay",
            "0.2",
            "--x0",
            "0",
            "0",
            "0",
            "--v0",
            "15",
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "collision" in text and "cost" in text and "steps" in text


def _bad(tmp_path: Path, capsys: pytest.CaptureFixture, route: Path, *extra: str) -> str:
    rc = main(["sumo", "--route", str(route), "--controller", "sumo-acc", *extra])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "\n" not in err and "Traceback" not in err, err
    return err


def test_bad_inputs_exit_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture, short_network: Path
) -> None:
    text = route_text("constant")
    cases = {
        "malformed XML": write_route(tmp_path, text.replace("</routes>", "</route>"), "a.rou.xml"),
        "no vehicle with id 'ego'": write_route(
            tmp_path, text.replace('id="ego"', 'id="x"'), "b.rou.xml"
        ),
        "unknown drive cycle": write_route(
            tmp_path, route_text("us06").replace('value="us06"', 'value="x"'), "c.rou.xml"
        ),
        "is not in": write_route(
            tmp_path, text.replace('edges="road"', 'edges="road2"'), "d.rou.xml"
        ),
        "only 1.00 km long": write_route(
            tmp_path, route_text("ftp75"), "e.rou.xml", network=short_network
        ),
        "does not exist": tmp_path / "missing.rou.xml",
    }
    for words, route in cases.items():
        err = _bad(tmp_path, capsys, route)
        assert words in err and str(route.name) in err, err
    (tmp_path / "cycles").mkdir()
    (tmp_path / "cycles" / "neg.csv").write_text("time_s,speed_mps\n0,0\n1,-1\n")
    route = write_route(
        tmp_path, route_text("us06").replace('value="us06"', 'value="neg"'), "f.rou.xml"
    )
    err = _bad(tmp_path, capsys, route)
    assert "neg.csv:3: speed must be >= 0" in err
    err = _bad(tmp_path, capsys, ROUTES / "constant.rou.xml", "--delay", "-1")
    assert "--delay" in err


@pytest.mark.parametrize(
    ("flags", "words"),
    [
        (["--sumo-option", "step-length=0.2"], "--sumo-option: SUMO option 'step-length'"),
        (["--sumo-option", "seed=4"], "'seed' is set by sumo-acc"),
        (["--sumo-option", "fcd"], "--sumo-option takes KEY=VALUE"),
        (["--gui"], "--gui needs a display"),
        (["--gui", "--sumo-backend", "libsumo"], "drop --sumo-backend libsumo"),
    ],
)
def test_sumo_flags_refused_in_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    monkeypatch: pytest.MonkeyPatch,
    flags: list[str],
    words: str,
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    err = _bad(tmp_path, capsys, ROUTES / "cutin.rou.xml", *flags)
    assert words in err, err


def test_backend_and_sumo_options_reach_the_episode(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Same summary on both backends; the fcd and tripinfo files come out; the config says so."""
    out = {}
    for backend in ("libsumo", "traci"):
        fcd, trips = tmp_path / f"{backend}.fcd.xml", tmp_path / f"{backend}.trips.xml"
        args = ["sumo", "--route", str(ROUTES / "cutin.rou.xml"), "--controller", "sumo-acc"]
        args += ["--json", "--quiet", "--sumo-backend", backend]
        args += ["--sumo-option", f"fcd-output={fcd}", "--sumo-option", f"tripinfo={trips}"]
        assert main(args) == 0
        out[backend] = json.loads(capsys.readouterr().out)
        assert fcd.stat().st_size > 0 and trips.is_file()
        config = out[backend]["config"]
        assert config["sumo_options"] == {"fcd-output": str(fcd), "tripinfo-output": str(trips)}
        assert (config["sumo_backend"], config["quiet"], out[backend]["sumo_backend"]) == (
            backend,
            True,
            backend,
        )
    assert out["traci"]["cost"] == pytest.approx(out["libsumo"]["cost"], rel=1e-9)
