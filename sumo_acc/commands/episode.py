"""``sumo-acc episode``: one episode without SUMO, summary as a table or JSON.

The episode is a one-episode batch (the mapping a batch file would hold, checked by
:func:`sumo_acc.batch.spec.parse_batch`) run by the batch engine in this process (docs/runner.md).
"""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.commands._common import (
    dump_json,
    finite_float,
    format_table,
    only_with,
    positive_float,
    seed_int,
)
from sumo_acc.config import load_params
from sumo_acc.controllers import CONTROLLERS, ControllerSpec, check_spec, with_plant_delay
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_file
from sumo_acc.params import DEFAULT_V0, ACCParams, check_speed, validate_state
from sumo_acc.plants import PLANTS, PlantSpec
from sumo_acc.plants import check_spec as check_plant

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


def _delay_or_auto(text: str) -> float | str:
    if text == "auto":
        return text
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected 'auto' or seconds >= 0, got {text!r}")
    return value


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the sub-command."""
    p = sub.add_parser("episode", help="run one episode without SUMO (COM or HFM plant)")
    p.add_argument("--controller", required=True, choices=sorted(CONTROLLERS))
    p.add_argument(
        "--horizon",
        type=positive_float,
        default=None,
        help="MPC horizon [s], a multiple of dt, at most the episode (default 5)",
    )
    p.add_argument("--agent", type=Path, default=None, help="DRL agent (.zip; .npz beside it)")
    p.add_argument(
        "--x0",
        type=finite_float,
        nargs="+",
        default=[5.0, 5.0, 0.0],
        metavar="X",
        help="initial state e [m] e_v [m/s] a [m/s^2] (negative values as --x0 -14 0 0)",
    )
    p.add_argument("--plant", choices=sorted(PLANTS), default="com")
    p.add_argument(
        "--v0",
        type=finite_float,
        default=DEFAULT_V0,
        help="ego initial speed [m/s], 0..100 (the COM's cost does not depend on it)",
    )
    p.add_argument(
        "--delay",
        type=finite_float,
        default=None,
        help="actuation delay [s] (IPO plans for it: the delayed optimum)",
    )
    p.add_argument(
        "--mpc-delay",
        type=_delay_or_auto,
        default=None,
        metavar="auto|SECONDS",
        help="delay-aware MPC: the delay its prediction assumes [s]; auto = --delay",
    )
    p.add_argument(
        "--mpc-tau", type=positive_float, default=None, help="the lag the MPC's model assumes [s]"
    )
    p.add_argument(
        "--params",
        type=Path,
        default=None,
        help="TOML file with an [acc] table overriding paper Table I parameters",
    )
    p.add_argument(
        "--solver",
        choices=("newton", "ipopt"),
        default=None,
        help="MPC/IPO solver (newton: tailored, default; ipopt: CasADi nlpsol)",
    )
    p.add_argument(
        "--seed", type=seed_int, default=0, help="seed (recorded; COM runs are deterministic)"
    )
    p.add_argument("--trajectory", type=Path, default=None, help="write the per-step log (CSV)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run, validate=validate)


@dataclass(frozen=True)
class Plan:
    """What the arguments ask for, validated."""

    params: ACCParams
    x0: np.ndarray
    controller: Any  # the controller's registered config
    plant: PlantSpec


def validate(args: argparse.Namespace) -> Plan:
    """Check every argument and file (no work, nothing heavy imported); one-line errors."""
    params = load_params(args.params) if args.params else ACCParams()
    x0 = validate_state(args.x0, "--x0")
    if args.controller == "sumo-acc":  # it asks SUMO's car-following model for each command
        raise UserInputError(
            "controller 'sumo-acc' is SUMO's own ACC model and needs a SUMO scenario: use "
            "'sumo-acc sumo --route routes/<file>.rou.xml --controller sumo-acc'"
        )
    only_with(args, "--horizon", "horizon", ("mpc",))
    only_with(args, "--agent", "agent", ("drl",))
    only_with(args, "--solver", "solver", ("mpc", "ipo"))
    only_with(args, "--mpc-delay", "mpc_delay", ("mpc",))
    only_with(args, "--mpc-tau", "mpc_tau", ("mpc",))
    check_speed(args.v0, "--v0")
    from sumo_acc.batch.scenarios import SCENARIO_KINDS  # the batch's own scenario checks

    scenario = {"name": "episode", "x0": x0.tolist(), "v0": args.v0}
    SCENARIO_KINDS["com"].expand(scenario, "--x0/--v0", Path.cwd(), params)
    plant = PlantSpec(args.plant, args.delay)
    check_plant(plant, params, "--delay")
    spec = ControllerSpec(
        args.controller,
        horizon=5.0 if args.horizon is None else args.horizon,
        agent=args.agent,
        solver=args.solver or "newton",
        model_delay=args.delay if args.controller == "ipo" else args.mpc_delay,
        model_tau=args.mpc_tau,
    )
    spec = with_plant_delay(spec, args.delay)
    check_spec(spec, params)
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
    from sumo_acc.fileio import atomic_write_text

    params, x0 = plan.params, plan.x0
    scenario = {"kind": "com", "x0": x0.tolist(), "v0": args.v0}
    given = dataclasses.asdict(params) if args.params else {}
    res, build_s = one_episode(args, scenario, plan, given)
    summary = dict(res.summary)
    summary["build_s"] = build_s
    if args.trajectory is not None:
        atomic_write_text(args.trajectory, res.trajectory.to_csv(index=False))
    if args.json:
        from sumo_acc.provenance import provenance  # git and package versions: JSON only

        out = {
            **summary,
            "config": {
                "controller": args.controller,
                **{
                    k: str(v) if isinstance(v, Path) else v
                    for k, v in dataclasses.asdict(plan.controller).items()
                },
                "plant": args.plant,
                "x0": x0.tolist(),
                "v0": args.v0,
                "delay": args.delay,
                "seed": args.seed,
                "agent": str(args.agent) if args.agent else None,
                "params": dataclasses.asdict(params),
            },
            "diagnostics": res.diagnostics,
            **provenance(),
        }
        print(dump_json(out))
    else:
        rows = [{"metric": k, "value": summary[k]} for k in SUMMARY_KEYS if k in summary]
        rows += [{"metric": k, "value": v} for k, v in summary.items() if k not in SUMMARY_KEYS]
        print(format_table(rows, ["metric", "value"]))
    return 0
