"""N controlled vehicles in one scene: the platoon scene, loop and results (docs/platoons.md 5).

``ComPlatoonScene`` is a point lead with a scripted acceleration followed by N COM cars;
``PlatoonLoop`` steps every vehicle's controller and plant through the one sensor stage;
``run_platoon`` runs an episode and returns a ``PlatoonResult`` (one summary per vehicle, the
episode's own, trajectories keyed by vehicle).
"""

from sumo_acc.platoon.loop import PlatoonLoop, controller_groups, run_platoon
from sumo_acc.platoon.result import PlatoonResult
from sumo_acc.platoon.scene import ComPlatoonScene, Leaders, Motion, PlatoonScene

__all__ = [
    "ComPlatoonScene",
    "Leaders",
    "Motion",
    "PlatoonLoop",
    "PlatoonResult",
    "PlatoonScene",
    "controller_groups",
    "run_platoon",
]
