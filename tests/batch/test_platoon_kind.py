"""The "platoon" scenario kind: N cars through the one runner, pool and store (real SUMO too)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.platoon_kind import KEYS
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.batch.store import JOURNAL, load_vehicles
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.traffic.platoon import load_platoon

DIP = LeadDisturbance("dip", depth=2.0, start=0.5, length=1.0)
DIP_TOML = "{kind = 'dip', depth = 2.0, start = 0.5, length = 1.0}"

MIXED = f"""
[batch]
name = "mixed"
seeds = [0, 1]
[params]
episode_s = 2.0
[[scenarios]]
name = "dip"
kind = "platoon"
n = [2, 3]
disturbance = {DIP_TOML}
sensor = {{v2v_delay = 0.2, v2v_loss = 0.2}}
[[scenarios]]
name = "mixed3"
kind = "platoon"
n = 3
disturbance = {DIP_TOML}
controllers = [{{kind = "linear-cacc"}}, {{}}, {{kind = "mpc-cacc", horizon = 1.0}}]
plants = [{{}}, {{kind = "com", delay = 0.2}}, {{}}]
[[controllers]]
kind = "mpc"
horizon = 1.0
"""


def _no_volatile(df: pd.DataFrame, stable) -> pd.DataFrame:
    return stable(df.drop(columns=[c for c in ("git_revision", "versions") if c in df]))


def test_keys_are_the_config_fields_and_lists() -> None:
    assert SCENARIO_KINDS["platoon"].keys == KEYS


def test_pool_equals_serial(write, tmp_path: Path, stable) -> None:
    spec = load_batch(write(MIXED))
    serial = run_batch(spec, tmp_path / "serial", workers=0, progress=False)
    pooled = run_batch(spec, tmp_path / "pool", workers=2, progress=False)
    assert serial.ran == pooled.ran == len(spec.episodes()) == 6
    pd.testing.assert_frame_equal(
        _no_volatile(serial.table, stable), _no_volatile(pooled.table, stable)
    )
    vs, vp = (load_vehicles(Path(r.out_dir)) for r in (serial, pooled))
    assert len(vs) == (2 + 3) * 2 + 3 * 2  # (n = 2, 3) x 2 seeds, and the mixed 3 x 2 seeds
    pd.testing.assert_frame_equal(_no_volatile(vs, stable), _no_volatile(vp, stable))
    for eid in serial.table["episode_id"]:
        ts, tp = (
            pd.read_parquet(Path(r.out_dir) / "trajectories" / f"{eid}.parquet")
            for r in (serial, pooled)
        )
        pd.testing.assert_frame_equal(ts, tp)


def test_vehicle_rows_carry_their_own_config(write, tmp_path: Path) -> None:
    rep = run_batch(load_batch(write(MIXED)), tmp_path, workers=0, progress=False)
    v = load_vehicles(Path(rep.out_dir))
    mixed = v[v["episode_id"].isin(rep.table.loc[rep.table["scenario"] == "mixed3", "episode_id"])]
    for _eid, cars in mixed.groupby("episode_id"):
        cars = cars.sort_values("vehicle_index")
        batch_kind = rep.table.set_index("episode_id").loc[_eid, "controller_kind"]
        assert cars["controller_kind"].tolist() == ["linear-cacc", batch_kind, "mpc-cacc"]
        assert cars["delay"].tolist() == [0.0, 0.2, 0.0]
        assert cars["horizon"].iloc[2] == 1.0 and pd.isna(cars["k_p"].iloc[2])
    # per-car ratios are the episode's lists, entry by entry; pass/fail is max ratio <= 1
    ep = rep.table.set_index("episode_id")
    for eid, cars in v.groupby("episode_id"):
        r_e = [float(x) for x in ep.loc[eid, "r_e"].split(",")]
        assert cars.sort_values("vehicle_index")["r_e"].tolist()[1:] == r_e
        assert ep.loc[eid, "string_stable"] == (ep.loc[eid, "string_ratio_max"] <= 1.0)
        assert ep.loc[eid, "saturated_steps"] == cars["saturated_steps"].sum()


@pytest.mark.parametrize("controller", ["linear", "mpc horizon = 1.0"])
def test_one_car_platoon_row_equals_the_com_row(write, tmp_path: Path, controller) -> None:
    p = ACCParams(episode_s=2.0)
    lead = DIP.accelerations(20.0, p.dt, p.n_steps).tolist()
    kind, _, fields = controller.partition(" ")
    text = f"""
    [batch]
    name = "one"
    [params]
    episode_s = 2.0
    [[scenarios]]
    name = "com"
    kind = "com"
    x0 = [0.0, 0.0, 0.0]
    v0 = 20.0
    lead_accel = {lead}
    [[scenarios]]
    name = "platoon"
    kind = "platoon"
    n = 1
    v0 = 20.0
    disturbance = {DIP_TOML}
    [[controllers]]
    kind = "{kind}"
    {fields}
    """
    rep = run_batch(load_batch(write(text)), tmp_path, workers=0, progress=False)
    com = rep.table[rep.table["scenario_kind"] == "com"].iloc[0]
    car = load_vehicles(Path(rep.out_dir)).iloc[0]
    volatile = {"wall_s", "episode_wall_s", "solve_s_median", "solve_s_p99", "solve_s_max"}
    volatile |= {"episode_id", "index", "solve_s_total"}
    platoon_only = {"saturated_steps", "r_e", "r_v", "r_dv"}  # columns the com rows lack
    shared = (set(com.index) & set(car.index)) - volatile - platoon_only
    summary = {"cost", "e_max", "e_min", "jerk_max", "gap_min", "ttc_min", "steps", "status"}
    assert summary <= shared
    for col in sorted(shared):
        same = com[col] == car[col] or (pd.isna(com[col]) and pd.isna(car[col]))
        assert same, (col, com[col], car[col])
    assert com["cost"] > 0  # the dip moved the car


def test_resume_runs_only_what_is_missing(write, tmp_path: Path, stable) -> None:
    spec = load_batch(write(MIXED))
    first = run_batch(spec, tmp_path, workers=0, progress=False)
    vehicles = load_vehicles(Path(first.out_dir))
    out = Path(first.out_dir)
    gone = first.table["episode_id"].iloc[1]
    [journal] = (out / JOURNAL).iterdir()  # killed after its log, before its journal line
    lines = journal.read_bytes().splitlines(keepends=True)
    journal.write_bytes(b"".join(line for line in lines if gone.encode() not in line))
    again = run_batch(spec, tmp_path, workers=0, progress=False)
    assert (again.ran, again.skipped) == (1, len(spec.episodes()) - 1)
    resumed = load_vehicles(out)
    assert not resumed.duplicated(["episode_id", "vehicle"]).any()
    pd.testing.assert_frame_equal(_no_volatile(resumed, stable), _no_volatile(vehicles, stable))
    assert len(resumed) == len(vehicles)


def test_sumo_platoon_takes_each_car_from_its_route(write, tmp_path: Path) -> None:
    route = data_dir("routes") / "platoon5_dip.rou.xml"
    text = f"""
    [batch]
    name = "sumo_platoon"
    [[scenarios]]
    name = "dip"
    kind = "platoon"
    route = "{route}"
    duration_s = 1.0
    [[controllers]]
    kind = "linear"
    """
    rep = run_batch(load_batch(write(text)), tmp_path, workers=0, progress=False)
    row = rep.table.iloc[0]
    assert row["status"] == "ok" and row["steps"] == 10
    cars = load_vehicles(Path(rep.out_dir)).sort_values("vehicle_index")
    platoon = load_platoon(route)
    assert cars["vehicle"].tolist() == list(platoon.vehicles)
    named = [c or "linear" for c in platoon.controllers]
    assert cars["controller_kind"].tolist() == named
    assert row["platoon_vehicles"] == len(platoon.vehicles)
    assert len(row["r_e"].split(",")) == len(platoon.vehicles) - 1  # cars 2..N


@pytest.mark.parametrize(
    ("table", "words"),
    [
        ("n = 0", ["n", ">= 1"]),
        ("n = 2\nroute = 'x.rou.xml'", ["route"]),
        ("n = 2\nwobble = 1", ["wobble", "allowed"]),
        (
            "n = 2\ndisturbance = {kind = 'wobble'}",
            ["disturbance: kind", "'dip', 'brake', 'sinusoid'"],
        ),
        ("n = 2\ndisturbance = {kind = 'dip', depth = 30.0}", ["backwards", "depth"]),
        ("n = 2\ncontrollers = [{kind = 'mpc'}]", ["controllers", "1 tables", "2 cars"]),
        ("n = 1\ncontrollers = [{kind = 'nope'}]", ["controllers[0]", "nope"]),
        ("n = 1\nplants = [{kind = 'com', delay = 'x'}]", ["plants[0]", "delay", "number"]),
        ("n = 2\nsensor = {v2v_lag = 0.1}", ["sensor", "v2v_lag", "v2v_delay"]),
        ("n = 2\nx0 = [1.0, 2.0]", ["x0", "list of 3"]),
    ],
)
def test_parse_errors_are_one_line(write, table: str, words: list[str]) -> None:
    text = (
        "[batch]\nname = 'bad'\n[[scenarios]]\nname = 's'\nkind = 'platoon'\nv0 = 20.0\n"
        f"{table}\n[[controllers]]\nkind = 'linear'\n"
    )
    path = write(text)
    with pytest.raises(UserInputError) as err:
        load_batch(path)
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg and "[[scenarios]] #1" in msg
    for word in words:
        assert word in msg, msg


def test_cli_parse_error_exits_2_without_traceback(write, tmp_path: Path) -> None:
    path = write(
        "[batch]\nname = 'bad'\n[[scenarios]]\nname = 's'\nkind = 'platoon'\nn = -1\n"
        "[[controllers]]\nkind = 'linear'\n"
    )
    cmd = [sys.executable, "-m", "sumo_acc.cli", "batch", str(path), "--out", str(tmp_path)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "n must be" in proc.stderr
