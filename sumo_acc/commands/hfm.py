"""``sumo-acc hfm-speeds``: PAPER.md section 4.4 (HFM, constant-speed lead, v0 = 0..25 m/s).

Prints the cost table; with ``--out DIR`` writes ``DIR/hfm_speeds.json`` (rows, config,
provenance) and one per-step trajectory CSV per run (``DIR/<controller>_v0_<v0>.csv``), which
``analysis/hfm_speeds_figure.py`` plots.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sumo_acc.commands._common import dump_json, finite_float, format_table, positive_float
from sumo_acc.controllers import ControllerSpec
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import atomic_write_text
from sumo_acc.hfm_study import V0S, run_hfm_speeds
from sumo_acc.provenance import provenance

COLUMNS = (
    "controller",
    "v0",
    "v_lead",
    "cost",
    "cost_com",
    "vs_com_pct",
    "e_min",
    "e_max",
    "jerk_min",
    "jerk_max",
    "u_max",
    "a_max",
    "engine_starts",
    "fuel_energy_J",
    "battery_energy_J",
    "status",
)


def trajectory_name(controller: str, v0: float) -> str:
    """File name of one run's trajectory inside the output folder."""
    return f"{controller}_v0_{v0:g}.csv"


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the sub-command."""
    p = sub.add_parser("hfm-speeds", help="PAPER.md 4.4: MPC on the Prius HFM, v0 = 0..25 m/s")
    p.add_argument(
        "--v0",
        type=finite_float,
        nargs="+",
        default=list(V0S),
        help="ego initial speeds [m/s] (lead at v0 + 5 m/s)",
    )
    p.add_argument("--horizon", type=positive_float, default=5.0, help="MPC horizon [s]")
    p.add_argument(
        "--delay",
        type=finite_float,
        default=None,
        help="HFM actuation delay [s], a multiple of 0.01 (default 0.2)",
    )
    p.add_argument("--out", type=Path, default=None, help="folder for trajectories and results")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the study, print the table, write the files."""
    if any(v < 0 for v in args.v0):
        raise UserInputError(f"--v0 speeds must be >= 0 m/s, got {args.v0}")
    study = run_hfm_speeds(
        {"mpc": ControllerSpec("mpc", horizon=args.horizon)}, v0s=args.v0, delay=args.delay
    )
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for (name, v0), traj in study.trajectories.items():
            atomic_write_text(args.out / trajectory_name(name, v0), traj.to_csv(index=False))
        atomic_write_text(
            args.out / "hfm_speeds.json",
            dump_json({"rows": study.rows, "config": study.config, **provenance()}) + "\n",
        )
    if args.json:
        print(dump_json({"rows": study.rows, "config": study.config, **provenance()}))
    else:
        print(format_table(study.rows, COLUMNS))
    return 0
