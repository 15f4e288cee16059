"""Replay a stored episode in sumo-gui from its fcd output (``docs/traffic.md``, "Watching").

An episode run with ``--sumo-option fcd-output=ep.fcd.xml`` records every vehicle's position,
lane and speed at every step. :func:`write_replay` turns that file and the episode's route file
into a SUMO configuration that plays it back with SUMO's fcd-replay device
(``--device.fcd-replay.files``): every vehicle of the fcd file is inserted and moved along its
recorded trajectory, nothing is simulated. The cars the loop drove get their own vTypes
(copies of the route file's, id ``sumo_acc.<vehicle id>``) coloured
:data:`~sumo_acc.traffic.scene.CONTROLLED_COLOURS`: the lead blue, the ego and every other
controlled car of a platoon route file (``routes/README.md``, "Platoons") red, so they stand
out; the other vehicles keep their route file's colours.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from sumo_acc.errors import UserInputError
from sumo_acc.traffic.scenario import EGO_ID, LEAD_ID, Scenario
from sumo_acc.traffic.scene import CONTROLLED_COLOURS

REPLAY_TYPE = "sumo_acc.{}"  # vType id of a controlled vehicle in the replay


def _colour(rgba: tuple[int, int, int, int]) -> str:
    return ",".join(str(c) for c in rgba)


def _fcd(path: Path) -> tuple[ET.ElementTree[ET.Element], ET.Element]:
    try:
        tree: ET.ElementTree[ET.Element] = ET.parse(path)
    except FileNotFoundError:
        raise UserInputError(f"--fcd {path} does not exist") from None
    except ET.ParseError as exc:
        raise UserInputError(f"--fcd {path}: not an XML file ({exc})") from None
    root = tree.getroot()
    if root.tag != "fcd-export" or root.find("timestep") is None:
        raise UserInputError(f"--fcd {path}: not SUMO fcd output (<fcd-export> with timesteps)")
    return tree, root


def _times(root: ET.Element) -> tuple[float, float, float]:
    """First and last time of the fcd file and its step [s]."""
    times = [float(ts.get("time", "nan")) for ts in root.iter("timestep")]
    step = times[1] - times[0] if len(times) > 1 else 0.1
    return times[0], times[-1], step


def replayed(route: Path) -> tuple[Scenario, tuple[str, ...]]:
    """The route file's scenario and the vehicles the loop drove (lead, ego, followers)."""
    from sumo_acc.traffic.platoon import load_platoon

    platoon = load_platoon(route)
    return platoon.scenario, (LEAD_ID, *platoon.vehicles)


def _vtype_of(scenario: Scenario, vid: str) -> str:
    """The route file's vType id of vehicle ``vid``."""
    if vid == LEAD_ID:
        return scenario.lead.vtype.id
    vehicles = ET.parse(scenario.route_file).getroot().iter("vehicle")
    node = next(v for v in vehicles if v.get("id") == vid)
    return node.get("type", "DEFAULT_VEHTYPE")


def write_replay(fcd: Path, route: Path, out: Path) -> Path:
    """Write ``out/<fcd stem>.replay.sumocfg`` (and its fcd and vType files); return its path.

    ``route`` is the episode's route file (its network and vTypes). ``sumo-gui -c`` on the
    result shows the episode; ``sumo -c`` replays it headless (what the test compares).
    """
    scenario, controlled = replayed(route)
    tree, root = _fcd(fcd)
    types = {t.get("id"): t for t in ET.parse(scenario.route_file).getroot().iter("vType")}
    add = ET.Element("additional")
    add.extend(types.values())
    for vid in controlled:
        base = types.get(_vtype_of(scenario, vid))
        own = ET.SubElement(add, "vType", dict(base.attrib) if base is not None else {})
        own.set("id", REPLAY_TYPE.format(vid))
        own.set("color", _colour(CONTROLLED_COLOURS.get(vid, CONTROLLED_COLOURS[EGO_ID])))
        for v in root.iter("vehicle"):
            if v.get("id") == vid:
                v.set("type", REPLAY_TYPE.format(vid))
    out.mkdir(parents=True, exist_ok=True)
    stem = fcd.name.removesuffix(".xml")
    fcd_out, add_out = out / f"{stem}.replay.fcd.xml", out / f"{stem}.replay.add.xml"
    tree.write(fcd_out, encoding="UTF-8", xml_declaration=True)
    ET.ElementTree(add).write(add_out, encoding="UTF-8", xml_declaration=True)
    begin, end, step = _times(root)
    cfg = out / f"{stem}.replay.sumocfg"
    cfg.write_text(_config(scenario.network.path, add_out, fcd_out, begin, end + step, step))
    return cfg


def _config(net: Path, add: Path, fcd: Path, begin: float, end: float, step: float) -> str:
    """The replay's SUMO configuration (paths absolute, so it opens from anywhere)."""
    options = {
        "net-file": net.resolve(),
        "additional-files": add.resolve(),
        "device.fcd-replay.files": fcd.resolve(),
        "begin": f"{begin:g}",
        "end": f"{end:g}",
        "step-length": f"{step:g}",
        # the recorded trajectories may overlap (a collision) or start close: insert and keep all
        "insertion-checks": "none",
        "time-to-teleport": "-1",
        "collision.action": "warn",
        "no-step-log": "true",
        # the device's first step sets every car to its recorded speed: SUMO calls it braking
        "no-warnings": "true",
    }
    lines = "\n".join(f'    <{k} value="{v}"/>' for k, v in options.items())
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<!-- A stored sumo-acc episode replayed from its fcd output (sumo-acc replay):\n"
        "     SUMO's fcd-replay device moves every vehicle along its recorded trajectory;\n"
        "     controlled cars red, the lead blue (docs/traffic.md, 'Watching an episode'). -->\n"
        f"<configuration>\n{lines}\n</configuration>\n"
    )
