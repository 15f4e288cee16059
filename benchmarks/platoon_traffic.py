"""Leader changes per controlled car in mixed traffic, against the same platoon without traffic.

Runs ``routes/mixed5_onramps.rou.xml`` (docs/traffic.md, "Mixed traffic": five controlled cars
in the right lane of a motorway with an on-ramp every 1 km, ramp traffic arriving at random
and merging into the platoon's gaps by SUMO's LC2013) or another platoon route file
(``--route``, e.g. ``routes/mixed5.rou.xml``) for 10 minutes per seed (SUMO's seed is the
episode seed), with the route file's controllers, and prints per car and seed the leader
changes per 10 min against the target of 3, the collisions by fault, and the run's wall time;
then per car the median and the minimum over the seeds. The baseline, measured in the same
run, is the same file with its background traffic removed: no leader changes. The density is
computed from the file (background vehicles per km at t = 0; each flow's rate while it runs
and all flows' vehicles per hour averaged over the episode).

Usage: ``nice python benchmarks/platoon_traffic.py [--seeds 0 1 2 3 4 5 6 7] [--duration 600]``.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

from sumo_acc.paths import project_root
from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode

TARGET = 3.0  # leader changes per controlled car per 10 min (docs/traffic.md)


def flow_rate(flow: ET.Element) -> float:
    """A ``<flow>``'s rate while it runs [veh/h]: ``vehsPerHour``, ``period`` or ``exp(rate)``."""
    if flow.get("vehsPerHour") is not None:
        return float(flow.get("vehsPerHour", "0"))
    period = flow.get("period", "")
    if period.startswith("exp(") and period.endswith(")"):  # Poisson arrivals, rate per s
        return float(period[4:-1]) * 3600.0
    return 3600.0 / float(period) if period else 0.0


def density(route: Path, duration: float) -> tuple[float, float, float]:
    """Background vehicles per km at t = 0 over their span, and two rates [veh/h].

    The largest flow's rate while it runs, and all flows' vehicles averaged over ``duration``
    [s] (a flow that runs for part of the episode counts for that part).
    """
    root = ET.parse(route).getroot()
    platoon = load_platoon(route)
    skip = {"lead", *platoon.vehicles}
    pos = [
        float(v.get("departPos", "0"))
        for v in root.iter("vehicle")
        if v.get("id") not in skip and v.get("depart") == "0"
    ]
    span = (max(pos) - min(pos)) / 1000.0 if len(pos) > 1 else 0.0
    flows = list(root.iter("flow"))
    rates = [flow_rate(f) for f in flows]
    active = [
        max(0.0, min(float(f.get("end", duration)), duration) - float(f.get("begin", "0")))
        for f in flows
    ]
    average = sum(r * a for r, a in zip(rates, active, strict=True)) / duration
    return (len(pos) / span if span else 0.0), max(rates, default=0.0), average


def variant(route: Path, folder: Path, duration: float, traffic: bool) -> Path:
    """The route file with its duration (and without its background traffic, the baseline)."""
    text = route.read_text().replace(
        'value="../networks/', f'value="{route.parent.parent}/networks/'
    )
    text = re.sub(
        r'<param key="duration" value="[^"]*"/>',
        f'<param key="duration" value="{duration:g}"/>',
        text,
    )
    if not traffic:
        text = re.sub(r'\s*<vehicle id="h\d+"[^>]*/>', "", text)
        text = re.sub(r"\s*<flow [^>]*/>", "", text)
    out = folder / f"{route.stem}_{'traffic' if traffic else 'empty'}.rou.xml"
    out.write_text(text)
    return out


def run(route: Path, seed: int) -> tuple[dict[str, float], dict, float]:
    t0 = time.perf_counter()
    res = sumo_platoon_episode(route, seed=seed)
    wall = time.perf_counter() - t0
    minutes = res.summary["steps"] * 0.1 / 600.0
    rates = {v: res.summaries[v]["leader_changes"] / minutes for v in res.vehicles}
    return rates, res.summary, wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = project_root() / "routes" / "mixed5_onramps.rou.xml"
    ap.add_argument("--route", type=Path, default=default)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4, 5, 6, 7])
    ap.add_argument("--duration", type=float, default=600.0)
    args = ap.parse_args()
    args.route = args.route.resolve()  # the variants live elsewhere: ../networks/ absolute
    print(f"load average at start: {os.getloadavg()}")
    per_km, peak, average = density(args.route, args.duration)
    print(
        f"{args.route.name}: background {per_km:.1f} veh/km at t = 0; flows up to {peak:.0f} "
        f"veh/h each while they run, {average:.0f} veh/h in all over the episode"
    )
    per_car: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        full = variant(args.route, Path(tmp), args.duration, True)
        empty = variant(args.route, Path(tmp), args.duration, False)
        for seed in args.seeds:
            for name, route in (("baseline (no traffic)", empty), ("mixed traffic", full)):
                rates, s, wall = run(route, seed)
                if route is full:
                    for v, r in rates.items():
                        per_car.setdefault(v, []).append(r)
                cars = " ".join(f"{v} {r:4.1f}" for v, r in rates.items())
                low = sum(r < TARGET for r in rates.values())
                print(
                    f"seed {seed} {name:22s} per car per 10 min: {cars} | mean "
                    f"{sum(rates.values()) / len(rates):.1f}, cars below {TARGET:g}: {low} | "
                    f"collisions controlled-fault {s['collisions_controlled_fault']}, "
                    f"background-fault {s['collisions_background_fault']}, background "
                    f"{s['background_collisions']} | {s['status']} | wall {wall:.1f} s"
                )
    _over_seeds(per_car)
    print(f"load average at end: {os.getloadavg()}")


def _over_seeds(per_car: dict[str, list[float]]) -> None:
    """Per car: the median and the minimum over the seeds of the leader changes per 10 min."""
    print(f"mixed traffic over {len(next(iter(per_car.values())))} seeds, per 10 min:")
    for v, rates in per_car.items():
        med, low = statistics.median(rates), min(rates)
        print(
            f"  {v}: median {med:4.1f}, min {low:4.1f} (target {TARGET:g}: median "
            f"{'met' if med >= TARGET else 'missed'}, every seed "
            f"{'met' if low >= TARGET else 'missed'})"
        )


if __name__ == "__main__":
    main()
