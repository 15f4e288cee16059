"""A scenario's route file, element by element: vehicle types, vehicles, cut-ins, edges.

The study's conventions for a SUMO route file (the ``ego`` and ``lead`` ids, the ``<param>``
entries SUMO ignores) are described in :mod:`sumo_acc.traffic.scenario` and
``routes/README.md``; this module reads the elements and checks each one on its own
(numbers, known types and routes, edges in the network, the ``cutin.*`` params). Every failure
is a one-line :class:`~sumo_acc.errors.UserInputError` naming the file and line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from sumo_acc.errors import UserInputError
from sumo_acc.paths import project_root
from sumo_acc.traffic.network import Network
from sumo_acc.traffic.xmltree import Node

EGO_ID = "ego"
LEAD_ID = "lead"
DEFAULT_NETWORK = "../networks/highway.net.xml"
DEFAULT_X0 = (5.0, 5.0, 0.0)  # [m, m/s, m/s^2]
DEFAULT_SENSOR_RANGE = 250.0  # [m]
DEFAULT_DURATION = 20.0  # [s]
# SUMO's vType defaults for passenger cars.
_VTYPE_DEFAULTS = {"length": 5.0, "minGap": 2.5, "tau": 1.0, "carFollowModel": "Krauss"}


@dataclass(frozen=True)
class VehicleType:
    """A ``vType`` as far as the study uses it."""

    id: str
    length: float  # [m]
    min_gap: float  # [m]
    tau: float  # SUMO's time headway (ACC time gap) [s]
    car_following: str
    line: int


@dataclass(frozen=True)
class VehicleDef:
    """A ``vehicle`` element."""

    id: str
    vtype: VehicleType
    edges: tuple[str, ...]
    depart: str
    lane: int
    pos: float | None  # departPos, front bumper [m]
    speed: float | None  # departSpeed [m/s]
    params: dict[str, tuple[str, int]]
    line: int


@dataclass(frozen=True)
class CutIn:
    """A vehicle that changes into the ego's lane when its gap error crosses ``gap_error``."""

    vehicle: str
    gap_error: float  # e of the cutter relative to the ego at which it changes lanes [m]
    after: float  # earliest time [s]


def parse_float(text: str, where: str, what: str, lo: float | None = None) -> float:
    """``text`` as a finite float (>= ``lo`` if given); one-line error naming ``where``."""
    try:
        value = float(text)
    except ValueError:
        raise UserInputError(f"{where}: {what} must be a number, got {text!r}") from None
    if not math.isfinite(value) or (lo is not None and value < lo):
        bound = "a finite number" if lo is None else f"a finite number >= {lo}"
        raise UserInputError(f"{where}: {what} must be {bound}, got {text!r}")
    return value


def vehicle_types(root: Node, path: Path) -> dict[str, VehicleType]:
    """Every ``vType`` of the file by id (SUMO's defaults filled in), and SUMO's default type."""
    out = {"DEFAULT_VEHTYPE": VehicleType("DEFAULT_VEHTYPE", 5.0, 2.5, 1.0, "Krauss", root.line)}
    for node in root.iter("vType"):
        where = f"{path}:{node.line}"
        a = {**_VTYPE_DEFAULTS, **node.attrib}
        vid = node.attrib.get("id", "")
        out[vid] = VehicleType(
            vid,
            parse_float(str(a["length"]), where, f"vType {vid!r} length", 0.0),
            parse_float(str(a["minGap"]), where, f"vType {vid!r} minGap", 0.0),
            parse_float(str(a["tau"]), where, f"vType {vid!r} tau", 0.0),
            str(a["carFollowModel"]),
            node.line,
        )
    return out


def vehicle_def(
    node: Node, path: Path, routes: dict[str, tuple[str, ...]], vtypes: dict[str, VehicleType]
) -> VehicleDef:
    """One ``vehicle`` element, its type and route resolved (an inline route too)."""
    where = f"{path}:{node.line}"
    vid = node.attrib.get("id", "")
    tname = node.attrib.get("type", "DEFAULT_VEHTYPE")
    if tname not in vtypes:
        raise UserInputError(f"{where}: vehicle {vid!r} has unknown type {tname!r}")
    if "route" in node.attrib:
        rid = node.attrib["route"]
        if rid not in routes:
            raise UserInputError(f"{where}: vehicle {vid!r} uses unknown route {rid!r}")
        edges = routes[rid]
    else:
        inner = node.iter("route")
        if not inner:
            raise UserInputError(f"{where}: vehicle {vid!r} has no route")
        edges = tuple(inner[0].attrib.get("edges", "").split())
    lane_text = node.attrib.get("departLane", "0")
    try:
        lane = int(lane_text)
    except ValueError:
        lane = -1
    pos = node.attrib.get("departPos")
    speed = node.attrib.get("departSpeed")
    return VehicleDef(
        vid,
        vtypes[tname],
        edges,
        node.attrib.get("depart", ""),
        lane,
        parse_float(pos, where, f"vehicle {vid!r} departPos", 0.0) if pos is not None else None,
        parse_float(speed, where, f"vehicle {vid!r} departSpeed", 0.0)
        if speed is not None
        else None,
        node.params(),
        node.line,
    )


def resolve_route(route_file: str | Path) -> Path:
    """``route_file`` as given if it exists, else relative to the project folder."""
    path = Path(route_file)
    if not path.exists() and not path.is_absolute():
        candidate = project_root() / path
        if candidate.exists():
            return candidate
    return path


def check_edges(root: Node, network: Network, path: Path) -> None:
    """Every edge a route, vehicle, flow or trip names must be in the network."""
    for node in [
        *root.iter("route"),
        *root.iter("vehicle"),
        *root.iter("flow"),
        *root.iter("trip"),
    ]:
        edges = node.attrib.get("edges", "").split() + [
            node.attrib[k] for k in ("from", "to") if k in node.attrib
        ]
        for inner in node.iter("route"):
            edges += inner.attrib.get("edges", "").split()
        for e in edges:
            if e not in network.edges:
                raise UserInputError(
                    f"{path}:{node.line}: edge {e!r} is not in {network.path.name} "
                    f"(edges: {', '.join(sorted(network.edges))})"
                )


def cutins_of(vehicles: dict[str, Node], path: Path) -> tuple[CutIn, ...]:
    """The ``cutin.*`` params of every vehicle but ego and lead."""
    cutins = []
    for vid, node in vehicles.items():
        p = node.params()
        keys = [k for k in p if k.startswith("cutin.")]
        if not keys:
            continue
        unknown = sorted(set(keys) - {"cutin.gapError", "cutin.after"})
        if unknown:
            raise UserInputError(
                f"{path}:{p[unknown[0]][1]}: unknown parameter {unknown[0]!r}; allowed: "
                "cutin.gapError, cutin.after"
            )
        if vid in (EGO_ID, LEAD_ID):
            raise UserInputError(
                f"{path}:{node.line}: vehicle {vid!r} cannot cut in (use another id)"
            )
        if "cutin.gapError" not in p:
            raise UserInputError(
                f"{path}:{node.line}: vehicle {vid!r} needs a cutin.gapError parameter [m]"
            )
        ge, gl = p["cutin.gapError"]
        after, al = p.get("cutin.after", ("0", node.line))
        cutins.append(
            CutIn(
                vid,
                parse_float(ge, f"{path}:{gl}", "cutin.gapError"),
                parse_float(after, f"{path}:{al}", "cutin.after", 0.0),
            )
        )
    return tuple(cutins)
