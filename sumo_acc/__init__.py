"""sumo-acc: adaptive cruise control research on SUMO (DDPG vs MPC, COM and Prius HFM plants).

Importing the package has no side effects beyond registering the gymnasium environments by
string entry point (registration only records names; nothing is constructed), at once if
gymnasium is loaded, else when it is first imported (``sumo_acc._registration``).
"""

from sumo_acc._registration import register_on_gymnasium_import

__version__ = "0.1.0"

register_on_gymnasium_import()

__all__ = ["__version__"]
