"""``sumo-acc episode``: one episode without SUMO, summary as a table or JSON.

The episode is a one-episode batch (the mapping a batch file would hold, checked by
:func:`sumo_acc.batch.spec.parse_batch`) run by the batch engine in this process (docs/runner.md).
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.commands._common import (
    add_component_flags,
    check_component,
    component_from_args,
    config_json,
    dump_json,
    finite_float,
    format_table,
    seed_int,
)
from sumo_acc.config import load_params
from sumo_acc.controllers import CONTROLLERS, with_plant_delay
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_file
from sumo_acc.params import DEFAULT_V0, ACCParams, check_speed, validate_state
from sumo_acc.plants import PLANTS

if TYPE_CHECKING:
    from sumo_acc.loop import EpisodeResult

SUMMARY_KEYS = (
    "cost",
    "e_min",
    "e_mean",
    "e_max",
    "jerk_min",
    "jerk_mean",
    "jerk_max",
    "solve_s_median",
    "solve_s_p99",
    "solver_failures",
    "steps",
    "status",
    "wall_s",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument(
        "--x0",
        type=finite_float,
        nargs="+",
        default=[5.0, 5.0, 0.0],
        metavar="X",
        help="initial state e [m] e_v [m/s] a [m/s^2] (negative values as --x0 -14 0 0)",
    )
    p.add_argument(
        "--v0",
        type=finite_float,
        default=DEFAULT_V0,
        help="ego initial speed [m/s], 0..100 (the COM's cost does not depend on it)",
    )
    p.add_argument(
        "--params",
        type=Path,
        default=None,
        help="TOML file with an [acc] table overriding paper Table I parameters",
    )
    p.add_argument(
        "--seed", type=seed_int, default=0, help="seed (recorded; COM runs are deterministic)"
    )
    p.add_argument("--trajectory", type=Path, default=None, help="write the per-step log (CSV)")
    p.add_argument("--json", action="store_true", help="print JSON")
    # the controller's and the plant's flags come from their configs (docs/cli.md)
    add_component_flags(p, CONTROLLERS, default=None)
    add_component_flags(p, PLANTS, default="com")
    p.set_defaults(run=run, validate=validate)


@dataclass(frozen=True)
class Plan:
    """What the arguments ask for, validated."""

    params: ACCParams
    x0: np.ndarray
    controller: Any  # the controller's registered config
    plant: Any  # the plant's registered config


def validate(args: argparse.Namespace) -> Plan:
    """Check every argument and file (no work, nothing heavy imported); one-line errors."""
    params = load_params(args.params) if args.params else ACCParams()
    x0 = validate_state(args.x0, "--x0")
    if args.controller == "sumo-acc":  # it asks SUMO's car-following model for each command
        raise UserInputError(
            "controller 'sumo-acc' is SUMO's own ACC model and needs a SUMO scenario: use "
            "'sumo-acc sumo --route routes/<file>.rou.xml --controller sumo-acc'"
        )
    check_speed(args.v0, "--v0")
    from sumo_acc.batch.scenarios import SCENARIO_KINDS  # the batch's own scenario checks

    scenario = {"name": "episode", "x0": x0.tolist(), "v0": args.v0}
    SCENARIO_KINDS["com"].expand(scenario, "--x0/--v0", Path.cwd(), params)
    plant = component_from_args(args, PLANTS)
    check_component(PLANTS, plant, params)
    spec = component_from_args(args, CONTROLLERS)
    if args.controller == "ipo" and args.model_delay is None:
        spec = dataclasses.replace(spec, model_delay="auto")  # IPO plans for the plant's delay
    spec = with_plant_delay(spec, plant.delay)
    check_component(CONTROLLERS, spec, params)
    if args.trajectory is not None:
        check_output_file(args.trajectory, "--trajectory")
    return Plan(params, x0, spec, plant)


def one_episode(
    args: argparse.Namespace, scenario: dict[str, Any], plan: Any, params: dict[str, Any]
) -> tuple[EpisodeResult, float]:
    """Run the one-episode batch the arguments describe, in this process.

    ``scenario`` is its ``[[scenarios]]`` table, ``params`` its ``[params]``; returns the result
    and the controller's build time [s].
    """
    from sumo_acc.batch import presets

    build_s = presets.build_first(plan.controller, plan.params)
    doc = presets.batch_doc(
        args.command,
        [{"name": args.command, **scenario}],
        [presets.controller_table(plan.controller)],
        [presets.plant_table(plan.plant)],
        seeds=(args.seed,),
        trajectories=args.trajectory is not None,
    )
    doc["params"] = params
    [run] = presets.run(doc, raise_errors=True)
    assert run.outcome.result is not None
    return run.outcome.result, build_s


def run(args: argparse.Namespace) -> int:
    """Run the episode (a one-episode batch, in this process) and print its summary."""
    plan = validate(args)
    params, x0 = plan.params, plan.x0
    scenario = {"kind": "com", "x0": x0.tolist(), "v0": args.v0}
    given = dataclasses.asdict(params) if args.params else {}
    res, build_s = one_episode(args, scenario, plan, given)
    config = {
        "controller": args.controller,
        **config_json(plan.controller),
        "plant": args.plant,
        "plant_config": config_json(plan.plant),
        "x0": x0.tolist(),
        "v0": args.v0,
        "delay": plan.plant.delay,
        "seed": args.seed,
        "params": dataclasses.asdict(params),
    }
    return report(args, res, build_s, config, text_rows)


def text_rows(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """The summary as (metric, value) rows: :data:`SUMMARY_KEYS` first, then the others."""
    rows = [{"metric": k, "value": summary[k]} for k in SUMMARY_KEYS if k in summary]
    rows += [{"metric": k, "value": v} for k, v in summary.items() if k not in SUMMARY_KEYS]
    return rows


def report(
    args: argparse.Namespace,
    res: EpisodeResult,
    build_s: float,
    config: dict[str, Any],
    rows: Callable[[dict[str, Any]], list[dict[str, Any]]],
) -> int:
    """Write the trajectory (``--trajectory``) and print the summary with the build time [s].

    ``--json``: the summary, ``config``, the diagnostics and the provenance as one JSON object;
    else a table of ``rows(summary)``. The one output step of the one-episode commands.
    """
    summary = dict(res.summary)
    summary["build_s"] = build_s
    if args.trajectory is not None:
        from sumo_acc.fileio import atomic_write_text

        atomic_write_text(args.trajectory, res.trajectory.to_csv(index=False))
    if args.json:
        from sumo_acc.provenance import provenance  # git and package versions: JSON only

        out = {**summary, "config": config, "diagnostics": res.diagnostics, **provenance()}
        print(dump_json(out))
    else:
        print(format_table(rows(summary), ["metric", "value"]))
    return 0
