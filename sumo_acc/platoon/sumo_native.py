"""SUMO's own platoon models in SUMO's own dynamics: the reference rows (docs/platoons.md 6.4).

A native platoon route file (``routes/platoon5_native_*.rou.xml``) has a ``lead`` and
followers that SUMO drives with its ``ACC`` or ``CACC`` car-following model, or with Plexe's
``CC`` model, whose controller (``ACC``, ``CACC``, ``PLOEG``) a follower names with
``<param key="plexe.controller" value="..."/>`` (set through the model's ``ccac`` parameter,
with ``ccaf`` auto-feeding the lead's and the predecessor's data for CACC and PLOEG, and
``ccaht`` the ACC's time gap from ``plexe.headway`` [s]). The lead (same model, so Plexe's
feed finds its data) replays its ``disturbance`` param (:mod:`sumo_acc.platoon.disturbance`)
by ``setSpeed``; no lane changes. The run records every car's speed and bumper-to-bumper gap
per step; the spacing error is measured against each model's own spacing policy, e_i = g_i -
g_i(0) - h_i (v_i - v_i(0)) from the equilibrium the file starts in (h_i its time gap: the
vType ``tau`` for ACC/CACC, ``plexe.headway`` or ``ploegH`` for Plexe, 0 for Plexe's
constant-spacing CACC). Nothing passes through our controllers or plants: these rows are
SUMO's, labelled ``sumo:<model>``. Plexe feeds its controllers' commanded accelerations (its
default); the lead is speed-driven and commands none, so car 1 gets no feed-forward from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.platoon.disturbance import LeadDisturbance, parse_disturbance
from sumo_acc.traffic.session import SumoSession
from sumo_acc.traffic.xmltree import Node, parse

LEAD = "lead"
PLEXE = {"ACC": 1, "CACC": 2, "PLOEG": 4}  # Plexe's ACTIVE_CONTROLLER codes


@dataclass(frozen=True)
class NativeRun:
    """Series of a native platoon, row 0 the lead (shape (N + 1, T))."""

    label: str  # "sumo:ACC", "sumo:CACC", "sumo:CC-PLOEG", ...
    t: np.ndarray  # [s]
    v: np.ndarray  # speeds [m/s]
    e: np.ndarray  # spacing errors against the model's own policy [m] (row 0 NaN)
    collisions: int  # colliding vehicles reported by SUMO over the run [-]


@dataclass(frozen=True)
class _Follower:
    vid: str
    model: str  # ACC, CACC, CC
    controller: str  # Plexe controller ('' for ACC/CACC)
    time_gap: float  # h of the model's spacing policy [s]


def _follower(node: Node, vtypes: dict[str, Node], where: str) -> _Follower:
    vt = vtypes[node.attrib["type"]].attrib
    model = vt.get("carFollowModel", "Krauss")
    params = {k: v for k, (v, _) in node.params().items()}
    if model in ("ACC", "CACC"):
        return _Follower(node.attrib["id"], model, "", float(vt.get("tau", "1.0")))
    ctl = params.get("plexe.controller", "")
    if model != "CC" or ctl not in PLEXE:
        raise UserInputError(
            f"{where}: a native follower needs carFollowModel ACC, CACC or CC with "
            f"plexe.controller one of {', '.join(PLEXE)}; got {model!r}, {ctl!r}"
        )
    h = {"ACC": float(params.get("plexe.headway", "1.0")), "CACC": 0.0}
    return _Follower(node.attrib["id"], model, ctl, h.get(ctl, float(vt.get("ploegH", "0.5"))))


def load_native(route: Path) -> tuple[list[_Follower], LeadDisturbance, Path, float]:
    """Followers front to back, the lead's disturbance, the network and the duration [s]."""
    root = parse(route, "route file")
    vtypes = {n.attrib["id"]: n for n in root.iter("vType")}
    vehicles = root.iter("vehicle")
    lead = next((n for n in vehicles if n.attrib.get("id") == LEAD), None)
    if lead is None or "disturbance" not in lead.params():
        raise UserInputError(f"{route}: a native platoon needs a 'lead' with a disturbance param")
    lp = lead.params()
    dist = parse_disturbance(lp["disturbance"][0], f"{route}:{lp['disturbance'][1]}")
    others = [n for n in vehicles if n is not lead]
    others.sort(key=lambda n: -float(n.attrib.get("departPos", "0")))
    followers = [_follower(n, vtypes, f"{route}:{n.line}") for n in others]
    network = (route.parent / lp.get("network", ("../networks/highway.net.xml", 0))[0]).resolve()
    return followers, dist, network, float(lp.get("duration", ("30", 0))[0])


def native_platoon(
    route: str | Path, seed: int = 0, dt: float = 0.1, warmup: float = 20.0
) -> NativeRun:
    """Run a native platoon route file in SUMO (see the module docstring).

    The lead first holds its speed for ``warmup`` [s] (not recorded) so that every model
    starts the recorded run at its own equilibrium (SUMO's CACC brakes hard at insertion);
    the disturbance's times count from the end of the warm-up.
    """
    route = Path(route).resolve()
    followers, dist, network, duration = load_native(route)
    steps = round(duration / dt)
    args = ["--net-file", str(network), "--route-files", str(route), "--step-length", str(dt)]
    args += ["--seed", str(seed), "--no-step-log", "true", "--collision.action", "warn"]
    session = SumoSession()
    ls = session.load(args)
    try:
        ls.simulationStep()
        _configure(ls, followers)
        ids = [LEAD, *(f.vid for f in followers)]
        v0 = ls.vehicle.getSpeed(LEAD)
        for _ in range(round(warmup / dt)):  # settle into the model's own equilibrium
            ls.vehicle.setSpeed(LEAD, v0)
            ls.simulationStep()
        lead_v = dist.speeds(v0, dt, steps)
        v, g = np.empty((len(ids), steps)), np.full((len(ids), steps), np.nan)
        collisions = 0
        for k in range(steps):
            v[:, k], g[1:, k] = _read(ls, ids)
            # the step's mean speed lands the lead on the profile's position; then its speed
            # is set to the profile's sample, as the SUMO platoon scene drives a cycle
            ls.vehicle.setSpeed(LEAD, 0.5 * (lead_v[k] + lead_v[k + 1]))
            ls.simulationStep()
            ls.vehicle.setPreviousSpeed(LEAD, lead_v[k + 1], (lead_v[k + 1] - lead_v[k]) / dt)
            collisions += ls.simulation.getCollidingVehiclesNumber()
    finally:
        session.close()
    h = np.array([np.nan, *(f.time_gap for f in followers)])[:, None]
    e = g - g[:, :1] - h * (v - v[:, :1])
    label = followers[0].model + (f"-{followers[0].controller}" if followers[0].controller else "")
    return NativeRun(f"sumo:{label}", np.arange(steps) * dt, v, e, collisions)


def _configure(ls: object, followers: list[_Follower]) -> None:
    vehicle = ls.vehicle  # type: ignore[attr-defined]
    vehicle.setSpeedMode(LEAD, 0)
    ahead = LEAD
    for f in followers:
        vehicle.setLaneChangeMode(f.vid, 0)  # the platoon keeps its lane
        if f.controller:
            vehicle.setParameter(f.vid, "carFollowModel.ccac", str(PLEXE[f.controller]))
            # the cruise speed caps the controllers: the vType's top speed, never binding here
            vehicle.setParameter(f.vid, "carFollowModel.ccds", str(vehicle.getMaxSpeed(f.vid)))
            if f.controller == "ACC":
                vehicle.setParameter(f.vid, "carFollowModel.ccaht", str(f.time_gap))
            else:
                vehicle.setParameter(f.vid, "carFollowModel.ccaf", f"1:{LEAD}:{ahead}")
        ahead = f.vid


def _read(ls: object, ids: list[str]) -> tuple[list[float], list[float]]:
    vehicle = ls.vehicle  # type: ignore[attr-defined]
    speeds = [vehicle.getSpeed(x) for x in ids]
    gaps = []
    for x in ids[1:]:
        found = vehicle.getLeader(x, 1000.0)
        gaps.append(found[1] + vehicle.getMinGap(x) if found else np.nan)
    return speeds, gaps
