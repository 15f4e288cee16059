"""SUMO traffic for the control loop: sessions, scenarios from route files, the SUMO scene.

``load_scenario`` reads and validates a route file and its network, :class:`SumoScene` runs it
in SUMO (libsumo or traci) behind the :class:`~sumo_acc.scene.Scene` protocol, and
:func:`sumo_episode` runs one episode through :class:`~sumo_acc.loop.ControlLoop`. Importing this
package does not import libsumo; the first simulation does.
"""

from sumo_acc.traffic.options import SumoSetup
from sumo_acc.traffic.runner import bind_scene, initial_speed, scenario_params, sumo_episode
from sumo_acc.traffic.scenario import EGO_ID, LEAD_ID, CutIn, Scenario, load_scenario, sumo_args
from sumo_acc.traffic.scene import LeaderChange, SumoScene
from sumo_acc.traffic.session import SumoSession, sumo_binary, sumo_home

__all__ = [
    "EGO_ID",
    "LEAD_ID",
    "CutIn",
    "LeaderChange",
    "Scenario",
    "SumoScene",
    "SumoSession",
    "SumoSetup",
    "bind_scene",
    "initial_speed",
    "load_scenario",
    "scenario_params",
    "sumo_args",
    "sumo_binary",
    "sumo_episode",
    "sumo_home",
]
