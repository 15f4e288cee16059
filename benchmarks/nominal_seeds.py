r"""Train the nominal agent's recipes over many seeds with the JAX backend (docs/rl.md, issue 13).

Each recipe is the shipped recipe (README) with a few flags changed; every run keeps all its
validated actors (``--snapshots``) for ``benchmarks/nominal_selection.py``. Runs go to
``OUT/RECIPE-sSEED``, ``--jobs`` at a time, under ``nice``; a run whose ``run.json`` exists is
skipped, so the script can be restarted. Each run's command, seed, budget, wall time and
transitions per second are in its ``run.json`` (``command``, ``seed``, ``config``, ``wall_s``,
``steps_per_s``).

    nice python benchmarks/nominal_seeds.py --out runs/nominal --seeds 0 1 2 3 4 5 6 7 \\
        --recipes shipped g995 avg9999 --steps 40000 --jobs 2
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

SHIPPED = (
    "--no-batch-norm --batch-size 256 --train-freq 4 --tau 0.005 --actor-lr 3e-4 --lr-decay "
    "--noise-std 0.2 --policy-avg 0.9998 --pin-equilibrium --reward-critic"
).split()

FT = ["--init-agent", "agents/ddpg_com.zip", "--actor-lr", "5e-5"]

# recipe name -> flags given after the shipped ones (a later flag overrides an earlier one)
RECIPES: dict[str, list[str]] = {
    "shipped": [],
    "g995": ["--gamma", "0.995"],
    "avg9999": ["--policy-avg", "0.9999"],
    "g995avg9999": ["--gamma", "0.995", "--policy-avg", "0.9999"],
    "batch1024": ["--batch-size", "1024"],
    # polish the shipped agent: its actor, critic and targets, then small actor steps
    "ft": FT,
    # ninth stop (docs/rl.md): the fine-tune from initial states reaching the cut-in grid's box
    # (e down to -20 m), with TD3's target smoothing, four times the mini-batch
    "ftwide": [*FT, "--init-e", "-20", "5"],
    "fttd3": [*FT, "--target-noise", "0.5"],
    "ftb1024": [*FT, "--batch-size", "1024"],
    "ftwidetd3": [*FT, "--init-e", "-20", "5", "--target-noise", "0.5"],
    "ftwideb1024": [*FT, "--init-e", "-20", "5", "--batch-size", "1024"],
    # ... and, against the live actor's run-away in the first thousands of transitions: the
    # actor held while the critic learns the wide states, a slower critic, a slower actor
    "ftwidehold": [*FT, "--init-e", "-20", "5", "--hold-actor", "2000"],
    "ftwideclr": [*FT, "--init-e", "-20", "5", "--critic-lr", "2e-4"],
    "ftwidealr": [*FT, "--init-e", "-20", "5", "--actor-lr", "2e-5"],
    "ftwideslow": [*FT, "--init-e", "-20", "5", "--critic-lr", "2e-4", "--actor-lr", "2e-5"],
}


def command(out: Path, recipe: str, seed: int, steps: int, eval_every: int) -> list[str]:
    """The ``sumo-acc train`` command line of one run."""
    return [
        "sumo-acc",
        "train",
        "--backend",
        "jax",
        "--out",
        str(out),
        "--seed",
        str(seed),
        "--steps",
        str(steps),
        *SHIPPED,
        *RECIPES[recipe],
        "--eval-every",
        str(eval_every),
        "--snapshots",
        "--no-progress",
        "--no-tensorboard",
    ]


def main(argv: list[str] | None = None) -> None:
    """Run the missing runs, ``--jobs`` at a time; print each as it ends."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("runs/nominal"))
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(8)))
    ap.add_argument("--recipes", nargs="+", default=["shipped"], choices=sorted(RECIPES))
    ap.add_argument("--steps", type=int, default=40_000)
    ap.add_argument("--eval-every", type=int, default=2_500)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    todo = [
        (args.out / f"{r}-s{s}", r, s)
        for s in args.seeds  # seed-major: a stopped sweep still compares every recipe
        for r in args.recipes
        if not (args.out / f"{r}-s{s}" / "run.json").is_file()
    ]
    args.out.mkdir(parents=True, exist_ok=True)
    running: list[tuple[subprocess.Popen[bytes], Path, float]] = []
    while todo or running:
        while todo and len(running) < args.jobs:
            out, recipe, seed = todo.pop(0)
            cmd = ["nice", *command(out, recipe, seed, args.steps, args.eval_every)]
            log = (args.out / f"{out.name}.log").open("wb")
            running.append((subprocess.Popen(cmd, stdout=log, stderr=log), out, time.time()))
        time.sleep(2.0)
        for item in [r for r in running if r[0].poll() is not None]:
            running.remove(item)
            proc, out, t0 = item
            print(f"{out.name}: exit {proc.returncode}, {time.time() - t0:.0f} s", flush=True)
    sys.exit(0)


if __name__ == "__main__":
    main()
