"""The JAX backend against the SB3 reference: env, losses and updates, seeds, files, resume."""

import csv
import importlib.util
import json
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from stable_baselines3.common.logger import configure

from sumo_acc.cli import main
from sumo_acc.controllers import make_controller
from sumo_acc.controllers.drl import DRLConfig, load_actor, numpy_actor
from sumo_acc.envs.com_env import CarFollowingEnv
from sumo_acc.experiment import com_episode
from sumo_acc.params import TRAINING_RANGE, ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.rl import jax_env
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.evaluation import (
    com_episode_costs,
    episode_costs,
    selection_figures,
    selection_states,
    validation_states,
)
from sumo_acc.rl.jax_backend import (
    JAX_STATE,
    Batch,
    Schedule,
    build_policy,
    ddpg_update,
    env_step,
    initial_carry,
    load_carry,
    train_burst,
)
from sumo_acc.rl.jax_policy import from_sb3, to_sb3
from sumo_acc.rl.reference import ipo_costs
from sumo_acc.rl.train import (
    BEST,
    CHECKPOINT,
    EVAL_CSV,
    RUN_JSON,
    SNAPSHOTS,
    build_model,
    make_env,
)

P = ACCParams()
ROOT = Path(__file__).resolve().parents[2]


def test_jax_env_transitions_equal_the_gym_env():
    rng = np.random.default_rng(0)
    env = CarFollowingEnv(P)
    step = jax.jit(lambda x, a: jax_env.step(x, a, P))
    for _ in range(20):
        x0 = TRAINING_RANGE.sample(rng)
        obs, _ = env.reset(options={"x0": x0})
        x = jnp.asarray(obs)
        for _ in range(30):
            action = rng.uniform(-1.2, 1.2, size=1).astype(np.float32)  # clipping included
            obs, reward, terminated, truncated, _ = env.step(action)
            x, r = step(x, jnp.asarray(action))
            assert not terminated
            np.testing.assert_allclose(np.asarray(x), obs, rtol=1e-5, atol=1e-5)
            assert float(r) == pytest.approx(reward, rel=1e-5, abs=1e-6)
            x = jnp.asarray(obs)  # compare single transitions, from the gym env's state


SHIPPED = dict(
    batch_norm=False,
    batch_size=64,
    tau=0.005,
    actor_lr=3e-4,
    pin_equilibrium=True,
    reward_critic=True,
    learning_starts=0,
)
VARIANTS = {
    "plain": dict(batch_norm=False, batch_size=64, learning_starts=0),
    "reward-critic": dict(SHIPPED, pin_equilibrium=False),
    "pinned": dict(SHIPPED, reward_critic=False),
    "shipped": SHIPPED,
    "pinned-dead-zone": dict(SHIPPED, dead_zone=0.3),
}


def _function(name, actor, critic, batch):
    """The network ``name`` (its parameters as argument) on the batch, as a numpy array."""
    if name.startswith("actor"):
        return lambda p: np.asarray(actor.apply_fn(p, batch.obs))
    return lambda p: np.asarray(critic.apply_fn(p, batch.obs, batch.act))


def _fill_replay(model, env, n=300):
    """SB3's replay filled with real env transitions under random actions."""
    rng = np.random.default_rng(1)
    obs = env.reset()
    for _ in range(n):
        action = rng.uniform(-1, 1, size=(1, 1)).astype(np.float32)
        nxt, reward, done, infos = env.step(action)
        real_next = infos[0]["terminal_observation"][None] if done[0] else nxt
        model.replay_buffer.add(obs, real_next, action, reward, done, infos)
        obs = nxt
    return model.replay_buffer


@pytest.mark.parametrize("variant", VARIANTS, ids=list(VARIANTS))
def test_losses_and_updates_equal_sb3_on_the_same_batch(tiny_config, variant):
    """Same weights, same batch: SB3's DDPG.train and the JAX update give the same step."""
    config = tiny_config(**VARIANTS[variant])
    env = make_env(P, 1, None, 0)
    model = build_model(config, env, P)
    model.set_logger(configure(None, [""]))
    policy, key = build_policy(config, P)
    template = {
        "actor": policy.actor_state.params,
        "actor_target": policy.actor_state.target_params,
        "qf": policy.qf_state.params,
        "qf_target": policy.qf_state.target_params,
    }
    trees = from_sb3(model.policy, template)
    actor = policy.actor_state.replace(params=trees["actor"], target_params=trees["actor_target"])
    critic = policy.qf_state.replace(params=trees["qf"], target_params=trees["qf_target"])
    buf = _fill_replay(model, env)
    before = trees
    for k in range(3):
        np.random.seed(100 + k)
        idx = np.random.randint(0, buf.pos, size=config.batch_size)
        batch = Batch(
            jnp.asarray(buf.observations[idx, 0]),
            jnp.asarray(buf.actions[idx, 0]),
            jnp.asarray(buf.rewards[idx, 0]),
            jnp.asarray(buf.next_observations[idx, 0]),
        )
        np.random.seed(100 + k)  # SB3 samples the same indices
        model.train(gradient_steps=1, batch_size=config.batch_size)
        actor, critic, losses, key = ddpg_update(
            actor, critic, batch, config.gamma, config.tau, key
        )
        logged = model.logger.name_to_value
        # SBX's critic loss is 0.5 * MSE, SB3's the MSE
        assert 2 * float(losses[0]) == pytest.approx(logged["train/critic_loss"], rel=1e-5)
        assert float(losses[1]) == pytest.approx(logged["train/actor_loss"], rel=1e-5, abs=1e-7)
        after = from_sb3(model.policy, template)
        ours = {
            "actor": actor.params,
            "actor_target": actor.target_params,
            "qf": critic.params,
            "qf_target": critic.target_params,
        }
        # Compared as functions on the batch, relative to how far the update moved them: Adam
        # divides by the root of the second moment, so a gradient at float32 noise level (a
        # cancellation, e.g. the pinned actor's h(x) - h(0), exact 0 for its output bias)
        # moves a weight by up to lr in either framework without changing the function.
        for name in ours:
            f = _function(name, actor, critic, batch)
            moved = np.max(np.abs(f(after[name]) - f(before[name])))
            assert moved > 0, name
            np.testing.assert_allclose(
                f(ours[name]), f(after[name]), rtol=0, atol=2e-2 * moved + 1e-7, err_msg=name
            )
        before = after
    env.close()


def test_weights_round_trip_and_the_controller_acts_like_the_jax_actor(tiny_config):
    config = tiny_config(batch_norm=False, pin_equilibrium=True, dead_zone=0.2)
    policy, _ = build_policy(config, P)
    model = build_model(config, make_env(P, 1, None, 0), P)
    state = policy.actor_state
    to_sb3(model.policy, state.params, policy.qf_state.params)
    obs = np.random.default_rng(2).uniform(-5, 5, size=(50, 3)).astype(np.float32)
    ours = np.asarray(state.apply_fn(state.params, jnp.asarray(obs)))
    np.testing.assert_allclose(numpy_actor(model.policy)(obs), ours, rtol=1e-5, atol=1e-6)
    assert float(state.apply_fn(state.params, jnp.zeros((1, 3)))[0, 0]) == pytest.approx(
        P.u_to_action(0.0), abs=1e-6
    )


def _run(tmp_path, name, *extra):
    out = tmp_path / name
    assert main([*_args(out), *extra]) == 0
    return out


def _args(out):
    return [
        "train",
        "--backend",
        "jax",
        "--out",
        str(out),
        "--steps",
        "1200",
        "--learning-starts",
        "300",
        "--eval-every",
        "400",
        "--n-val",
        "2",
        "--buffer-size",
        "5000",
        "--batch-size",
        "32",
        "--train-freq",
        "4",
        "--no-batch-norm",
        "--pin-equilibrium",
        "--reward-critic",
        "--policy-avg",
        "0.99",
        "--no-progress",
        "--no-tensorboard",
    ]


def _rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def _state(out):
    config = TrainConfig.from_dict(json.loads((out / "config.json").read_text()))
    policy, key = build_policy(config, P)
    return load_carry(out / JAX_STATE, initial_carry(policy, key, Schedule.of(config, P)))


@pytest.fixture(scope="module")
def jax_run(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("jax"), "a", "--seed", "5", "--noise-type", "ou")


def test_cli_end_to_end_files_and_agent(jax_run):
    out = jax_run
    for name in (BEST, CHECKPOINT, JAX_STATE, EVAL_CSV, RUN_JSON, "train.monitor.csv"):
        assert (out / name).is_file(), name
    assert (out / BEST).with_suffix(".npz").is_file()  # the torch-free actor beside the zip
    rows = _rows(out / EVAL_CSV)
    assert [int(r["steps"]) for r in rows] == [400, 800, 1200]
    run = json.loads((out / RUN_JSON).read_text())
    assert run["backend"] == "jax" and run["seed"] == 5 and run["steps"] == 1200
    assert "git_revision" in run and "jax" in run["jax_versions"] and run["steps_per_s"] > 0
    costs = [float(r["val_cost"]) for r in rows] + [float(r["val_cost_avg"]) for r in rows]
    assert run["best_val_cost"] == pytest.approx(min(costs))
    # the agent file works unchanged in the DRL controller, and scores what validation said
    ctrl = make_controller(DRLConfig(agent=out / BEST))
    assert com_episode(ctrl, [5.0, 5.0, 0.0]).summary["status"] == "ok"
    cost = episode_costs(ctrl.actor, validation_states(2)).mean()
    assert cost == pytest.approx(run["best_val_cost"], rel=1e-9)
    episodes = _rows_monitor(out / "train.monitor.csv")
    assert len(episodes) == 6 and all(int(e["l"]) == 200 for e in episodes)


def _rows_monitor(path):
    lines = path.read_text().splitlines()
    return list(csv.DictReader(lines[1:]))


def test_same_seed_same_agent(jax_run, tmp_path):
    again = _run(tmp_path, "b", "--seed", "5", "--noise-type", "ou")
    other = _run(tmp_path, "c", "--seed", "6", "--noise-type", "ou")
    a, b, c = (jax.tree.leaves(_state(o)) for o in (jax_run, again, other))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


def test_logged_losses_are_each_chunks_mean(jax_run):
    """progress.csv logs chunk means: weighted by the chunks' updates they sum to the run's."""
    rows = [r for r in _rows(jax_run / "progress.csv") if r["train/critic_loss"]]
    updates = np.diff([0] + [int(r["train/n_updates"]) for r in rows])
    logged = np.array([[float(r["train/critic_loss"]), float(r["train/actor_loss"])] for r in rows])
    total = np.asarray(_state(jax_run).losses, dtype=float) * [2.0, 1.0]  # critic on SB3's scale
    assert len(rows) == 3 and (updates > 0).all()
    np.testing.assert_allclose((logged * updates[:, None]).sum(axis=0), total, rtol=1e-5)
    assert json.loads((jax_run / RUN_JSON).read_text())["loss_log"] == "chunk mean"


def test_resume_continues_bit_for_bit(jax_run, tmp_path):
    """800 transitions, then --resume to 1200: the same run as 1200 in one go.

    (Without --lr-decay: the schedule follows --steps, which differs between the two.)
    """
    part = _run(tmp_path, "r", "--seed", "5", "--noise-type", "ou", "--steps", "800")
    _run(tmp_path, "r", "--seed", "5", "--noise-type", "ou", "--resume")
    a, b = jax.tree.leaves(_state(jax_run)), jax.tree.leaves(_state(part))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert [r["val_cost"] for r in _rows(part / EVAL_CSV)] == [
        r["val_cost"] for r in _rows(jax_run / EVAL_CSV)
    ]


def test_learning_rates_follow_sb3s_linear_decay(tiny_config):
    config = tiny_config(batch_norm=False, lr_decay=True, actor_lr=3e-4, total_steps=1000)
    sched = Schedule.of(config, P)
    policy, key = build_policy(config, P)
    carry = initial_carry(policy, key, sched)._replace(
        t=jnp.int32(300), size=jnp.int32(sched.buffer_size)
    )
    after = jax.jit(lambda c: train_burst(c, sched))(carry)
    progress = 1 - 300 / 1000
    lr = {
        "actor": after.actor.opt_state.hyperparams["learning_rate"],
        "critic": after.critic.opt_state.hyperparams["learning_rate"],
    }
    assert float(lr["actor"]) == pytest.approx(3e-4 * progress, rel=1e-6)
    assert float(lr["critic"]) == pytest.approx(config.critic_lr * progress, rel=1e-6)
    assert int(after.trained_at) == 300 and int(after.n_updates) == config.train_freq


@pytest.mark.parametrize("noise_type", ["normal", "ou"])
def test_exploration_noise_has_the_configured_std_and_correlation(tiny_config, noise_type):
    """Before learning_starts the action is uniform; the noise process is SB3's."""
    config = tiny_config(batch_norm=False, noise_std=0.2, noise_type=noise_type, noise_corr_s=0.5)
    sched = Schedule.of(config, P)
    policy, key = build_policy(config, P)
    carry = initial_carry(policy, key, sched)

    def step(c, _):
        c, _ = env_step(c, sched, P)
        return c, c.noise[0]

    _, noise = jax.jit(lambda c: jax.lax.scan(step, c, None, length=20_000))(carry)
    # per episode, from step 30 on: OU starts from 0 at each reset, (1 - 0.2)^60 of it is left
    noise = np.asarray(noise).reshape(-1, P.n_steps)[:, 30:-1]
    sigma = 0.2 * 2 / (P.u_max - P.u_min)  # [action units]
    lag1 = np.mean(noise[:, 1:] * noise[:, :-1]) / np.mean(noise**2)
    assert np.std(noise) == pytest.approx(sigma, rel=0.05)
    assert lag1 == pytest.approx(1 - P.dt / 0.5 if noise_type == "ou" else 0.0, abs=0.05)


def test_ctrl_c_stops_after_the_chunk_with_a_resumable_checkpoint(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    args = _args(out)
    args[args.index("--steps") + 1] = "400000"
    proc = subprocess.Popen(
        [sys.executable, "-m", "sumo_acc.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 240
    while not (out / EVAL_CSV).exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
    assert (out / EVAL_CSV).exists(), proc.communicate()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    report = json.loads(stdout)
    assert report["interrupted"] and report["steps"] % 400 == 0 and report["steps"] < 400_000
    run = json.loads((out / RUN_JSON).read_text())
    assert run["interrupted"] and run["steps"] == report["steps"]
    assert int(_state(out).t) == report["steps"]


SHIPPED_RECIPE = ("--lr-decay", "--noise-std", "0.2", "--tau", "0.005", "--actor-lr", "3e-4")


def test_shipped_recipe_same_seed_same_curve_and_snapshots_change_nothing(tmp_path):
    """The README recipe's options (lr decay, white noise, averaging): a run is reproducible,
    and keeping snapshots does not change it; every snapshot scores what eval.csv says."""
    plain = _run(tmp_path, "plain", "--seed", "3", *SHIPPED_RECIPE)
    snap = _run(tmp_path, "snap", "--seed", "3", *SHIPPED_RECIPE, "--snapshots")
    a, b = (jax.tree.leaves(_state(o)) for o in (plain, snap))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    rows = _rows(snap / EVAL_CSV)
    plain_rows = _rows(plain / EVAL_CSV)
    assert [(r["val_cost"], r["val_cost_avg"]) for r in rows] == [
        (r["val_cost"], r["val_cost_avg"]) for r in plain_rows
    ]
    files = sorted(p.name for p in (snap / SNAPSHOTS).glob("*.zip"))
    assert files == [f"{int(r['steps']):09d}_{k}.zip" for r in rows for k in ("avg", "live")]
    val = validation_states(2)
    for r in rows:
        for kind, column in (("live", "val_cost"), ("avg", "val_cost_avg")):
            actor = load_actor(snap / SNAPSHOTS / f"{int(r['steps']):09d}_{kind}.zip")
            assert com_episode_costs(actor, val).mean() == pytest.approx(float(r[column]), 1e-6)
    run = json.loads((snap / RUN_JSON).read_text())
    assert run["config"]["snapshots"] and run["command"] and run["machine"]["platform"]
    assert not list(plain.glob(SNAPSHOTS))
    # scripts/ship_agent.py --select grids takes the snapshot of the lowest selection score
    spec = importlib.util.spec_from_file_location("ship_agent", ROOT / "scripts" / "ship_agent.py")
    ship = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ship)
    cache = data_dir("agents") / "selection_ipo_reference.json"
    chosen = ship.select_snapshot([ship.summarise_run(snap)], cache)
    states = selection_states()
    ipo = {k: float(ipo_costs(x, cache).mean()) for k, x in states.items()}
    scores = {
        p.name: selection_figures(load_actor(p), states, ipo)["score"]
        for p in (snap / SNAPSHOTS).glob("*.zip")
    }
    assert chosen["selection"]["snapshot"] == min(scores, key=scores.get)
    assert chosen["agent_file"] == str(snap / SNAPSHOTS / min(scores, key=scores.get))
