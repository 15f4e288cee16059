"""The paper's batch-norm recipe (``sumo-acc train`` defaults) before and after the BN fix.

Trains the same configuration, steps and seeds with SB3's train-mode actor objective
(``sb3``, the divergence) and with :class:`sumo_acc.rl.policies.ObjectiveCritic` (``fixed``),
and optionally the other candidates of docs/rl.md, "Batch normalisation":

* ``soft-stats``: SB3's objective, but the target networks' BN statistics soft-updated with
  ``tau`` like their weights instead of hard-copied every update;
* ``no-bn``: the paper's settings without batch norm.

Every ``--eval-every`` transitions it prints the mean validation cost (the 20 fixed states of
``train``), the fraction of saturated actions (|a| > 0.99) and the mean Q of the critic on a
replay sample (rewards lie in [-1, 0], so Q must lie in [-1 / (1 - gamma), 0]).

``--backend jax`` trains with the JAX backend's batch norm (docs/rl.md, "Batch norm in JAX"),
variants ``fixed``, ``soft-stats`` (the fixed objective, targets' statistics soft-updated) and
``no-bn``; SB3's train-mode objective (``sb3``) exists in the SB3 backend only. Its runs are one
compiled call each, so the curve comes from their ``eval.csv`` and the markers from the final
state's replay only (the other rows print nan). Usage::

    nice python benchmarks/bn_recipe.py --steps 40000 --seeds 0 1 --jobs 2 [--out runs/bn]
    nice python benchmarks/bn_recipe.py --backend jax --variants fixed no-bn --out runs/bnj
    python benchmarks/bn_recipe.py --grids runs/bnlayout/ddpg-s0 runs/bnlayout/ddpg-s1

``--grids RUN ...`` scores training runs' best models on the grids against IPO (each run, then
the mean, min and max over them; docs/rl.md, "The batch-norm layout").

``--stability RUN ...`` prints each JAX run's validation curve and its stability figures
(docs/rl.md, "Batch renormalisation and wider critics (ninth stop)"): the best cost and its
step, the largest cost after ``--after`` transitions (20k) and its ratio to the best (the
criterion: below 3), the logged critic loss at the first and the last validation, and the
saturated share and mean eval-mode Q(s, mu(s)) on a replay sample of the final state (Q must
lie in [-100, 0])::

    python benchmarks/bn_recipe.py --stability /work/runs/bnstable/renorm-s0

``--markers RUN ...`` prints, for each validated actor of JAX runs trained with ``--snapshots``
(``snapshots/*_live.zip``, the whole SB3 model), the divergence markers on a replay sample of
the transitions collected by then (from the run's final ``checkpoint_jax.npz``): validation
cost, the logged critic loss, the saturated fraction, the eval-mode Q on (s, mu(s)) and on the
replay's (s, a), and the mean |train-mode - eval-mode| Q over 64-sample batches (the batch
statistics' noise); docs/rl.md, "Why the critic runs away (eighth stop)"::

    python benchmarks/bn_recipe.py --markers /work/runs/bnfix/critic-s0 /work/runs/bnfix/all-s0
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

VARIANTS = ("fixed", "sb3", "soft-stats", "no-bn")
JAX_VARIANTS = ("fixed", "soft-stats", "no-bn")
SATURATED = 0.99  # |action| above this is at the tanh bound


def _markers(model: Any) -> tuple[float, float]:
    """Saturated-action fraction and mean eval-mode Q on a replay sample (divergence markers)."""
    import torch as th

    data = model.replay_buffer.sample(1000)
    model.policy.set_training_mode(False)
    with th.no_grad():
        act = model.actor(data.observations)
        q = model.critic.q1_forward(data.observations, act)
    return float((act.abs() > SATURATED).float().mean()), float(q.mean())


def _soft_stats_callback(model: Any, tau: float) -> Any:
    """Turn off SB3's hard copy of BN statistics; soft-update them with ``tau`` per step."""
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import polyak_update

    pairs = [
        (model.actor_batch_norm_stats, model.actor_batch_norm_stats_target),
        (model.critic_batch_norm_stats, model.critic_batch_norm_stats_target),
    ]
    model.actor_batch_norm_stats_target, model.critic_batch_norm_stats_target = [], []
    model.actor_batch_norm_stats, model.critic_batch_norm_stats = [], []

    class SoftStats(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps > model.learning_starts:
                for online, target in pairs:
                    polyak_update(online, target, tau)
            return True

    return SoftStats()


def _write_run(
    run_dir: Path,
    config: Any,
    variant: str,
    curve: list[tuple[int, float, float, float]],
    wall: float,
) -> None:
    """The curve, and ``eval.csv`` / ``run.json`` as ``sumo-acc train`` writes them.

    So ``scripts/ship_agent.py`` takes the folder like a training run's (wall times per row are
    interpolated from the run's total, the rows being evenly spaced in steps).
    """
    from sumo_acc.provenance import provenance

    record = {"variant": variant, "seed": config.seed, "curve": curve, "wall": wall}
    (run_dir / "curve.json").write_text(json.dumps(record))
    best = float("inf")
    lines = ["steps,wall_s,val_cost,val_cost_avg,best_val_cost"]
    for step, cost, *_ in curve:
        best = min(best, cost)
        lines.append(f"{step},{wall * step / curve[-1][0]:.2f},{cost:.6f},,{best:.6f}")
    (run_dir / "eval.csv").write_text("\n".join(lines) + "\n")
    steps = curve[-1][0]
    info = {
        "config": config.to_dict(),
        "seed": config.seed,
        "steps": steps,
        "wall_s": wall,
        "steps_per_s": steps / wall,
        "best_val_cost": best,
        "validation": {"n": config.n_val},
        "interrupted": steps < config.total_steps,
        "backend": "sb3",
        "bn_recipe_variant": variant,
        **provenance(),
    }
    (run_dir / "run.json").write_text(json.dumps(info, indent=2))
    (run_dir / "config.json").write_text(json.dumps(config.to_dict(), indent=2))


def _jax_markers(run_dir: Path, seed: int) -> tuple[float, float]:
    """:func:`_markers` of a JAX run's final state (``checkpoint_jax.npz``), eval mode."""
    import jax.numpy as jnp

    from sumo_acc.params import ACCParams
    from sumo_acc.rl.config import TrainConfig
    from sumo_acc.rl.jax_backend import JAX_STATE, Schedule, build_policy, initial_carry, load_carry

    config = TrainConfig.from_dict(json.loads((run_dir / "config.json").read_text()))
    params = ACCParams()
    policy, key = build_policy(config, params)
    c = load_carry(run_dir / JAX_STATE, initial_carry(policy, key, Schedule.of(config, params)))
    idx = np.random.default_rng(seed).integers(0, int(c.size), 1000)
    obs = jnp.asarray(np.asarray(c.replay.obs)[idx])
    act = c.actor.apply_fn(c.actor.params, obs)
    q = c.critic.apply_fn(c.critic.params, obs, act)[0]
    return float(jnp.mean(jnp.abs(act) > SATURATED)), float(jnp.mean(q))


def _replay(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """Observations and actions of a JAX run's replay (``checkpoint_jax.npz``), in order."""
    from sumo_acc.params import ACCParams
    from sumo_acc.rl.config import TrainConfig
    from sumo_acc.rl.jax_backend import JAX_STATE, Schedule, build_policy, initial_carry, load_carry

    config = TrainConfig.from_dict(json.loads((run_dir / "config.json").read_text()))
    params = ACCParams()
    policy, key = build_policy(config, params)
    c = load_carry(run_dir / JAX_STATE, initial_carry(policy, key, Schedule.of(config, params)))
    size = int(c.size)
    return np.asarray(c.replay.obs)[:size], np.asarray(c.replay.act)[:size]


def _snapshot_markers(
    path: Path, obs: np.ndarray, act: np.ndarray, seed: int, critic_bn: bool
) -> list[float]:
    """(saturated, Q(s, mu(s)), Q(s, a), |Q_train - Q_eval|) of one snapshot; see ``--markers``.

    ``critic_bn`` False (layout ``actor``: the critic's BN layers frozen, never in train mode)
    gives nan for the last.
    """
    import torch as th

    from sumo_acc.rl.train import load_algorithm

    model = load_algorithm(path, "ddpg")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(obs), 2000)
    o, a = th.as_tensor(obs[idx]), th.as_tensor(act[idx])
    model.policy.set_training_mode(False)
    with th.no_grad():
        mu = model.actor(o)
        q_pi = model.critic.q1_forward(o, mu)
        q_sa = model.critic.q1_forward(o, a)
        model.critic.train()  # batch statistics of 64-sample batches, as in the TD loss
        q_train = th.cat(
            [model.critic(o[k : k + 64], a[k : k + 64])[0] for k in range(0, 1984, 64)]
        )
    gap = (q_train - q_sa[:1984]).abs().mean() if critic_bn else th.tensor(np.nan)
    sat = (mu.abs() > SATURATED).float().mean()
    return [float(sat), float(q_pi.mean()), float(q_sa.mean()), float(gap)]


def markers(runs: list[Path], seed: int = 0) -> None:
    """The ``--markers`` table of each run (one row per snapshot)."""
    print("run              steps  val_cost  critic_loss  saturated  Q(s,mu)   Q(s,a)  |Qtr-Qev|")
    for run_dir in runs:
        obs, act = _replay(run_dir)
        layout = json.loads((run_dir / "config.json").read_text()).get("bn_layout", "all")
        with (run_dir / "eval.csv").open() as fh:
            val = {int(r["steps"]): float(r["val_cost"]) for r in csv.DictReader(fh)}
        with (run_dir / "progress.csv").open() as fh:
            loss = {
                int(r["time/total_timesteps"]): float(r["train/critic_loss"] or "nan")
                for r in csv.DictReader(fh)
            }
        for snap in sorted((run_dir / "snapshots").glob("*_live.zip")):
            step = int(snap.name.split("_")[0])
            m = _snapshot_markers(snap, obs[:step], act[:step], seed, layout != "actor")
            print(
                f"{run_dir.name[:15]:<15} {step:>7} {val.get(step, np.nan):9.2f} "
                f"{loss.get(step, np.nan):12.4g} {m[0]:10.3f} {m[1]:8.2f} {m[2]:8.2f} {m[3]:9.3f}"
            )
        sys.stdout.flush()


def _curves(run_dir: Path) -> tuple[list[tuple[int, float]], list[float]]:
    """A run's (steps, validation cost) rows and each chunk's mean critic loss, in order.

    A run whose ``run.json`` says ``loss_log: "chunk mean"`` logged each chunk's mean. Before
    that, the JAX backend logged the run's loss sum (the carry's, never reset) over the chunk's
    updates; the chunk's own mean is then the difference of consecutive rows' sums over its
    updates, and the first row of a resumed run's ``progress.csv`` (which restarts there) has
    no earlier row: nan.
    """
    with (run_dir / "eval.csv").open() as fh:
        val = [(int(r["steps"]), float(r["val_cost"])) for r in csv.DictReader(fh)]
    with (run_dir / "progress.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["train/critic_loss"]]
    run_json = run_dir / "run.json"
    if run_json.is_file() and json.loads(run_json.read_text()).get("loss_log") == "chunk mean":
        return val, [float(r["train/critic_loss"]) for r in rows]
    updates = [int(r["train/n_updates"]) for r in rows]
    eval_every = val[1][0] - val[0][0] if len(val) > 1 else val[0][0]
    resumed = updates[0] > eval_every  # its first chunk: eval_every updates (train_freq 1)
    chunk = np.diff([updates[0] - eval_every if resumed else 0, *updates])
    sums = [float(r["train/critic_loss"]) * n for r, n in zip(rows, chunk, strict=True)]
    first = float("nan") if resumed else sums[0] / chunk[0]
    pairs = zip(sums[:-1], sums[1:], chunk[1:], strict=True)
    return val, [first] + [(b - a) / n for a, b, n in pairs]


def stability(runs: list[Path], after: int, seed: int = 0) -> None:
    """The ``--stability`` table: each run's curve, then one row of figures per run."""
    rows = []
    for run_dir in runs:
        val, loss = _curves(run_dir)
        print(f"{run_dir.name}: " + " ".join(f"{k // 1000}k {v:.2f}" for k, v in val))
        best_step, best = min(val, key=lambda r: r[1])
        late = max((v for k, v in val if k > after), default=float("nan"))
        saturated, q = _jax_markers(run_dir, seed)
        rows.append((run_dir.name, val[-1][0], best, best_step, late, loss, saturated, q))
    print(
        f"\nrun              steps   best  best_at  max>{after // 1000}k  ratio  "
        "loss_first  loss_last  max_later  saturated  Q(s,mu)"
    )
    for name, steps, best, best_step, late, loss, saturated, q in rows:
        print(
            f"{name[:15]:<15} {steps:>7} {best:6.2f} {best_step:>8} {late:8.2f} "
            f"{late / best:6.1f} {loss[0]:11.3g} {loss[-1]:10.3g} {np.nanmax(loss[1:]):9.3g} "
            f"{saturated:10.3f} {q:8.2f}"
        )


def run_jax(variant: str, seed: int, steps: int, eval_every: int, out: str) -> dict[str, Any]:
    """:func:`run` on the JAX backend: one ``sumo-acc train --backend jax`` run per variant."""
    import tempfile

    from sumo_acc.rl.config import TrainConfig
    from sumo_acc.rl.jax_train import train

    config = TrainConfig(
        total_steps=steps, seed=seed, batch_norm=variant != "no-bn", eval_every=eval_every
    )
    root = Path(out) if out else Path(tempfile.mkdtemp(prefix="bn_recipe_"))
    run_dir = root / f"jax-{variant}-s{seed}"
    t0 = time.perf_counter()
    train(
        config, run_dir, progress_bar=False, tensorboard=False, soft_stats=variant == "soft-stats"
    )
    wall = time.perf_counter() - t0
    with (run_dir / "eval.csv").open() as fh:
        rows = [line.split(",") for line in fh.read().splitlines()[1:]]
    markers = _jax_markers(run_dir, seed)
    curve = [(int(r[0]), float(r[2]), np.nan, np.nan) for r in rows[:-1]]
    curve.append((int(rows[-1][0]), float(rows[-1][2]), *markers))
    for step, cost, sat, q in curve:
        print(f"{variant:<11} {seed:>4} {step:>7} {cost:9.2f} {sat:10.3f} {q:7.2f} {wall:7.0f}s")
    sys.stdout.flush()
    return {"variant": variant, "seed": seed, "curve": curve, "wall": wall}


def run(variant: str, seed: int, steps: int, eval_every: int, out: str) -> dict[str, Any]:
    """Train one variant and seed; the validation curve and markers at every evaluation.

    Each evaluation is printed as it comes (a stopped run keeps what it measured); with ``out``
    the best model by validation goes to ``out/VARIANT-sSEED/best_model.zip`` (with its npz actor)
    and the curve to ``curve.json`` beside it, for scoring on the grids.
    """
    import torch as th

    from sumo_acc.params import ACCParams
    from sumo_acc.rl.config import TrainConfig
    from sumo_acc.rl.evaluation import episode_costs, sb3_batch_policy, validation_states
    from sumo_acc.rl.train import build_model, make_env, save_agent

    th.set_num_threads(1)
    config = TrainConfig(total_steps=steps, seed=seed, batch_norm=variant != "no-bn")
    params = ACCParams()
    env = make_env(params, 1, None, seed)
    overrides = {"objective_bn_eval": variant in ("fixed", "no-bn")}
    model = build_model(config, env, params, policy_overrides=overrides)
    callback = _soft_stats_callback(model, config.tau) if variant == "soft-stats" else None
    states = validation_states(config.n_val)
    curve: list[tuple[int, float, float, float]] = []
    run_dir = Path(out) / f"{variant}-s{seed}" if out else None
    if run_dir is not None:
        run_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    while model.num_timesteps < steps:
        model.learn(eval_every, callback=callback, reset_num_timesteps=False)
        cost = float(np.mean(episode_costs(sb3_batch_policy(model), states, params)))
        if run_dir is not None and cost < min((c[1] for c in curve), default=np.inf):
            save_agent(model, run_dir / "best_model.zip")
        curve.append((int(model.num_timesteps), cost, *_markers(model)))
        step, _, sat, q = curve[-1]
        wall = time.perf_counter() - t0
        print(f"{variant:<11} {seed:>4} {step:>7} {cost:9.2f} {sat:10.3f} {q:7.2f} {wall:7.0f}s")
        sys.stdout.flush()
        if run_dir is not None:
            _write_run(run_dir, config, variant, curve, wall)
    env.close()
    return {"variant": variant, "seed": seed, "curve": curve, "wall": time.perf_counter() - t0}


def score_runs(runs: list[Path], ipo_cache: Path) -> None:
    """Each run's best model on x0 = [5, 5, 0] and both grids against IPO; mean, spread, best.

    The figures are ``scripts/ship_agent.py``'s (the DRL controller's COM episodes against the
    IPO costs of ``ipo_cache``), so a run can be compared before it is shipped.
    """
    from sumo_acc.controllers.drl import DRLController
    from sumo_acc.experiment import com_episode
    from sumo_acc.params import GRIDS, SINGLE_X0
    from sumo_acc.rl.reference import increase_pct, ipo_costs
    from sumo_acc.rl.train import row_cost

    sets = {"normal": GRIDS["normal"].states(), "cutin": GRIDS["cutin"].states()}
    sets["x0"] = np.array([SINGLE_X0])
    ipo = {k: ipo_costs(x, ipo_cache) for k, x in sets.items()}
    print("run                              best_at   val  normal%   cutin%      x0%")
    table = []
    for run_dir in runs:
        with (run_dir / "eval.csv").open() as fh:
            rows = list(csv.DictReader(fh))
        best = min(rows, key=row_cost)
        ctrl = DRLController(run_dir / "best_model.zip")
        pct = []
        for key, states in sets.items():
            drl = np.array([com_episode(ctrl, x0).summary["cost"] for x0 in states])
            pct.append(increase_pct(drl, ipo[key]))
        table.append(pct)
        print(
            f"{str(run_dir)[-32:]:<32} {int(best['steps']):>7} {row_cost(best):5.1f}"
            + "".join(f" {v:+8.1f}" for v in pct)
        )
    arr = np.array(table)
    for name, fn in (("mean", np.mean), ("min", np.min), ("max", np.max)):
        print(f"{name:<46}" + "".join(f" {v:+8.1f}" for v in fn(arr, axis=0)))


def main() -> None:
    """Run the variants and seeds, print each curve and the per-step mean over the seeds."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=40_000)
    ap.add_argument("--eval-every", type=int, default=5_000)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument(
        "--variants", nargs="+", choices=VARIANTS, help="default: sb3 fixed (jax: fixed no-bn)"
    )
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (one thread each)")
    ap.add_argument("--out", default="", help="folder for each run's best model and curve")
    ap.add_argument("--backend", choices=("sb3", "jax"), default="sb3")
    ap.add_argument(
        "--grids", type=Path, nargs="+", help="score these training runs on the grids instead"
    )
    ap.add_argument("--ipo-cache", type=Path, default=Path("agents/ddpg_com_ipo_reference.json"))
    ap.add_argument(
        "--markers", type=Path, nargs="+", help="divergence markers of JAX runs' snapshots"
    )
    ap.add_argument(
        "--stability", type=Path, nargs="+", help="validation curve and stability of JAX runs"
    )
    ap.add_argument("--after", type=int, default=20_000, help="--stability: jumps after this")
    a = ap.parse_args()
    if a.stability:
        stability(a.stability, a.after)
        return
    if a.markers:
        markers(a.markers)
        return
    if a.grids:
        score_runs(a.grids, a.ipo_cache)
        return
    a.variants = a.variants or (["fixed", "no-bn"] if a.backend == "jax" else ["sb3", "fixed"])
    if a.backend == "jax" and not set(a.variants) <= set(JAX_VARIANTS):
        ap.error(f"--backend jax: --variants from {', '.join(JAX_VARIANTS)} (got {a.variants})")
    worker = run_jax if a.backend == "jax" else run
    # seed-major: with fewer jobs than runs, every variant's first seed finishes first
    jobs = [(v, s, a.steps, a.eval_every, a.out) for s in a.seeds for v in a.variants]
    print("variant     seed   steps  val_cost  saturated  mean_Q    wall")
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(worker, *zip(*jobs, strict=True)))
    for r in results:
        print(f"{r['variant']:<11} {r['seed']:>4}  wall {r['wall']:.0f} s")
    print("\nmean validation cost over seeds (min-max)")
    for v in a.variants:
        rows = [r["curve"] for r in results if r["variant"] == v]
        for k, (step, *_rest) in enumerate(rows[0]):
            costs = [c[k][1] for c in rows]
            print(f"{v:<11} {step:>7} {np.mean(costs):9.2f} ({min(costs):.2f}-{max(costs):.2f})")


if __name__ == "__main__":
    main()
