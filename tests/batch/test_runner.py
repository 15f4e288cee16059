"""The batch runner: results equal single episodes, failures recorded, resume, process pool."""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sumo_acc.batch import WorkerPool, load_batch, load_episodes, load_trajectory, run_batch
from sumo_acc.batch.cache import cached_controller
from sumo_acc.batch.runner import run_batches
from sumo_acc.cli import main
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.experiment import com_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig


def test_serial_run_matches_single_episodes(small_batch: Path, tmp_path: Path) -> None:
    spec = load_batch(small_batch)
    rep = run_batch(spec, tmp_path, workers=0, progress=False)
    df = load_episodes(rep.out_dir)
    assert len(df) == rep.planned == 8 and rep.failed == 0
    assert (df["status"] == "ok").all() and (df["steps"] == 10).all()
    params = ACCParams(episode_s=1.0)
    for row in df.itertuples():
        res = com_episode(
            MPCConfig(horizon=row.horizon),
            (row.e0, row.ev0, row.a0),
            COMConfig(delay=row.delay),
            params=params,
        )
        assert row.cost == pytest.approx(res.summary["cost"], rel=1e-9)
        traj = load_trajectory(rep.out_dir, row.episode_id)
        assert len(traj) == 10 and traj["cost"].sum() == pytest.approx(row.cost, rel=1e-12)
    # provenance and config in every row
    assert df["git_revision"].str.len().min() > 0 and df["versions"].str.contains("casadi").all()
    assert set(df["seed"]) == {0}


@pytest.mark.parametrize("workers", [0, 2], ids=["in-process", "pool"])
def test_failing_episode_is_recorded_and_the_rest_finish(write, tmp_path: Path, workers) -> None:
    # IPO with a 5-step plan in a 10-step episode raises at step 5: a real run-time failure.
    path = write("""
        [batch]
        name = "fails"
        [params]
        episode_s = 1.0
        [[scenarios]]
        name = "pair"
        kind = "com"
        x0 = [[5.0, 5.0, 0.0], [0.0, 0.0, 0.0]]
        [[controllers]]
        kind = "ipo"
        n_steps = [5, 10]
        """)
    rep = run_batch(load_batch(path), tmp_path, workers=workers, progress=False)
    df = rep.table
    assert len(df) == 4 and rep.failed == 2
    failed = df[df["status"] == "failed"]
    assert set(failed["n_steps"]) == {5}
    assert failed["error"].str.contains("IPO plan covers 5 steps").all()
    assert failed["traceback"].str.contains("RuntimeError").all()
    ok = df[df["status"] == "ok"]
    assert len(ok) == 2 and np.isfinite(ok["cost"]).all() and (ok["error"] == "").all()
    # a rerun skips everything, failed ones included; --retry-failed reruns just those
    again = run_batch(load_batch(path), tmp_path, workers=0, progress=False)
    assert again.ran == 0 and len(again.table) == 4
    retry = run_batch(load_batch(path), tmp_path, workers=0, progress=False, retry_failed=True)
    assert retry.ran == 2 and len(retry.table) == 4
    manifest = json.loads((Path(retry.out_dir) / "batch.json").read_text())
    assert [r["ran"] for r in manifest["runs"]] == [4, 0, 2]  # every run's timing is kept
    assert manifest["wall_s_all_runs"] == pytest.approx(sum(r["wall_s"] for r in manifest["runs"]))


def test_resume_skips_done_episodes_without_duplicates(
    small_batch: Path, tmp_path: Path, stable
) -> None:
    spec = load_batch(small_batch)
    full = run_batch(spec, tmp_path / "full", workers=0, progress=False).table
    seen = []

    class Stop(Exception):
        pass

    def stop_after_three(ep, outcome):
        seen.append(ep.id)
        if len(seen) == 3:
            raise Stop

    with pytest.raises(Stop):
        run_batch(spec, tmp_path / "part", workers=0, progress=False, on_result=stop_after_three)
    assert len(load_episodes(tmp_path / "part" / "small")) == 3
    rep = run_batch(spec, tmp_path / "part", workers=0, progress=False)
    assert rep.skipped == 3 and rep.ran == 5
    pd.testing.assert_frame_equal(stable(rep.table), stable(full))


def test_process_pool_equals_serial(small_batch: Path, tmp_path: Path, stable) -> None:
    spec = load_batch(small_batch)
    a, b = tmp_path / "a", tmp_path / "b"
    serial = run_batch(spec, a, workers=0, progress=False).table
    pooled = run_batch(spec, b, workers=2, progress=False).table
    pd.testing.assert_frame_equal(stable(pooled), stable(serial))
    assert os.getpid() not in set(pooled["pid"]) and pooled["pid"].nunique() <= 2  # workers ran
    for eid in serial["episode_id"]:  # a worker encodes its log: the same file, to the byte
        files = [root / "small" / "trajectories" / f"{eid}.parquet" for root in (a, b)]
        assert files[0].read_bytes() == files[1].read_bytes()
    # controllers are built once per process: the other rows of a process report build_s = 0
    built = pooled.groupby(["pid", "controller"])["build_s"].apply(lambda s: int((s > 0).sum()))
    assert (built <= 1).all()


def test_controller_cache_reuses_solvers() -> None:
    p = ACCParams(episode_s=0.7)  # a key no other test of this process has used
    a, build_a = cached_controller(MPCConfig(horizon=0.3), p)
    b, build_b = cached_controller(MPCConfig(horizon=0.3), p)
    c, _ = cached_controller(MPCConfig(horizon=0.4), p)
    assert a is b and build_a > 0 and build_b == 0.0 and c is not a


def test_cli_batch(small_batch: Path, tmp_path: Path, capsys) -> None:
    code = main(
        ["batch", str(small_batch), "--out", str(tmp_path), "--workers", "0", "--no-progress"]
    )
    out = capsys.readouterr().out
    assert code == 0
    assert "small: 8 episodes" in out and "mpc h=0.5" in out
    assert (tmp_path / "small" / "episodes.parquet").is_file()
    assert (tmp_path / "small" / "batch.json").is_file()


def test_lead_acceleration_matches_closed_form(write, tmp_path: Path) -> None:
    # Ego held at its speed would see e_v fall by a_lead * t; with a controller the batch row
    # must equal the library episode with the same constant lead acceleration.
    path = write("""
        [batch]
        name = "braking"
        [params]
        episode_s = 2.0
        [[scenarios]]
        name = "lead brakes"
        kind = "com"
        x0 = [0.0, 0.0, 0.0]
        v0 = 20.0
        lead_accel = -1.0
        [[controllers]]
        kind = "mpc"
        horizon = 1.0
        """)
    rep = run_batch(load_batch(path), tmp_path, workers=0, progress=False)
    row = rep.table.iloc[0]
    res = com_episode(
        MPCConfig(horizon=1.0),
        (0.0, 0.0, 0.0),
        params=ACCParams(episode_s=2.0),
        lead_accel=lambda t: -1.0,
    )
    assert row["cost"] == pytest.approx(res.summary["cost"], rel=1e-12)
    traj = load_trajectory(rep.out_dir, row["episode_id"])
    np.testing.assert_allclose(traj["v_lead"], 20.0 - 1.0 * traj["t"], atol=1e-12)


def test_batches_in_one_stream_equal_separate_runs(small_batch: Path, tmp_path: Path, stable):
    a = load_batch(small_batch)
    b = dataclasses.replace(a, name="small_b", params=ACCParams(episode_s=0.5))
    finished: list[str] = []
    with WorkerPool(2) as pool:
        reports = run_batches(
            [a, b],
            tmp_path / "stream",
            pool=pool,
            progress=False,
            on_batch=lambda r: finished.append(r.name),
        )
    assert finished == ["small", "small_b"] and [r.ran for r in reports] == [8, 8]
    for spec, rep in zip((a, b), reports, strict=True):
        alone = run_batch(spec, tmp_path / "alone", workers=0, progress=False).table
        pd.testing.assert_frame_equal(stable(rep.table), stable(alone))
        assert load_episodes(rep.out_dir)["episode_id"].tolist() == alone["episode_id"].tolist()


def test_a_stream_hands_out_the_traffic_episodes_first_each_part_in_order() -> None:
    from sumo_acc.batch.runner import long_first
    from sumo_acc.paths import data_dir

    files = ("sec4_4_hfm_speeds.toml", "sec4_5_hfm_cycles.toml", "sec4_1_single.toml")
    episodes = [ep for f in files for ep in load_batch(data_dir("experiments") / f).episodes()]
    ordered = long_first(episodes)
    kinds = [ep.case.kind for ep in ordered]
    n_sumo = kinds.count("sumo")
    assert n_sumo and kinds[:n_sumo] == ["sumo"] * n_sumo and "sumo" not in kinds[n_sumo:]
    assert sorted(ordered, key=episodes.index) == episodes  # a permutation of the stream
    for part in (ordered[:n_sumo], ordered[n_sumo:]):
        assert part == sorted(part, key=episodes.index)  # each part in the files' order


def _fork_server_pid() -> int | None:
    from multiprocessing import forkserver

    return forkserver._forkserver._forkserver_pid  # type: ignore[attr-defined]


def test_a_started_pool_boots_in_the_background_and_the_released_server_exits(
    small_batch: Path, tmp_path: Path, stable
) -> None:
    from sumo_acc.batch.runner import release_fork_server

    spec = load_batch(small_batch)
    with WorkerPool(2) as pool:
        pool.start()  # returns at once; the pool takes its workers at its first use
        pids = pool.pids()
        assert len(set(pids)) == 2 and all(Path(f"/proc/{pid}").exists() for pid in pids)
        server = _fork_server_pid()
        assert server is not None
        first = run_batch(spec, tmp_path / "a", pool=pool, progress=False).table
    thread = release_fork_server()
    assert thread is not None
    thread.join(30)
    assert _fork_server_pid() is None and not Path(f"/proc/{server}").exists()
    with WorkerPool(2) as pool:  # a new pool starts a new fork server
        again = run_batch(spec, tmp_path / "b", pool=pool, progress=False).table
    assert _fork_server_pid() not in (None, server)
    pd.testing.assert_frame_equal(stable(again), stable(first))
