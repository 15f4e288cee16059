"""One episode without SUMO: a controller, a plant, a point lead (docs/experiments.md 4.1-4.4).

A thin preset over the batch engine's point-lead episode
(:func:`sumo_acc.batch.com_kind.point_lead_episode`), for a live controller object or a
registered controller config (:data:`sumo_acc.controllers.CONTROLLERS`).
"""

from __future__ import annotations

from typing import Any

from sumo_acc.batch.com_kind import point_lead_episode
from sumo_acc.controllers import Controller, make_controller
from sumo_acc.loop import DEFAULT_V0, EpisodeResult
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants.com import COMConfig
from sumo_acc.scene import LeadAccel


def com_episode(
    controller: Any,
    x0: Any,
    plant: Any = None,
    v0: float = DEFAULT_V0,
    params: ACCParams | None = None,
    lead_accel: LeadAccel = None,
) -> EpisodeResult:
    """Run one episode of ``controller`` (or a config to build one) on ``plant`` behind a lead.

    ``plant`` is a registered plant config (default: the undelayed COM).
    """
    params = params or ACCParams()
    # a live controller acts; a config is built into one
    ctrl: Controller = (
        controller if hasattr(controller, "act") else make_controller(controller, params)
    )
    return point_lead_episode(
        ctrl, validate_state(x0), plant or COMConfig(), v0, params, lead_accel
    )
