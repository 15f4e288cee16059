"""The "sumo" scenario kind: a batch row equals the SUMO helper's own episode (real libsumo)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.controllers import make_controller
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants.com import COMConfig
from sumo_acc.traffic import load_scenario, sumo_episode

CONSTANT = data_dir("routes") / "constant.rou.xml"

BATCH = f"""
[batch]
name = "sumo_constant"
[[scenarios]]
name = "constant"
kind = "sumo"
route = "{CONSTANT}"
duration_s = 2.0
[[controllers]]
kind = "mpc"
horizon = 1.0
"""


def test_sumo_kind(write, tmp_path: Path) -> None:
    spec = load_batch(write(BATCH))
    rep = run_batch(spec, tmp_path, workers=0, progress=False)
    row = rep.table.iloc[0]
    assert row["status"] == "ok" and row["steps"] == 20 and row["collisions"] == 0
    scenario = load_scenario(CONSTANT)
    assert (row["e0"], row["ev0"], row["a0"]) == tuple(scenario.x0)  # the route file's x0
    short = dataclasses.replace(scenario, duration=2.0)
    ctrl = make_controller(MPCConfig(horizon=1.0), ACCParams())
    direct = sumo_episode(ctrl, short, COMConfig(), x0=scenario.x0, v0=row["v0"])
    assert row["cost"] == pytest.approx(direct.summary["cost"], rel=1e-9)
    traj = pd.read_parquet(Path(rep.out_dir) / "trajectories" / f"{row['episode_id']}.parquet")
    assert len(traj) == 20
