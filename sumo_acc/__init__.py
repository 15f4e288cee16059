"""sumo-acc: adaptive cruise control research on SUMO (DDPG vs MPC, COM and Prius HFM plants).

Importing the package has no side effects beyond registering the gymnasium environments by
string entry point (registration only records names; nothing is constructed).
"""

from sumo_acc._registration import register_envs

__version__ = "0.1.0"

register_envs()

__all__ = ["__version__"]
