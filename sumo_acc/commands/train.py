"""``sumo-acc train``: train DDPG (or TD3/SAC) on the COM task (docs/formulation.md section 3).

Defaults are the paper's settings (2x64 ReLU, tau 0.001, gamma 0.99, actor/critic lr 1e-4/1e-3,
500k replay, batch 64, noise std 0.02 m/s^2, batch norm, 1M steps). The best model by validation
cost is ``OUT/best_model.zip``; Ctrl-C leaves ``OUT/checkpoint.zip`` and ``--resume`` continues.
"""

from __future__ import annotations

import argparse
import importlib
import tomllib
from pathlib import Path

from sumo_acc.commands._common import dump_json
from sumo_acc.configs import add_flags, from_flags, from_mapping
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_dir
from sumo_acc.rl.config import (  # light: no torch, no SB3
    SB3_BN_LAYOUTS,
    TrainConfig,
    jax_only_bn_fields,
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments: its options, then one flag per :class:`TrainConfig` field."""
    p.add_argument("--out", type=Path, required=True, help="output folder (models, logs)")
    p.add_argument(
        "--backend",
        choices=("sb3", "jax"),
        default="sb3",
        help="sb3: stable-baselines3 (torch, the reference); jax: the same DDPG compiled with "
        "JAX/sbx-rl, env included (pip install sumo-acc[jax]; docs/rl.md)",
    )
    p.add_argument(
        "--config",
        type=Path,
        help="a TOML file of TrainConfig fields (top-level keys); flags override it",
    )
    p.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint.zip")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-tensorboard", action="store_true", help="CSV logs only")
    add_flags(p.add_argument_group("training (TrainConfig; docs/rl.md)"), TrainConfig)
    p.set_defaults(run=run, validate=validate)


def validate(args: argparse.Namespace) -> TrainConfig:
    """The validated configuration, after checking that ``--out`` can be written."""
    config = config_from_args(args)
    if args.backend == "jax":
        from sumo_acc.rl.jax_train import check_config  # imports no jax

        check_config(config)
    elif config.bn_layout not in SB3_BN_LAYOUTS or config.bn_td != "replay":
        raise UserInputError(  # docs/rl.md, "Why the critic runs away (eighth stop)"
            f"--bn-layout {config.bn_layout} / --bn-td {config.bn_td} need --backend jax "
            f"(the sb3 backend has --bn-layout {' / '.join(SB3_BN_LAYOUTS)}, --bn-td replay)"
        )
    elif config.target_noise > 0:  # docs/rl.md, "Ninth stop"
        raise UserInputError("--target-noise needs --backend jax")
    elif jax_only_bn_fields(config):  # docs/rl.md, "Batch renormalisation and wider critics"
        flags = " / ".join("--" + f.replace("_", "-") for f in jax_only_bn_fields(config))
        raise UserInputError(
            f"{flags} need --backend jax (the sb3 backend has torch's BatchNorm1d)"
        )
    elif config.randomised:  # the randomised env is the JAX one (docs/rl.md, "The robust agent")
        raise UserInputError(
            "--rand-*, --init-e, --init-agent, --obs-commands, --delay-curriculum, "
            "--val-nominal-weight, --val-lead-weight, --hold-actor and --anchor-* need "
            "--backend jax"
        )
    check_output_dir(args.out, "--out")
    return config


def config_file(path: Path) -> TrainConfig:
    """A :class:`TrainConfig` from a TOML file of its fields (one-line errors naming the file)."""
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UserInputError(f"--config: cannot read {path}: {exc.strerror}") from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise UserInputError(f"--config: {path} is not valid TOML: {exc}") from None
    return from_mapping(TrainConfig, doc, str(path))


def config_from_args(args: argparse.Namespace) -> TrainConfig:
    """The :class:`TrainConfig` of ``--config`` (if given) with the flags given on top."""
    base = config_file(args.config) if getattr(args, "config", None) else None
    return from_flags(TrainConfig, args, base=base)


def run(args: argparse.Namespace) -> int:
    """Train and print where the agent is."""
    config = validate(args)
    from sumo_acc.rl.train import BEST

    # both backends' train() take the same arguments; only the chosen one is imported
    backend = importlib.import_module(
        "sumo_acc.rl.jax_train" if args.backend == "jax" else "sumo_acc.rl.train"
    )
    result = backend.train(
        config,
        args.out,
        resume=args.resume,
        progress_bar=not args.no_progress,
        tensorboard=not args.no_tensorboard,
    )
    print(
        dump_json(
            {
                "best_model": str(result.out_dir / BEST),
                "best_val_cost": result.best_val_cost,
                "steps": result.steps,
                "wall_s": result.wall_s,
                "interrupted": result.interrupted,
            }
        )
    )
    return 130 if result.interrupted else 0
