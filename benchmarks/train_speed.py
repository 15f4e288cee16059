"""Training throughput of DDPG on ``sumo_acc/CarFollowing-v0`` and DRL inference speed.

Measures, in one run on this machine (docs/formulation.md section 3; the paper: 1M steps in
37 min on a 16-core desktop with a GPU, i.e. ~450 steps/s):

1. environment transitions per second of training (after ``learning_starts``, warm) for SB3's
   DDPG defaults on the same env (the baseline) and for the paper's settings with the speed
   options of :class:`sumo_acc.rl.TrainConfig` switched one at a time: torch threads, fused
   Adam, ``train_freq`` (update bursts, same 1:1 gradient-step ratio), ``n_envs`` (lockstep envs,
   one batched policy call) and, labelled as changing what is learned, fewer gradient steps per
   transition with larger batches;
2. the bare env step and the DRL controller's 200-step episode (numpy actor);
3. with ``--runs``: wall time until each run's validation cost first came within 5.8 % (and 3 %)
   of the IPO optimum on the same validation states (IPO costs cached in ``--ipo-cache``);
4. the SB3 backend against the JAX backend (``sumo-acc train --backend jax``, docs/rl.md) with
   the shipped recipe, alternating, ``--repeats`` times each: transitions per wall second and per
   CPU second of the process (the latter is what a loaded machine distorts least), and the JAX
   program's cold compile time;
5. with ``--e2e-seeds 0 1 2``: the README's shipped-recipe commands with ``--backend jax`` run
   one after the other as a user runs them (wall clock of each command, JIT and validation
   included), then the normal grid of section 4.2 against IPO for the best seed by validation.

    python benchmarks/train_speed.py [--steps 2000] [--runs RUN ...] [--ipo-cache FILE]
    python benchmarks/train_speed.py --only-backends [--repeats 3] [--e2e-seeds 0 1 2]

The machine load (1-minute load average) is printed before and after: on a shared machine the
figures scale with the CPU share actually obtained, so compare rows of the same run only.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch as th

from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.rl import TrainConfig
from sumo_acc.rl.train import build_model, make_env, row_cost
from sumo_acc.threads import single_threaded_blas

PAPER_STEPS_PER_S = 1_000_000 / (37 * 60)  # docs/formulation.md section 3 [steps/s], reference only


def train_rate(config: TrainConfig | None, steps: int, threads: int) -> float:
    """Transitions per second of ``learn`` after the warm-up (``None``: SB3's DDPG defaults)."""
    from stable_baselines3 import DDPG

    th.set_num_threads(threads)
    params = ACCParams()
    if config is None:
        env = make_env(params, 1, None, 0)
        model = DDPG("MlpPolicy", env, seed=0, device="cpu", learning_starts=200)
    else:
        env = make_env(params, config.n_envs, None, 0)
        model = build_model(config, env, params)
    model.learn(max(400, 2 * model.learning_starts))
    t0 = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    rate = steps / (time.perf_counter() - t0)
    env.close()
    return rate


def sb3_backend_rate(config: TrainConfig, steps: int) -> tuple[float, float]:
    """SB3 backend: transitions per wall second and per process CPU second, warm."""
    th.set_num_threads(config.threads)
    params = ACCParams()
    env = make_env(params, 1, None, 0)
    model = build_model(config, env, params)
    model.learn(max(400, 2 * model.learning_starts))
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(steps, reset_num_timesteps=False)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    env.close()
    return steps / wall, steps / cpu


def jax_backend_rate(config: TrainConfig, steps: int) -> tuple[float, float, float]:
    """JAX backend: (wall rate, CPU rate) of a warm compiled chunk, and its cold compile [s]."""
    import jax

    from sumo_acc.rl import jax_backend as jb

    params = ACCParams()
    sched = jb.Schedule.of(config, params)
    policy, key = jb.build_policy(config, params)
    carry = jb.initial_carry(policy, key, sched)
    program = jb.Program(sched, params)
    n = steps - steps % config.train_freq
    chunk = program.chunk(n, carry)
    carry, _ = chunk(carry)  # past learning_starts: every later burst trains
    jax.block_until_ready(carry)
    t0, c0 = time.perf_counter(), time.process_time()
    carry, _ = chunk(carry)
    jax.block_until_ready(carry)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return n / wall, n / cpu, program.compile_s


def compare_backends(config: TrainConfig, steps: int, repeats: int) -> None:
    """Print SB3 vs JAX backend rates (medians of alternating repeats) and their ratio."""
    sb3, jx, compile_s = [], [], []
    for _ in range(repeats):
        sb3.append(sb3_backend_rate(config, steps))
        wall, cpu, comp = jax_backend_rate(config, steps)
        jx.append((wall, cpu))
        compile_s.append(comp)
        print(
            f"  sb3 {sb3[-1][0]:7.0f}/s wall {sb3[-1][1]:7.0f}/s cpu | "
            f"jax {wall:7.0f}/s wall {cpu:7.0f}/s cpu | load {os.getloadavg()[0]:.2f}",
            flush=True,
        )
    s_wall, s_cpu = np.median(sb3, axis=0)
    j_wall, j_cpu = np.median(jx, axis=0)
    print(
        f"shipped recipe, {steps} timed transitions, medians of {repeats}:\n"
        f"  SB3 backend {s_wall:7.0f} steps/s wall, {s_cpu:7.0f} steps per CPU-s\n"
        f"  JAX backend {j_wall:7.0f} steps/s wall, {j_cpu:7.0f} steps per CPU-s"
        f"  (cold compile {np.median(compile_s):.1f} s)\n"
        f"  ratio       x{j_wall / s_wall:.1f} wall, x{j_cpu / s_cpu:.1f} CPU"
    )


SHIPPED_FLAGS = (
    "--steps 60000 --no-batch-norm --batch-size 256 --train-freq 4 --tau 0.005 --actor-lr 3e-4 "
    "--lr-decay --noise-std 0.2 --policy-avg 0.9998 --pin-equilibrium --reward-critic "
    "--eval-every 2500 --no-progress"
).split()


def end_to_end(seeds: list[int], ipo_cache: Path) -> None:
    """Run the README's commands with ``--backend jax``; time them; score the best seed."""
    from sumo_acc.controllers.drl import DRLController
    from sumo_acc.params import GRIDS
    from sumo_acc.rl.evaluation import com_episode_costs
    from sumo_acc.rl.reference import increase_pct, ipo_costs

    root = Path(tempfile.mkdtemp(prefix="jax-e2e-"))
    total, total_cpu, best = 0.0, 0.0, (float("inf"), None)
    for seed in seeds:
        out = root / f"rc-s{seed}"
        cmd = [sys.executable, "-m", "sumo_acc.cli", "train", "--backend", "jax"]
        cmd += ["--out", str(out), "--seed", str(seed), *SHIPPED_FLAGS]
        t0, r0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
        total += wall
        total_cpu += cpu
        run = json.loads((out / "run.json").read_text())
        print(
            f"  seed {seed}: {wall:6.1f} s wall (command), {cpu:5.1f} s CPU,"
            f" best val {run['best_val_cost']:.4f}"
            f" at {run['best_step']}, compile {run['jit_compile_s']:.1f} s,"
            f" load {os.getloadavg()[0]:.2f}",
            flush=True,
        )
        best = min(best, (run["best_val_cost"], out))
    states = GRIDS["normal"].states()
    ipo = ipo_costs(states, ipo_cache)
    ctrl = DRLController(best[1] / "best_model.zip")
    pct = increase_pct(com_episode_costs(ctrl.actor, states), ipo)
    print(
        f"  {len(seeds)} seeds: {total:.1f} s wall, {total_cpu:.1f} s CPU; best seed "
        f"{best[1].name}: normal grid "
        f"{pct:+.2f} % vs IPO (runs in {root})"
    )


def env_rate(n: int = 4000) -> float:
    """Bare env steps per second (zero action)."""
    from sumo_acc.envs.com_env import CarFollowingEnv

    env = CarFollowingEnv()
    env.reset(seed=0)
    action = np.zeros(1, dtype=np.float32)
    t0 = time.perf_counter()
    for _ in range(n):
        if env.step(action)[3]:
            env.reset()
    return n / (time.perf_counter() - t0)


def drl_episode_s(agent: Path | None) -> dict[str, float]:
    """Wall time of a 200-step DRL episode (loop summary) and of 200 actions alone."""
    from sumo_acc.controllers import make_controller
    from sumo_acc.experiment import com_episode

    ctrl = make_controller(DRLConfig(agent=agent))
    walls = [com_episode(ctrl, [5.0, 5.0, 0.0]).summary["wall_s"] for _ in range(5)]
    state = np.array([5.0, 5.0, 0.0])
    t0 = time.perf_counter()
    for _ in range(200):
        ctrl.act(Observation.exact(state))
    return {"episode_s_median": float(np.median(walls)), "act_200_s": time.perf_counter() - t0}


def time_to_target(run: Path, ipo_cache: Path) -> dict[str, object]:
    """First wall time / step at which the run's validation cost was within 5.8 % and 3 % of IPO."""
    from sumo_acc.rl.evaluation import validation_states
    from sumo_acc.rl.reference import ipo_costs

    config = json.loads((run / "config.json").read_text())
    ipo = float(ipo_costs(validation_states(config["n_val"]), ipo_cache).mean())
    with (run / "eval.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    out: dict[str, object] = {"run": str(run), "ipo_val_cost": ipo, "evaluations": len(rows)}
    if rows:
        best = min(rows, key=row_cost)
        out["best_val_vs_ipo_pct"] = 100 * (row_cost(best) / ipo - 1)
        out["best_at_steps"] = int(best["steps"])
        out["last_steps"] = int(rows[-1]["steps"])
        out["last_wall_s"] = float(rows[-1]["wall_s"])
    for pct in (5.8, 3.0):
        hit = next((r for r in rows if row_cost(r) <= ipo * (1 + pct / 100)), None)
        out[f"wall_s_to_{pct}pct"] = None if hit is None else float(hit["wall_s"])
        out[f"steps_to_{pct}pct"] = None if hit is None else int(hit["steps"])
    return out


def backends(args: argparse.Namespace) -> None:
    """Items 4 and 5 only."""
    shipped = json.loads((data_dir("agents") / "ddpg_com.json").read_text())
    cfg = TrainConfig.from_dict({**shipped["hyper_parameters"], "learning_starts": 200})
    compare_backends(cfg, args.steps, args.repeats)
    if args.e2e_seeds:
        end_to_end(args.e2e_seeds, args.ipo_cache)
    print(f"load average after: {os.getloadavg()[0]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000, help="timed transitions per setting")
    ap.add_argument("--agent", type=Path, default=None, help="agent for the inference timing")
    ap.add_argument("--runs", type=Path, nargs="*", default=[])
    ap.add_argument("--ipo-cache", type=Path, default=Path("ipo_reference.json"))
    ap.add_argument("--skip-training", action="store_true", help="only inference and --runs")
    ap.add_argument("--only-backends", action="store_true", help="only items 4 (and 5)")
    ap.add_argument("--repeats", type=int, default=3, help="backend comparison repeats")
    ap.add_argument("--e2e-seeds", type=int, nargs="*", default=[], help="item 5")
    args = ap.parse_args()
    from sumo_acc.rl.jax_train import configure_xla

    configure_xla(1)  # as `sumo-acc train --backend jax` does (before jax is imported)
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    if args.only_backends:
        backends(args)
        return
    print(f"bare env: {env_rate():.0f} steps/s")
    paper = TrainConfig(learning_starts=200)
    shipped = json.loads((data_dir("agents") / "ddpg_com.json").read_text())["hyper_parameters"]
    shipped_cfg = TrainConfig.from_dict({**shipped, "learning_starts": 200})
    settings = [
        ("SB3 DDPG defaults (400x300, batch 256, tau 0.005), torch threads=2", None, 2),
        ("SB3 DDPG defaults, torch threads=1", None, 1),
        (
            "paper settings, torch threads=2, plain Adam",
            TrainConfig(learning_starts=200, fused_adam=False),
            2,
        ),
        (
            "paper settings, threads=1, plain Adam",
            TrainConfig(learning_starts=200, fused_adam=False),
            1,
        ),
        ("paper settings, threads=1, fused Adam [chosen]", paper, 1),
        (
            "  + train_freq=4 (4 updates per 4 steps)",
            TrainConfig(learning_starts=200, train_freq=4),
            1,
        ),
        ("  + n_envs=4 (lockstep, batched policy)", TrainConfig(learning_starts=200, n_envs=4), 1),
        ("  without batch norm", TrainConfig(learning_starts=200, batch_norm=False), 1),
        (
            "  CHANGES LEARNING: 1 update (batch 256) per 4 steps",
            TrainConfig(learning_starts=200, batch_size=256, train_freq=4, gradient_steps=1),
            1,
        ),
        ("the shipped agent's settings (agents/ddpg_com.json)", shipped_cfg, 1),
    ]
    if not args.skip_training:
        print(
            f"\ntraining throughput ({args.steps} timed transitions each; paper: "
            f"{PAPER_STEPS_PER_S:.0f} steps/s on 16 cores + GPU)"
        )
        base = None
        for label, cfg, threads in settings:
            rate = train_rate(cfg, args.steps, threads)
            base = base or rate
            print(
                f"  {label:68s} {rate:7.1f} steps/s  x{rate / base:4.2f} vs SB3 defaults",
                flush=True,
            )
    with single_threaded_blas():
        inf = drl_episode_s(args.agent)
    print(
        "\nDRL 200-step episode (COM, loop included): "
        f"{inf['episode_s_median'] * 1e3:.1f} ms median;"
        f" 200 actions alone: {inf['act_200_s'] * 1e3:.1f} ms (paper: 0.7 s per episode)"
    )
    for run in args.runs:
        with single_threaded_blas():
            print(json.dumps(time_to_target(run, args.ipo_cache)))
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
