"""``sumo-acc episode``: one episode without SUMO, summary as a table or JSON."""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

from sumo_acc.commands._common import dump_json, finite_float, format_table, positive_float
from sumo_acc.config import load_params
from sumo_acc.controllers import CONTROLLERS, ControllerSpec, make_controller
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.fileio import atomic_write_text
from sumo_acc.loop import DEFAULT_V0
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import PLANTS, PlantSpec
from sumo_acc.provenance import provenance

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


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the sub-command."""
    p = sub.add_parser("episode", help="run one episode without SUMO (COM or HFM plant)")
    p.add_argument("--controller", required=True, choices=sorted(CONTROLLERS))
    p.add_argument("--horizon", type=positive_float, default=5.0, help="MPC horizon [s]")
    p.add_argument("--agent", type=Path, default=None, help="DRL agent (.zip)")
    p.add_argument(
        "--x0",
        type=finite_float,
        nargs="+",
        default=[5.0, 5.0, 0.0],
        metavar="X",
        help="initial state e [m] e_v [m/s] a [m/s^2]",
    )
    p.add_argument("--plant", choices=sorted(PLANTS), default="com")
    p.add_argument(
        "--v0",
        type=finite_float,
        default=DEFAULT_V0,
        help="ego initial speed [m/s] (the COM ignores it; the HFM needs it)",
    )
    p.add_argument("--delay", type=finite_float, default=None, help="actuation delay [s]")
    p.add_argument(
        "--params",
        type=Path,
        default=None,
        help="TOML file with an [acc] table overriding paper Table I parameters",
    )
    p.add_argument(
        "--solver",
        choices=("newton", "ipopt"),
        default="newton",
        help="MPC/IPO solver (newton: tailored, default; ipopt: CasADi nlpsol)",
    )
    p.add_argument(
        "--seed", type=int, default=0, help="seed (recorded; COM runs are deterministic)"
    )
    p.add_argument("--trajectory", type=Path, default=None, help="write the per-step log (CSV)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the episode and print its summary."""
    params = load_params(args.params) if args.params else ACCParams()
    x0 = validate_state(args.x0, "--x0")
    if args.delay is not None and args.delay < 0:
        raise UserInputError(f"--delay must be >= 0 s, got {args.delay}")
    if args.trajectory is not None and not args.trajectory.parent.is_dir():
        raise UserInputError(f"--trajectory: folder {args.trajectory.parent} does not exist")
    t0 = time.perf_counter()
    ctrl = make_controller(
        ControllerSpec(args.controller, horizon=args.horizon, agent=args.agent, solver=args.solver),
        params,
    )
    build_s = time.perf_counter() - t0
    res = com_episode(ctrl, x0, PlantSpec(args.plant, args.delay), v0=args.v0, params=params)
    summary = dict(res.summary)
    summary["build_s"] = build_s
    if args.trajectory is not None:
        atomic_write_text(args.trajectory, res.trajectory.to_csv(index=False))
    if args.json:
        out = {
            **summary,
            "config": {
                "controller": args.controller,
                "horizon": args.horizon,
                "plant": args.plant,
                "x0": x0.tolist(),
                "v0": args.v0,
                "delay": args.delay,
                "seed": args.seed,
                "agent": str(args.agent) if args.agent else None,
                "solver": args.solver,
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
