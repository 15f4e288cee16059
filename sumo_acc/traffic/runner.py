"""One SUMO episode: a route file, a controller and a plant through the one control loop."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig
from sumo_acc.traffic.options import SumoSetup
from sumo_acc.traffic.scenario import Scenario, load_scenario
from sumo_acc.traffic.scene import SumoScene


def scenario_params(scenario: Scenario, params: ACCParams | None = None) -> ACCParams:
    """``params`` with the episode length set to the scenario's (a lead cycle sets its own)."""
    return replace(params or ACCParams(), episode_s=scenario.duration)


def initial_speed(scenario: Scenario, x0: Any, v0: float | None = None) -> float:
    """The ego's initial speed: ``v0`` if given; with a lead cycle, its first speed - e_v0."""
    if v0 is not None:
        return float(v0)
    if scenario.lead_cycle is not None:
        first, ev0 = float(scenario.lead_cycle.speed[0]), float(validate_state(x0)[1])
        if first - ev0 < 0:
            raise UserInputError(
                f"{scenario.route_file}: the lead replays {scenario.lead_cycle.name!r} from "
                f"{first:g} m/s, so e_v0 = {ev0:g} m/s needs a negative ego speed; "
                f"use e_v0 <= {first:g}"
            )
        return first - ev0
    return scenario.v0


def bind_scene(controller: Controller, scene: SumoScene) -> None:
    """Give a controller that asks SUMO's car-following model (``sumo-acc``) the scene's model.

    Duck-typed on ``bind_follow_speed`` so controllers never import the traffic package.
    """
    bind = getattr(controller, "bind_follow_speed", None)
    if bind is not None:
        bind(scene.follow_speed)


def sumo_summary(scene: SumoScene, steps: int, ended: str = "") -> dict[str, Any]:
    """Scenario figures for the summary: cut-ins, leader changes, background collisions.

    ``steps`` is the number of steps run and ``ended`` why the episode stopped early ('' if it
    did not). Keys (``docs/traffic.md``, "Episode summary"): ``cutins`` (every scheduled cut-in,
    done or not and why), ``cutins_done`` (count) with the first done one as ``cutin_vehicle``,
    ``cutin_t``, ``cutin_e``, ``cutin_e_v``, ``cutin_a``; ``background_collisions`` (count) and
    ``background_collision_events``; ``leader_changes``; SUMO's median step time.
    """
    out: dict[str, Any] = {"scenario": scene.scenario.name}
    if scene.scenario.lead_cycle is not None:
        out["lead_cycle"] = scene.scenario.lead_cycle.name
    if scene.leader_changes:
        out["leader_changes"] = [
            {
                "t": c.t,
                "from": c.old,
                "to": c.new,
                "e": c.state[0],
                "e_v": c.state[1],
                "a": c.state[2],
            }
            for c in scene.leader_changes
        ]
    if scene.cutins is not None and scene.cutins.records:
        cutins = scene.cutins.finish(steps * scene.params.dt, ended)
        done = [c for c in cutins if c["done"] and c["t"] is not None]
        out["cutins"] = cutins
        out["cutins_done"] = sum(c["done"] for c in cutins)
        if done:
            first = min(done, key=lambda c: c["t"])
            out["cutin_vehicle"], out["cutin_t"] = first["vehicle"], first["t"]
            out["cutin_e"], out["cutin_e_v"], out["cutin_a"] = first["e"], first["e_v"], first["a"]
    out["background_collisions"] = len(scene.background_collisions)
    if scene.background_collisions:
        out["background_collision_events"] = list(scene.background_collisions)
    if scene.step_s:
        out["sumo_step_us_median"] = float(np.median(scene.step_s) * 1e6)
    return out


def trajectory_columns(scene: SumoScene, steps: int) -> dict[str, list[str]]:
    """Per-step columns of the SUMO scene for rows 0..steps-1.

    ``leader``: the ego's leader the controller saw at the step ('' = the virtual leader);
    ``cutin``: the cutter that became the ego's leader at that step ('' otherwise), so the
    trajectory lists every cut-in that took effect.
    """
    leaders = scene.leaders[:steps]
    records = scene.cutins.records if scene.cutins is not None else []
    done = {r.cutin.vehicle for r in records if r.status == "done"}
    firsts = {}
    for change in scene.leader_changes:
        if change.new in done and change.new not in firsts and change.k < steps:
            firsts[change.new] = change.k
    cutin = [""] * len(leaders)
    for vid, k in firsts.items():
        cutin[k] = vid
    return {"leader": leaders, "cutin": cutin}


def sumo_episode(
    controller: Controller,
    route: str | Path | Scenario,
    plant: Any = None,
    x0: Any = None,
    v0: float | None = None,
    params: ACCParams | None = None,
    seed: int = 0,
    sumo: SumoSetup | None = None,
) -> EpisodeResult:
    """Run ``controller`` on ``plant`` in the scenario of ``route`` for the scenario's length.

    ``x0`` and ``v0`` default to the route file's (``x0`` param, ego ``departSpeed``). ``sumo``:
    the backend, sumo-gui and the user's SUMO options (default: backend ``auto``, none;
    ``docs/traffic.md``, "Backends"). The summary holds the keys of
    :func:`sumo_acc.loop.run_episode` plus :func:`sumo_summary`'s and the backend used.
    """
    scenario = route if isinstance(route, Scenario) else load_scenario(route)
    p = scenario_params(scenario, params)
    x0 = validate_state(scenario.x0 if x0 is None else x0)
    v = initial_speed(scenario, x0, v0)
    setup = sumo or SumoSetup()
    scene = SumoScene(scenario, seed, setup.session(), setup.sumo_options())
    with ControlLoop(scene, make_plant(plant or COMConfig(), p), p) as loop:
        bind_scene(controller, scene)
        res = run_episode(controller, loop, x0, v, n_steps=scenario.n_steps(p.dt))
        steps = len(res.rows)
        ended = "" if res.summary["status"] == "ok" else res.summary.get("detail", "")
        res.summary.update(sumo_summary(scene, steps, ended))
        res.summary["sumo_backend"] = scene.session.backend
        for name, column in trajectory_columns(scene, steps).items():
            for row, value in zip(res.rows, column, strict=True):
                row[name] = value  # type: ignore[assignment]  # ids beside the float signals
    return res
