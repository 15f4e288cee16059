"""SUMO sessions: libsumo once per process, traci beside it, the choice and its refusals."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_acc.controllers import controller_config, make_controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import EpisodeResult
from sumo_acc.params import ACCParams
from sumo_acc.plants import plant_config
from sumo_acc.plants.base import EgoState
from sumo_acc.traffic import SumoScene, SumoSession, SumoSetup, load_scenario, sumo_episode
from sumo_acc.traffic.session import SessionBusyError, check_display, session_open

from .conftest import ROUTES

P = ACCParams()


def _scene(session: SumoSession) -> SumoScene:
    sc = load_scenario(ROUTES / "cutin.rou.xml")
    scene = SumoScene(sc, seed=1, session=session)
    scene.reset(np.array(sc.x0), sc.v0, P)
    return scene


def test_explicit_libsumo_is_refused_while_a_libsumo_session_runs() -> None:
    with SumoSession("libsumo") as first:
        _scene(first)
        assert session_open() and first.backend == "libsumo"
        with pytest.raises(SessionBusyError, match="one simulation per process"):
            _scene(SumoSession("libsumo"))
    assert not first.running and not session_open()


def test_auto_takes_traci_beside_libsumo_and_both_step_alike() -> None:
    """Two scenes of the same scenario stepped in turn, one per backend: same leader views."""
    with SumoSession() as first, SumoSession() as second:
        a, b = _scene(first), _scene(second)
        assert (first.backend, second.backend) == ("libsumo", "traci")
        ego = EgoState(a.scenario.ego.pos or 0.0, a.scenario.v0, 0.0)
        for k in range(120):  # past the cut-in (t = 8.9 s): leader changes on both
            ego = EgoState(ego.s + ego.v * P.dt, ego.v, 0.0)
            assert a.advance(ego) == b.advance(ego)
            assert a.observe() == b.observe(), k
        assert a.leaders == b.leaders and "cutter" in a.leaders
    assert not (first.running or second.running)


def test_traci_sessions_close_their_sumo_process() -> None:
    session = SumoSession("traci")
    _scene(session)
    proc = session._handle.connection._process
    session.close()
    session.close()  # idempotent
    assert proc.poll() is not None and not session.running


@pytest.mark.parametrize(
    ("backend", "gui", "match"),
    [("libsumo2", False, "must be one of auto, libsumo, traci"), ("libsumo", True, "traci")],
)
def test_bad_backend_choices_are_user_errors(backend: str, gui: bool, match: str) -> None:
    with pytest.raises(UserInputError, match=match):
        SumoSession(backend, gui=gui)


def test_gui_without_a_display_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(UserInputError, match="--gui needs a display") as err:
        check_display("--gui")
    assert "\n" not in str(err.value)
    monkeypatch.setenv("DISPLAY", ":0")
    check_display("--gui")  # a display named: no error


def _episode(backend: str, controller: str, plant: str, route: str) -> EpisodeResult:
    spec = controller_config(controller, horizon=2.0 if controller == "mpc" else None)
    return sumo_episode(
        make_controller(spec, P),
        ROUTES / f"{route}.rou.xml",
        plant_config(plant),
        seed=7,
        sumo=SumoSetup(backend=backend),
    )


@pytest.mark.parametrize(
    ("controller", "plant", "route"),
    [("sumo-acc", "com", "cutin"), ("linear", "hfm", "cutin"), ("mpc", "com", "constant")],
)
def test_one_episode_is_the_same_on_libsumo_and_traci(controller: str, plant: str, route: str):
    """Costs, every trajectory column and the scenario's records agree to 1e-9."""
    lib, tra = (_episode(b, controller, plant, route) for b in ("libsumo", "traci"))
    assert (lib.summary["sumo_backend"], tra.summary["sumo_backend"]) == ("libsumo", "traci")
    timing = ("wall_s", "solve_s", "sumo_step_us")
    same = [k for k in lib.summary if not k.startswith(timing) and k != "sumo_backend"]
    assert set(tra.summary) - set(same) == {*lib.summary} - set(same)
    for key in same:
        want, got = lib.summary[key], tra.summary[key]
        if isinstance(want, float):
            assert got == pytest.approx(want, rel=1e-9, abs=1e-12, nan_ok=True), key
        else:
            assert got == want, key
    a, b = lib.trajectory, tra.trajectory
    assert list(a.columns) == list(b.columns) and len(a) == len(b) == lib.summary["steps"]
    numeric = a.select_dtypes("number").columns
    np.testing.assert_allclose(b[numeric], a[numeric], rtol=1e-9, atol=1e-12)
    assert (a["leader"] == b["leader"]).all() and (a["cutin"] == b["cutin"]).all()
