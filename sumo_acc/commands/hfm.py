"""``sumo-acc hfm-speeds``: docs/experiments.md section 4.4 (HFM, constant-speed lead).

Runs the batch file ``experiments/sec4_4_hfm_speeds.toml`` (the one ``sumo-acc reproduce``
runs; its controllers are MPC h = 5 s and DRL) in this process, with the speeds, MPC horizon and
delay given here, through :mod:`sumo_acc.hfm_study`.

Prints the cost table; with ``--out DIR`` writes ``DIR/hfm_speeds.json`` (rows, config,
provenance) and one per-step trajectory CSV per run (``DIR/<controller>_v0_<v0>.csv``), which
``analysis/hfm_speeds_figure.py`` plots.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sumo_acc.commands._common import dump_json, finite_float, format_table, positive_float
from sumo_acc.controllers import check_config
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_dir
from sumo_acc.params import SINGLE_X0, ACCParams, check_speed
from sumo_acc.plants import check_config as check_plant
from sumo_acc.plants import check_delay_bound, plant_config

MAX_RUNS = 100  # --v0 speeds in one call (each is a 20 s HFM episode)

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


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument(
        "--v0",
        type=finite_float,
        nargs="+",
        default=None,
        help="ego initial speeds [m/s], 0..95 (lead at v0 + 5 m/s; default the paper's "
        "0, 5, ..., 25)",
    )
    p.add_argument(
        "--horizon",
        type=positive_float,
        default=None,
        help="MPC horizon [s] (default: the batch file's, 5)",
    )
    p.add_argument(
        "--delay",
        type=finite_float,
        default=None,
        help="HFM actuation delay [s], a multiple of 0.01 (default 0.2)",
    )
    p.add_argument("--out", type=Path, default=None, help="folder for trajectories and results")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run, validate=validate)


def validate(args: argparse.Namespace) -> None:
    """Check speeds, horizon, delay and ``--out`` (nothing run); one-line errors."""
    params = ACCParams()
    if args.v0 is not None:
        if len(args.v0) > MAX_RUNS:
            raise UserInputError(f"--v0: at most {MAX_RUNS} speeds, got {len(args.v0)}")
        lead = SINGLE_X0[1]  # the lead drives at v0 + e_v0 (docs/experiments.md section 4.4)
        for v in args.v0:
            check_speed(v + lead, f"--v0 {v:g} (lead at v0 + {lead:g} m/s)")
            check_speed(v, "--v0")
    if args.horizon is not None:
        check_config(MPCConfig(horizon=args.horizon), params, "--horizon")
    check_delay_bound(args.delay, params, "--delay")
    check_plant(plant_config("hfm", "--delay", delay=args.delay), params, "--delay")
    if args.out is not None:
        check_output_dir(args.out, "--out")


def run(args: argparse.Namespace) -> int:
    """Run the study, print the table, write the files."""
    validate(args)
    from sumo_acc.fileio import atomic_write_text
    from sumo_acc.hfm_study import run_hfm_speeds
    from sumo_acc.provenance import provenance

    study = run_hfm_speeds(args.v0, args.horizon, args.delay)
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
