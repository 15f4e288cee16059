"""``sumo-acc sumo``: one episode in a SUMO scenario (a route file), summary as a table or JSON.

Like ``sumo-acc episode``, a one-episode batch (scenario kind ``sumo``, the episode length the
scenario's) run by the batch engine in this process (docs/runner.md).
"""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.commands._common import (
    add_component_flags,
    check_component,
    component_from_args,
    config_json,
    finite_float,
    seed_int,
)
from sumo_acc.commands.episode import SUMMARY_KEYS as EPISODE_KEYS
from sumo_acc.commands.episode import one_episode, report
from sumo_acc.controllers import CONTROLLERS, with_plant_delay
from sumo_acc.fileio import check_output_file
from sumo_acc.params import ACCParams, check_speed, validate_state
from sumo_acc.plants import PLANTS

SUMMARY_KEYS = (*EPISODE_KEYS, "collision")


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument(
        "--route", required=True, type=Path, help="route file, e.g. routes/cutin.rou.xml"
    )
    p.add_argument(
        "--x0",
        type=finite_float,
        nargs=3,
        default=None,
        metavar=("E", "EV", "A"),
        help="initial state e [m] e_v [m/s] a [m/s^2] (default: the route file's x0)",
    )
    p.add_argument(
        "--v0",
        type=finite_float,
        default=None,
        help="ego initial speed [m/s] (default: the ego's departSpeed, or for a lead "
        "cycle its first speed - e_v0)",
    )
    p.add_argument("--seed", type=seed_int, default=0, help="SUMO's random seed (recorded)")
    p.add_argument("--trajectory", type=Path, default=None, help="write the per-step log (CSV)")
    p.add_argument("--json", action="store_true", help="print JSON")
    add_sumo_flags(p)
    # the controller's and the plant's flags come from their configs (docs/cli.md)
    add_component_flags(p, CONTROLLERS, default=None)
    add_component_flags(p, PLANTS, default="com")
    p.set_defaults(run=run, validate=validate)


def add_sumo_flags(p: argparse.ArgumentParser) -> None:
    """SUMO's backend, its own options, its warnings and sumo-gui (docs/traffic.md)."""
    p.add_argument(
        "--sumo-backend",
        choices=("auto", "libsumo", "traci"),
        default="auto",
        help="how SUMO runs: libsumo in this process, traci (a SUMO process), auto (libsumo)",
    )
    p.add_argument(
        "--sumo-option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a SUMO option passed through, e.g. fcd-output=fcd.xml (repeatable)",
    )
    p.add_argument("--quiet", action="store_true", help="turn SUMO's warnings off")
    p.add_argument("--gui", action="store_true", help="watch the episode live in sumo-gui")


def sumo_setup(args: argparse.Namespace) -> Any:
    """The ``--sumo-*``, ``--quiet`` and ``--gui`` flags checked, as a ``SumoSetup``."""
    from sumo_acc.errors import UserInputError
    from sumo_acc.traffic.options import SumoSetup, parse_options
    from sumo_acc.traffic.session import check_display

    options = parse_options(args.sumo_option, "--sumo-option")
    if args.gui:
        if args.sumo_backend == "libsumo":
            raise UserInputError("--gui runs sumo-gui through traci; drop --sumo-backend libsumo")
        check_display("--gui")
    return SumoSetup(args.sumo_backend, args.gui, tuple(options.items()), args.quiet)


@dataclass(frozen=True)
class Plan:
    """What the arguments ask for, validated."""

    scenario: Any  # sumo_acc.traffic.Scenario
    params: ACCParams
    x0: np.ndarray
    v0: float
    controller: Any  # the controller's registered config
    plant: Any  # the plant's registered config
    sumo: Any = None  # sumo_acc.traffic.SumoSetup: backend, SUMO options, gui


def validate(args: argparse.Namespace) -> Plan:
    """Check every argument, the route file and its network (no SUMO started); one-line errors."""
    from sumo_acc.traffic.runner import initial_speed, scenario_params
    from sumo_acc.traffic.scenario import load_scenario

    if args.v0 is not None:
        check_speed(args.v0, "--v0")
    if args.x0 is not None:
        validate_state(args.x0, "--x0")
    scenario = load_scenario(args.route)
    params = scenario_params(scenario, ACCParams())
    x0 = validate_state(scenario.x0 if args.x0 is None else args.x0, "--x0")
    v0 = initial_speed(scenario, x0, args.v0)
    scenario.check(params, (float(x0[0]), float(x0[1]), float(x0[2])), v0)
    plant = component_from_args(args, PLANTS)
    check_component(PLANTS, plant, params)
    spec = with_plant_delay(component_from_args(args, CONTROLLERS), plant.delay)
    check_component(CONTROLLERS, spec, params)
    if args.trajectory is not None:
        check_output_file(args.trajectory, "--trajectory")
    return Plan(scenario, params, x0, v0, spec, plant, sumo_setup(args))


def run(args: argparse.Namespace) -> int:
    """Run the episode (a one-episode batch, in this process) and print its summary."""
    plan = validate(args)
    x0, v0 = plan.x0, plan.v0
    setup = plan.sumo
    scenario = {
        "kind": "sumo",
        "route": str(args.route),
        "x0": x0.tolist(),
        "v0": v0,
        "sumo_options": dict(setup.options),
        "sumo_backend": setup.backend,
        "quiet": setup.quiet,
        "gui": setup.gui,
    }
    res, build_s = one_episode(args, scenario, plan, dataclasses.asdict(plan.params))
    config = {
        "route": str(args.route),
        "controller": args.controller,
        **config_json(plan.controller),
        "plant": args.plant,
        "plant_config": config_json(plan.plant),
        "x0": x0.tolist(),
        "v0": v0,
        "delay": plan.plant.delay,
        "seed": args.seed,
        "sumo_backend": args.sumo_backend,
        "sumo_options": dict(plan.sumo.options),
        "quiet": args.quiet,
        "gui": args.gui,
    }
    return report(args, res, build_s, config, text_rows)


def text_rows(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """The summary as (metric, value) rows: scalars, then every cut-in, collision, leader change."""
    rows = [{"metric": k, "value": summary[k]} for k in SUMMARY_KEYS if k in summary]
    rows += [
        {"metric": k, "value": v}
        for k, v in summary.items()
        if k not in SUMMARY_KEYS and not isinstance(v, list)
    ]
    for c in summary.get("cutins", []):
        done = f"t={c['t']:.1f} s e={c['e']:.2f} m" if c["done"] and c["t"] is not None else ""
        rows.append(
            {"metric": f"cut-in {c['vehicle']}", "value": done or f"not done: {c['reason']}"}
        )
    for c in summary.get("background_collision_events", []):
        rows.append(
            {
                "metric": "background collision",
                "value": f"t={c['t']:.1f} s {c['collider']} hit {c['victim']} on {c['lane']}",
            }
        )
    for c in summary.get("leader_changes", []):
        rows.append(
            {
                "metric": f"leader {c['from'] or '-'} -> {c['to'] or '-'}",
                "value": f"t={c['t']:.1f} s e={c['e']:.2f} m e_v={c['e_v']:.2f} m/s",
            }
        )
    return rows
