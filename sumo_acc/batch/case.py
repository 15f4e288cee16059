"""One case of a batch scenario, and what every scenario kind's table loader shares.

A scenario kind (:data:`sumo_acc.batch.scenarios.SCENARIO_KINDS`, docs/batch.md "The file")
expands one ``[[scenarios]]`` table into :class:`ScenarioCase` s, one per initial state and ego
speed; its table is a frozen config read by :func:`scenario_config` (the one loader,
:mod:`sumo_acc.configs`). The value helpers here (``x0`` as one state or a list, a file path
beside the batch file) are the ones every kind checks its table with.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from sumo_acc.configs import from_mapping
from sumo_acc.controllers import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import EpisodeResult
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.paths import project_root
from sumo_acc.registry import RESERVED
from sumo_acc.validation import number

T = TypeVar("T")


@dataclass(frozen=True)
class ScenarioCase:
    """One initial condition of one scenario: what an episode starts from."""

    scenario: str  # the scenario's name in the batch file
    kind: str  # key of SCENARIO_KINDS
    x0: tuple[float, float, float]  # initial ACC state [m, m/s, m/s^2]
    v0: float  # ego initial speed [m/s]
    state_index: int = 0  # position of x0 in its grid or list [-]
    grid: str = ""  # grid name, when the states come from one
    route: str = ""  # route file (resolved path), for SUMO scenarios
    lead_accel: float | tuple[float, ...] | None = None  # lead acceleration [m/s^2]
    duration_s: float | None = None  # episode length [s]; None = the scene's or episode_s
    sumo_options: tuple[tuple[str, str], ...] = ()  # SUMO's own options (name, value), checked
    sumo_backend: str = "auto"  # libsumo, traci or auto (docs/traffic.md, "Backends")
    sumo_quiet: bool = False  # SUMO's warnings off
    sumo_gui: bool = False  # run it live in sumo-gui (traci; needs a display)
    collisions: bool = False  # COM: end the episode at a negative gap
    lead_brake: tuple[float, float] | None = None  # COM: [t_start s, decel m/s^2] to standstill
    lead_ou: tuple[float, float] | None = None  # OU lead acceleration (std [m/s^2], tau [s])
    # COM ACC modes: set speed [m/s], sensor range [m], lead leaves at [s] (NaN: never), virtual
    acc_modes: tuple[float, float, float, bool] | None = None

    def config(self) -> dict[str, Any]:
        """The case as plain values (for episode ids and result columns); absent = None."""
        la = self.lead_accel
        opts = " ".join(f"{k}={v}" for k, v in self.sumo_options)
        return {
            "sumo_options": opts or None,
            "scenario": self.scenario,
            "scenario_kind": self.kind,
            "grid": self.grid or None,
            "route": self.route or None,
            "state_index": self.state_index,
            "e0": self.x0[0],
            "ev0": self.x0[1],
            "a0": self.x0[2],
            "v0": self.v0,
            "lead_accel": _lead_label(la, self.lead_ou),
            "duration_s": self.duration_s,
            "stop_at_collision": self.collisions or None,
            "scenario_brake": brake_key(self.lead_brake),
            "acc_modes": modes_key(self.acc_modes),
        }

    @staticmethod
    def columns() -> tuple[str, ...]:
        """The names :meth:`config` returns."""
        return tuple(ScenarioCase("", "", (0.0, 0.0, 0.0), 0.0).config())


def brake_key(lead_brake: Any) -> str | None:
    """A braking lead [t_start s, decel m/s^2] as one cell ("2/6"); None for none."""
    if lead_brake is None:
        return None
    t_start, decel = lead_brake
    return f"{float(t_start):g}/{float(decel):g}"


def modes_key(modes: tuple[float, float, float, bool] | None) -> str | None:
    """The ACC modes of a case as one cell ("set=30/range=150/leave=10"); None for none."""
    if modes is None:
        return None
    v_set, rng, leave, virtual = modes
    text = f"set={v_set:g}/range={rng:g}" + ("" if math.isnan(leave) else f"/leave={leave:g}")
    return text + ("/virtual" if virtual else "")


def _lead_label(la: float | tuple[float, ...] | None, ou: tuple[float, float] | None) -> Any:
    """The lead_accel column: a number, ``profile[n]``, ``ou(std=..,tau=..)`` or None."""
    if ou is not None:
        return f"ou(std={ou[0]:g},tau={ou[1]:g})"
    if la is None:
        return None
    return f"{la:g}" if isinstance(la, float) else f"profile[{len(la)}]"


# (case, controller, plant config, params, seed) -> result
EpisodeFn = Callable[[ScenarioCase, Controller, Any, ACCParams, int], EpisodeResult]
ExpandFn = Callable[[Mapping[str, Any], str, Path, ACCParams], list[ScenarioCase]]


@dataclass(frozen=True)
class ScenarioKind:
    """What a scenario kind accepts and how its episodes run."""

    keys: frozenset[str]  # keys allowed in its [[scenarios]] table besides name and kind
    expand: ExpandFn  # table -> cases; raises UserInputError naming the key
    episode: EpisodeFn | None = None  # (case, controller, plant config, params, seed) -> result
    # a kind of N controlled vehicles: (batch episode) -> its rows (sumo_acc.batch.platoon_kind)
    run: Callable[[Any], Any] | None = None


# ---------------------------------------------------------------- value parsing helpers


def initial_states(value: Any, where: str) -> list[tuple[float, float, float]]:
    """``x0`` as one state [e, e_v, a] or a list of states."""
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        rows = value
    elif isinstance(value, list):
        rows = [value]
    else:
        raise UserInputError(f"{where}: x0 must be [e, e_v, a] or a list of them, got {value!r}")
    out = []
    for i, row in enumerate(rows):
        key = "x0" if len(rows) == 1 else f"x0[{i}]"
        if len(row) != 3:
            raise UserInputError(f"{where}: {key} must have 3 values [e, e_v, a], got {row!r}")
        e, ev, a = (number(v, where, key) for v in row)
        validate_state((e, ev, a), f"{where}: {key}")  # magnitudes bounded (params.STATE_BOUND)
        out.append((e, ev, a))
    return out


def resolve_path(value: Any, where: str, key: str, base: Path) -> Path:
    """A file named in a batch file: absolute, beside the batch file, or in the project."""
    if not isinstance(value, str) or not value:
        raise UserInputError(f"{where}: {key} must be a file path, got {value!r}")
    path = Path(value).expanduser()
    candidates = [path] if path.is_absolute() else [base / path, project_root() / path]
    for cand in candidates:
        if cand.is_file():
            return cand.resolve()
    looked = ", ".join(str(c) for c in candidates)
    raise UserInputError(f"{where}: {key} file {value!r} not found (looked in {looked})")


def scenario_config(
    cls: type[T], table: Mapping[str, Any], where: str, shapes: Mapping[str, Callable[[Any], Any]]
) -> T:
    """A kind's typed config from its table, by the one loader (:mod:`sumo_acc.configs`).

    ``shapes`` first turns the keys that take one value or a list (``x0``, ``v0``, ...) into
    their list form, checking each value's range as it goes.
    """
    data = {k: v for k, v in table.items() if k not in RESERVED}
    for key, shape in shapes.items():
        if key in data:
            data[key] = shape(data[key])
    return from_mapping(cls, data, where)
