"""One episode without SUMO: a controller, a plant, a point lead (docs/experiments.md 4.1-4.4).

A thin preset over the batch engine's point-lead episode
(:func:`sumo_acc.batch.scenarios.point_lead_episode`), for a live controller object.
"""

from __future__ import annotations

from typing import Any

from sumo_acc.batch.scenarios import point_lead_episode
from sumo_acc.controllers import Controller, ControllerSpec, make_controller
from sumo_acc.loop import DEFAULT_V0, EpisodeResult
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import PlantSpec
from sumo_acc.scene import LeadAccel


def com_episode(
    controller: Controller | ControllerSpec,
    x0: Any,
    plant: PlantSpec | None = None,
    v0: float = DEFAULT_V0,
    params: ACCParams | None = None,
    lead_accel: LeadAccel = None,
) -> EpisodeResult:
    """Run one episode of ``controller`` (or a spec to build one) on ``plant`` behind a lead."""
    params = params or ACCParams()
    ctrl = (
        make_controller(controller, params)
        if isinstance(controller, ControllerSpec)
        else controller
    )
    return point_lead_episode(
        ctrl, validate_state(x0), plant or PlantSpec(), v0, params, lead_accel
    )
