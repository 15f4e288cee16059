"""Figure of one HFM episode of docs/experiments.md section 4.4 (default: MPC at v0 = 25 m/s).

Reads a trajectory CSV written by ``sumo-acc hfm-speeds --out DIR`` (never simulates) and draws
the report's figure of one section 4.4 episode (:func:`sumo_acc.report.figures.hfm_episode`).

    python analysis/hfm_speeds_figure.py DIR/mpc_v0_25.csv --out hfm_v0_25.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from sumo_acc.report.figures import hfm_episode


def main() -> None:
    """Read the trajectory, write the PNG."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trajectory", type=Path, help="trajectory CSV from sumo-acc hfm-speeds")
    ap.add_argument("--out", type=Path, default=None, help="PNG to write (default: beside CSV)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    traj = pd.read_csv(args.trajectory)
    title = args.title or f"HFM, constant-speed lead: {args.trajectory.stem}"
    out = args.out or args.trajectory.with_suffix(".png")
    try:
        fig = hfm_episode(traj, title)
    except ValueError as exc:
        raise SystemExit(str(exc)) from None
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
