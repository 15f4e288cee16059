"""Sub-commands of ``sumo-acc``: each module has ``add_parser(subparsers)`` setting ``run``.

Adding a command: one module here and one entry in :data:`COMMANDS`.
"""

from __future__ import annotations

from types import ModuleType

from sumo_acc.commands import batch, episode, hfm, replay, reproduce, sumo, table, train

COMMANDS: tuple[ModuleType, ...] = (episode, table, hfm, sumo, replay, batch, reproduce, train)
