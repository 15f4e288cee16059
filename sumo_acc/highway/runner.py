"""One highway-env episode: a scenario, a controller and a plant through the one control loop."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.highway.config import HighwayScenario
from sumo_acc.highway.scene import HighwayScene
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig


def highway_params(scenario: HighwayScenario, params: ACCParams | None = None) -> ACCParams:
    """``params`` with the episode length set to the scenario's (a lead cycle sets its own)."""
    p = params or ACCParams()
    return replace(p, episode_s=scenario.duration(p))


def highway_summary(scene: HighwayScene) -> dict[str, Any]:
    """Scenario figures for the summary (docs/highway.md section 5).

    The keys of the SUMO summary (docs/traffic.md, "Episode summary"), so both simulators' rows
    share columns: ``leader_changes`` (when any: t, from, to and the state e, e_v, a after the
    change), ``background_collisions`` (count) with ``background_collision_events``; plus
    highway-env's median step time ``highway_step_us_median`` [us].
    """
    out: dict[str, Any] = {"background_collisions": len(scene.background_collisions)}
    if scene.leader_changes:
        out["leader_changes"] = list(scene.leader_changes)
    if scene.background_collisions:
        out["background_collision_events"] = list(scene.background_collisions)
    if scene.step_s:
        out["highway_step_us_median"] = float(np.median(scene.step_s) * 1e6)
    return out


def highway_episode(
    controller: Controller,
    scenario: HighwayScenario,
    plant: Any = None,
    x0: Any = (0.0, 0.0, 0.0),
    v0: float | None = None,
    params: ACCParams | None = None,
    seed: int = 0,
) -> EpisodeResult:
    """Run ``controller`` on ``plant`` in a highway-env scene for the scenario's length.

    ``v0`` defaults to the scenario's (:meth:`HighwayScenario.initial_speed`). The summary holds
    :func:`sumo_acc.loop.run_episode`'s keys plus :func:`highway_summary`'s; each log row has
    the ``leader`` id the controller saw at that step ('' = the virtual leader).
    """
    p = highway_params(scenario, params)
    x = validate_state(x0)
    state = (float(x[0]), float(x[1]), float(x[2]))
    v = scenario.initial_speed(p, state) if v0 is None else float(v0)
    scene = HighwayScene(scenario, seed=seed)
    with ControlLoop(scene, make_plant(plant or COMConfig(), p), p) as loop:
        res = run_episode(controller, loop, x, v)
        res.summary.update(highway_summary(scene))
        for row, leader in zip(res.rows, scene.leaders, strict=False):
            row["leader"] = leader  # type: ignore[assignment]  # an id beside the float signals
    return res
