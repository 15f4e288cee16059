"""``sumo-acc table``: the paper's COM tables (sections 4.1, 4.2) with our numbers beside them."""

from __future__ import annotations

import argparse
from pathlib import Path

from sumo_acc.commands._common import (
    MAX_WORKERS,
    bounded_int,
    dump_json,
    finite_float,
    format_table,
)
from sumo_acc.controllers import check_config
from sumo_acc.errors import UserInputError
from sumo_acc.params import GRIDS, ACCParams
from sumo_acc.plants import check_delay_bound

_SINGLE_COLS = (
    "method",
    "cost",
    "vs_ipo_pct",
    "paper_vs_ipo_pct",
    "wall_s",
    "paper_wall_s",
    "solver_failures",
)
_GRID_COLS = (
    "method",
    "mean_cost",
    "vs_ipo_pct",
    "paper_vs_ipo_pct",
    "mean_state_vs_ipo_pct",
    "worst_state_vs_ipo_pct",
    "solver_failures",
    "episode_s_total",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument("name", choices=("com-single", "com-grid"))
    p.add_argument(
        "--scenario",
        choices=sorted(GRIDS),
        default=None,
        help="grid for com-grid (section 4.2; default normal)",
    )
    p.add_argument(
        "--delay",
        type=finite_float,
        default=None,
        help="actuation delay of the test plant [s] (section 4.3; com-grid only)",
    )
    p.add_argument("--agent", type=Path, default=None, help="DRL agent (default: the shipped one)")
    p.add_argument("--solver", choices=("newton", "ipopt"), default="newton", help="MPC/IPO solver")
    p.add_argument(
        "--workers",
        type=bounded_int(1, MAX_WORKERS),
        default=None,
        help="processes for com-grid (default: one per core; 1 = in this process)",
    )
    p.add_argument("--json", action="store_true", help="print JSON (com-grid: per-state rows too)")
    p.set_defaults(run=run, validate=validate)


def validate(args: argparse.Namespace) -> None:
    """Check the arguments (section 4.1 is one state, no delay, no grid); one-line errors."""
    if args.name == "com-single":
        for option, attr in (("--scenario", "scenario"), ("--delay", "delay")):
            if getattr(args, attr) is not None:
                raise UserInputError(
                    f"{option} applies to com-grid only (com-single is section 4.1: "
                    "one state, no delay)"
                )
        if args.workers is not None:
            raise UserInputError("--workers applies to com-grid only (com-single runs in order)")
    from sumo_acc.controllers.drl import DRLConfig  # numpy: imported to check, not to parse

    params = ACCParams()
    check_delay_bound(args.delay, params, "--delay")
    check_config(DRLConfig(agent=args.agent), params, "--agent")


def run(args: argparse.Namespace) -> int:
    """Compute the table and print it."""
    validate(args)
    from sumo_acc.provenance import provenance
    from sumo_acc.tables import SINGLE_HORIZONS, com_grid, com_single, default_methods

    if args.name == "com-single":
        out = com_single(default_methods(SINGLE_HORIZONS, args.agent, args.solver))
        cols: tuple[str, ...] = _SINGLE_COLS
        title = f"docs/experiments.md section 4.1: COM, x0 = {out['x0']}"
    else:
        args.scenario = args.scenario or "normal"
        out = com_grid(
            args.scenario,
            default_methods((5.0,), args.agent, args.solver),
            delay=args.delay,
            workers=args.workers,
        )
        cols = _GRID_COLS
        title = (
            f"docs/experiments.md.{3 if args.delay else 2}: COM grid '{args.scenario}', "
            f"{out['n_states']} initial states, delay {args.delay or 0} s"
        )
    if args.json:
        print(dump_json({**out, **provenance()}))
    else:
        print(title)
        print(format_table(out["rows"], cols))
        if "collapse" in out:
            c = out["collapse"]
            print(
                f"horizon collapse (MPC cost > 2x IPO) up to h = {c['collapsed_s']} s, "
                f"recovered from h = {c['recovered_s']} s (paper: between 2.7 and 2.8 s)"
            )
        if "wall_s" in out:
            print(f"wall time {out['wall_s']:.1f} s on {out['workers']} worker process(es)")
    return 0
