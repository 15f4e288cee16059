"""SUMO's own options passed through to every controlled episode.

``docs/traffic.md``, "SUMO options and outputs". A user adds SUMO command-line options
(``KEY=VALUE``: ``fcd-output=fcd.xml``, ``tripinfo-output.write-unfinished=true``,
``additional-files=edgedata.add.xml``) on ``sumo-acc sumo --sumo-option``, in a batch file's
``sumo_options`` table or in the SUMO environment's ``sumo_options`` config key. Each key must be
one of SUMO's options (read from the wheel's ``sumo --save-template``, synonyms resolved to the
full name) and not one the control loop depends on (:data:`LOOP_OPTIONS`): the scene writes those
itself (``sumo_options`` in :mod:`sumo_acc.traffic.scenario`) and the loop's exactness rests on
them.
"""

from __future__ import annotations

import functools
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_file

if TYPE_CHECKING:
    from sumo_acc.traffic.session import SumoSession

# Why each is refused (the SUMO scene's start, sumo_acc.traffic.scene and .scenario):
LOOP_OPTIONS: dict[str, str] = {
    "configuration-file": "the scene builds SUMO's whole command line",
    "net-file": "the route file names the network",
    "route-files": "the scenario is its route file",
    "load-state": "every episode starts from its route file at t = 0",
    "begin": "episode time 0 is SUMO's insertion step at t = 0",
    "end": "the loop ends the episode after the scenario's steps",
    "step-length": "the SUMO step is the control step dt",
    "step-method.ballistic": "the write-back assumes SUMO's Euler position update",
    "seed": "SUMO's seed is the run's seed (--seed, reset(seed=...))",
    "random": "SUMO's seed is the run's seed (--seed, reset(seed=...))",
    "time-to-teleport": "teleports are off so that no vehicle jumps",
    "collision.action": "collisions are only reported; the loop ends the episode on them",
    "collision.mingap-factor": "a collision means touching bumpers",
    "collision.check-junctions": "collisions are checked everywhere",
    "remote-port": "the traci backend picks the port",
    "num-clients": "the traci backend is SUMO's one client",
}
QUIET = {"no-warnings": "true"}  # what --quiet adds


class _Option(NamedTuple):
    name: str  # SUMO's full option name
    section: str  # its section in SUMO's template: input, output, processing, ...
    kind: str  # SUMO's value type: FILE, BOOL, TIME, STR, ...


@functools.cache
def _known() -> dict[str, _Option]:
    """SUMO's option names and synonyms -> the option (from the wheel's option template)."""
    from sumo_acc.traffic.session import sumo_binary, sumo_env

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "template.xml"
        subprocess.run(
            [str(sumo_binary("sumo")), "--save-template", str(path)],
            env=sumo_env(),
            check=True,
            capture_output=True,
        )
        root = ET.parse(path).getroot()
    names: dict[str, _Option] = {}
    for section in root:
        for option in section:
            entry = _Option(option.tag, section.tag, option.get("type", ""))
            names[option.tag] = entry
            for synonym in option.get("synonymes", "").split():
                names.setdefault(synonym, entry)
    return names


def _check_files(option: _Option, value: str, where: str) -> None:
    """Before any work: an output file must be writable, an input file must exist."""
    if option.kind != "FILE" or not value:
        return
    what = f"{where}: SUMO option {option.name!r}"
    if option.section == "output" and "input" not in option.name:
        check_output_file(value, what)
    elif option.section == "input":
        for item in value.split(","):
            if not Path(item.strip()).is_file():
                raise UserInputError(f"{what}: {item.strip()} does not exist")


def _refused(key: str) -> str | None:
    """Why the loop needs ``key`` (a full SUMO option name) to be its own, or None."""
    for name, why in LOOP_OPTIONS.items():
        if key == name or key.startswith(name + "."):
            return why
    return None


def check_option(key: str, value: object, where: str) -> tuple[str, str]:
    """``(full SUMO option name, value as SUMO reads it)``; one-line error naming ``where``.

    Output files are checked writable and input files present, before any work starts.
    """
    name = str(key).strip().lstrip("-")
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, (str, int, float)):
        text = str(value)
    else:
        raise UserInputError(
            f"{where}: SUMO option {name!r} needs a string, number or boolean, "
            f"got {type(value).__name__}"
        )
    option = _known().get(name)
    if option is None:
        raise UserInputError(
            f"{where}: {name!r} is not a SUMO option (see `sumo --help`; e.g. fcd-output, "
            "tripinfo-output, emission-output, additional-files)"
        )
    why = _refused(option.name)
    if why is not None:
        raise UserInputError(f"{where}: SUMO option {option.name!r} is set by sumo-acc: {why}")
    _check_files(option, text, where)
    return option.name, text


def check_options(options: Mapping[str, object] | None, where: str) -> dict[str, str]:
    """A mapping of SUMO options checked by :func:`check_option` (full names, SUMO's values)."""
    out: dict[str, str] = {}
    for key, value in (options or {}).items():
        name, text = check_option(key, value, where)
        out[name] = text
    return out


def parse_options(items: Iterable[str], where: str) -> dict[str, str]:
    """``KEY=VALUE`` strings (``--sumo-option``) checked by :func:`check_option`."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UserInputError(f"{where} takes KEY=VALUE (e.g. fcd-output=fcd.xml), got {item!r}")
        name, text = check_option(key, value, where)
        out[name] = text
    return out


@dataclass(frozen=True)
class SumoSetup:
    """How SUMO runs a controlled episode (``docs/traffic.md``, "Backends" and "SUMO options").

    ``backend``: ``auto`` | ``libsumo`` | ``traci``; ``gui``: run it live in sumo-gui (traci);
    ``options``: the user's SUMO options as (full name, value) pairs, checked by
    :func:`check_options`; ``quiet``: SUMO's warnings off (``no-warnings``).
    """

    backend: str = "auto"
    gui: bool = False
    options: tuple[tuple[str, str], ...] = ()
    quiet: bool = False

    def sumo_options(self) -> dict[str, str]:
        """The options handed to the scene (``quiet`` adds ``no-warnings``)."""
        return {**(QUIET if self.quiet else {}), **dict(self.options)}

    def session(self) -> SumoSession:
        """A new session on this backend."""
        from sumo_acc.traffic.session import SumoSession

        return SumoSession(self.backend, gui=self.gui)
