import csv
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG

from sumo_acc.controllers import make_controller
from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.params import GRIDS, TRAINING_RANGE
from sumo_acc.rl import episode_costs, train, validation_states
from sumo_acc.rl.evaluation import sb3_batch_policy
from sumo_acc.rl.train import BEST, CHECKPOINT, EVAL_CSV, REPLAY, RUN_JSON


def _rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, tiny_config):
    out = tmp_path_factory.mktemp("run")
    train(
        tiny_config(total_steps=2_000, learning_starts=500, eval_every=500, seed=1),
        out,
        progress_bar=False,
    )
    return out


def test_end_to_end_outputs(run_dir):
    for name in (BEST, CHECKPOINT, REPLAY, EVAL_CSV, RUN_JSON, "train.monitor.csv", "progress.csv"):
        assert (run_dir / name).is_file(), name
    rows = _rows(run_dir / EVAL_CSV)
    assert [int(r["steps"]) for r in rows] == [500, 1000, 1500, 2000]
    costs = [float(r["val_cost"]) for r in rows]
    assert all(np.isfinite(costs))
    assert float(rows[-1]["best_val_cost"]) == pytest.approx(min(costs))
    run = json.loads((run_dir / RUN_JSON).read_text())
    assert run["steps"] == 2000 and run["seed"] == 1 and not run["interrupted"]
    assert run["best_val_cost"] == pytest.approx(min(costs))
    assert run["config"]["batch_norm"] is True and "git_revision" in run and "versions" in run
    # SB3 Monitor: undiscounted (clipped) reward per training episode of 200 steps
    lines = (run_dir / "train.monitor.csv").read_text().splitlines()
    episodes = list(csv.DictReader(lines[1:]))
    assert len(episodes) == 10 and all(int(e["l"]) == 200 for e in episodes)
    assert all(-200.0 <= float(e["r"]) <= 0.0 for e in episodes)


def test_best_model_is_the_validated_one(run_dir):
    best = DDPG.load(run_dir / BEST, device="cpu")
    cost = episode_costs(sb3_batch_policy(best), validation_states(2)).mean()
    run = json.loads((run_dir / RUN_JSON).read_text())
    assert cost == pytest.approx(run["best_val_cost"], rel=1e-9)


def test_trained_agent_runs_as_controller(run_dir):
    ctrl = make_controller(DRLConfig(agent=run_dir / BEST))
    res = com_episode(ctrl, [5.0, 5.0, 0.0])
    assert res.summary["status"] == "ok" and res.summary["steps"] == 200
    # the controller's episode cost is the evaluator's (same env, same policy)
    best = DDPG.load(run_dir / BEST, device="cpu")
    ref = episode_costs(sb3_batch_policy(best), np.array([[5.0, 5.0, 0.0]]))[0]
    assert res.summary["cost"] == pytest.approx(ref, rel=1e-5)


def test_resume_continues(run_dir, tiny_config, tmp_path):
    import shutil

    out = tmp_path / "resumed"
    shutil.copytree(run_dir, out)
    res = train(
        tiny_config(total_steps=2_500, learning_starts=500, eval_every=500, seed=1),
        out,
        resume=True,
        progress_bar=False,
    )
    assert res.steps == 2500 and not res.interrupted
    assert [int(r["steps"]) for r in _rows(out / EVAL_CSV)][-2:] == [2000, 2500]
    run = json.loads((out / RUN_JSON).read_text())
    assert run["wall_s"] > json.loads((run_dir / RUN_JSON).read_text())["wall_s"]


def test_resume_refuses_other_config_and_fresh_run_refuses_old_dir(run_dir, tiny_config, tmp_path):
    with pytest.raises(UserInputError, match="different configuration"):
        train(
            tiny_config(total_steps=2_500, learning_starts=500, eval_every=500, seed=2),
            run_dir,
            resume=True,
            progress_bar=False,
        )
    with pytest.raises(UserInputError, match="already holds"):
        train(tiny_config(), run_dir, progress_bar=False)
    with pytest.raises(UserInputError, match="no checkpoint"):
        train(tiny_config(), tmp_path / "empty", resume=True, progress_bar=False)


def _all_weights(path):
    """Actor, critic, both targets and their batch-norm statistics (the policy's whole state)."""
    return list(DDPG.load(path, device="cpu").policy.state_dict().values())


SHIPPED_OPTIONS = {
    "batch_norm": False,
    "pin_equilibrium": True,
    "reward_critic": True,
    "policy_avg": 0.99,
    "noise_std": 0.2,
}


@pytest.mark.parametrize("extra", [{}, SHIPPED_OPTIONS], ids=["paper", "engineered"])
def test_same_seed_same_agent(tiny_config, tmp_path, extra):
    runs = {}
    for name, seed in (("a", 5), ("b", 5), ("c", 6)):
        train(
            tiny_config(total_steps=700, learning_starts=300, seed=seed, **extra),
            tmp_path / name,
            progress_bar=False,
            tensorboard=False,
        )
        runs[name] = _all_weights(tmp_path / name / CHECKPOINT)
    assert all(th.equal(x, y) for x, y in zip(runs["a"], runs["b"], strict=True))
    assert not all(th.equal(x, y) for x, y in zip(runs["a"], runs["c"], strict=True))


@pytest.mark.parametrize("algo", ["td3", "sac"])
def test_other_algorithms_train_and_control(algo, tiny_config, tmp_path):
    res = train(
        tiny_config(algo=algo, total_steps=500, eval_every=500),
        tmp_path,
        progress_bar=False,
        tensorboard=False,
    )
    assert np.isfinite(res.best_val_cost)
    ctrl = make_controller(DRLConfig(agent=tmp_path / BEST))
    assert com_episode(ctrl, [0.0, 0.0, 0.0]).summary["status"] == "ok"


def test_validation_set_is_fixed_and_from_the_training_range():
    a, b = validation_states(), validation_states()
    np.testing.assert_array_equal(a, b)
    assert np.all(a >= TRAINING_RANGE.low) and np.all(a <= TRAINING_RANGE.high)
    grid = np.vstack([g.states() for g in GRIDS.values()])
    assert not any(np.any(np.all(np.isclose(grid, s), axis=1)) for s in a)


def test_ctrl_c_leaves_a_usable_checkpoint(tmp_path):
    out = tmp_path / "run"
    cmd = [
        sys.executable,
        "-c",
        # SIGINT as in a terminal, however this test run was started (tests/batch/conftest.py)
        "import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
        "from sumo_acc.cli import main; sys.exit(main())",
        "train",
        "--out",
        str(out),
        "--steps",
        "200000",
        "--learning-starts",
        "200",
        "--eval-every",
        "300",
        "--n-val",
        "1",
        "--buffer-size",
        "5000",
        "--no-progress",
        "--no-tensorboard",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 240
    while not (out / EVAL_CSV).exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.5)
    assert (out / EVAL_CSV).exists(), proc.communicate()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    report = json.loads(stdout)
    assert report["interrupted"] and 300 <= report["steps"] < 200_000
    model = DDPG.load(out / CHECKPOINT, device="cpu")
    assert model.num_timesteps == report["steps"]
    assert json.loads((out / RUN_JSON).read_text())["interrupted"] is True
    assert os.path.getsize(out / REPLAY) > 0


def test_actor_average_is_the_closed_form_ema():
    from torch import nn

    from sumo_acc.rl.train import ActorAverage

    net = nn.Sequential(nn.Linear(3, 4), nn.BatchNorm1d(4))
    start = [t.detach().clone() for t in net.state_dict().values() if t.is_floating_point()]
    avg = ActorAverage(net, decay=0.9)
    with th.no_grad():
        for p in net.parameters():
            p.add_(1.0)
    avg.update(3)  # three transitions since the last blend: weight 1 - 0.9**3
    live = [t.detach().clone() for t in net.state_dict().values() if t.is_floating_point()]
    for a, s, v in zip(avg.avg, start, live, strict=True):
        th.testing.assert_close(a, v + (s - v) * 0.9**3)
    with avg.swapped_in():
        inside = [t.detach().clone() for t in net.state_dict().values() if t.is_floating_point()]
    after = [t.detach().clone() for t in net.state_dict().values() if t.is_floating_point()]
    assert all(th.equal(a, b) for a, b in zip(inside, avg.avg, strict=True))
    assert all(th.equal(a, b) for a, b in zip(after, live, strict=True))


def test_actor_average_save_load(tmp_path):
    from torch import nn

    from sumo_acc.rl.train import ActorAverage

    avg = ActorAverage(nn.Linear(3, 4), decay=0.5)
    avg.avg = [t + 1.0 for t in avg.avg]
    avg.save(tmp_path / "a.pt")
    other = ActorAverage(nn.Linear(3, 4), decay=0.5)
    other.load(tmp_path / "a.pt")
    assert all(th.equal(a, b) for a, b in zip(avg.avg, other.avg, strict=True))
    with pytest.raises(UserInputError, match="does not match"):
        ActorAverage(nn.Linear(3, 5), decay=0.5).load(tmp_path / "a.pt")


def test_averaged_actor_is_validated_and_can_be_the_best(tiny_config, tmp_path):
    from sumo_acc.rl.train import AVG, row_cost

    out = tmp_path / "avg"
    cfg = dict(total_steps=1_500, learning_starts=300, eval_every=300, batch_norm=False, seed=3)
    train(tiny_config(policy_avg=0.99, **cfg), out, progress_bar=False, tensorboard=False)
    rows = _rows(out / EVAL_CSV)
    live = [float(r["val_cost"]) for r in rows]
    avg = [float(r["val_cost_avg"]) for r in rows]
    assert all(np.isfinite(live + avg)) and live != avg
    run = json.loads((out / RUN_JSON).read_text())
    assert run["best_val_cost"] == pytest.approx(min(live + avg))
    assert float(rows[-1]["best_val_cost"]) == pytest.approx(min(map(row_cost, rows)))
    # best_model.zip holds whichever actor scored best
    best = DDPG.load(out / BEST, device="cpu")
    cost = episode_costs(sb3_batch_policy(best), validation_states(2)).mean()
    assert cost == pytest.approx(run["best_val_cost"], rel=1e-9)
    # a resumed run restores the average and keeps updating it
    saved = th.load(out / AVG)
    res = train(
        tiny_config(policy_avg=0.99, **{**cfg, "total_steps": 1_800}),
        out,
        resume=True,
        progress_bar=False,
        tensorboard=False,
    )
    assert res.steps == 1_800
    assert not all(th.equal(a, b) for a, b in zip(saved, th.load(out / AVG), strict=True))
    # off by default: the column is blank and nothing extra is written
    train(tiny_config(total_steps=600, batch_norm=False), tmp_path / "off", progress_bar=False)
    assert all(r["val_cost_avg"] == "" for r in _rows(tmp_path / "off" / EVAL_CSV))
    assert not (tmp_path / "off" / AVG).exists()


def test_snapshots_keep_every_validated_actor_and_change_nothing(tiny_config, tmp_path):
    from sumo_acc.controllers.drl import load_actor
    from sumo_acc.rl.train import SNAPSHOTS

    cfg = dict(total_steps=900, learning_starts=300, eval_every=300, batch_norm=False, seed=4)
    kw = dict(progress_bar=False, tensorboard=False)
    train(tiny_config(policy_avg=0.99, snapshots=True, **cfg), tmp_path / "s", **kw)
    train(tiny_config(policy_avg=0.99, **cfg), tmp_path / "p", **kw)
    rows = _rows(tmp_path / "s" / EVAL_CSV)
    cols = [(r["val_cost"], r["val_cost_avg"]) for r in rows]
    assert cols == [(r["val_cost"], r["val_cost_avg"]) for r in _rows(tmp_path / "p" / EVAL_CSV)]
    snaps = tmp_path / "s" / SNAPSHOTS
    for r in rows:
        for kind, column in (("live", "val_cost"), ("avg", "val_cost_avg")):
            actor = load_actor(snaps / f"{int(r['steps']):09d}_{kind}.zip")
            cost = episode_costs(actor, validation_states(2)).mean()
            assert cost == pytest.approx(float(r[column]), rel=1e-6)
    assert len(list(snaps.glob("*.zip"))) == 2 * len(rows)
    assert not (tmp_path / "p" / SNAPSHOTS).exists()
    assert json.loads((tmp_path / "s" / RUN_JSON).read_text())["machine"]["platform"]
