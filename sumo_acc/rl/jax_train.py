"""Entry of ``sumo-acc train --backend jax`` (docs/rl.md, "JAX backend"); imports no jax itself.

It checks the configuration and that the optional JAX stack is installed (one-line errors
before any work), sets XLA's CPU threading from ``TrainConfig.threads`` (XLA reads it when jax
is first imported) and JAX's persistent compilation cache (so the second run of a
configuration, e.g. the next seed, loads the compiled program instead of compiling it), then
runs :func:`sumo_acc.rl.jax_backend.train`.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from typing import Any

from sumo_acc.errors import UserInputError
from sumo_acc.rl.config import TrainConfig

# one XLA CPU thread: these nets are far too small for a thread pool to pay off
SINGLE_THREAD_FLAGS = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"


def check_config(config: TrainConfig) -> None:
    """Raise a one-line :class:`UserInputError` for settings the JAX backend does not have."""
    problems = [
        (config.algo != "ddpg", f"algo ddpg only (got {config.algo})"),
        (config.n_step != 1, f"1-step returns only (got --n-step {config.n_step})"),
        (config.n_envs != 1, f"one env (got --n-envs {config.n_envs}; the env is compiled)"),
        (
            config.eval_every % config.train_freq != 0,
            f"--eval-every ({config.eval_every}) a multiple of --train-freq ({config.train_freq})",
        ),
        (
            config.total_steps % config.train_freq != 0,
            f"--steps ({config.total_steps}) a multiple of --train-freq ({config.train_freq})",
        ),
    ]
    for bad, need in problems:
        if bad:
            raise UserInputError(f"the jax backend needs {need}")
    missing = [m for m in ("jax", "flax", "optax", "sbx") if importlib.util.find_spec(m) is None]
    if missing:
        raise UserInputError(
            f"the jax backend needs {', '.join(missing)}: pip install 'sumo-acc[jax]'"
        )


def configure_xla(threads: int) -> None:
    """Single-threaded XLA CPU for ``threads == 1`` unless XLA_FLAGS is set or jax is loaded."""
    if threads == 1 and "jax" not in sys.modules and "XLA_FLAGS" not in os.environ:
        os.environ["XLA_FLAGS"] = SINGLE_THREAD_FLAGS


def compile_cache_dir() -> Path | None:
    """``SUMO_ACC_JAX_CACHE`` ("" = no cache), else ``$XDG_CACHE_HOME/sumo-acc/jax``."""
    path = os.environ.get("SUMO_ACC_JAX_CACHE")
    if path is not None:
        return Path(path) if path else None
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "sumo-acc" / "jax"


def configure_cache() -> None:
    """Point JAX's persistent compilation cache at :func:`compile_cache_dir`."""
    import jax

    path = compile_cache_dir()
    if path is not None:
        jax.config.update("jax_compilation_cache_dir", str(path))
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)


def train(config: TrainConfig, out_dir: Path, **kwargs: Any) -> Any:
    """:func:`sumo_acc.rl.jax_backend.train` after the checks (same arguments as the SB3 one)."""
    check_config(config)
    configure_xla(config.threads)
    configure_cache()
    from sumo_acc.rl.jax_backend import train as jax_train

    return jax_train(config, out_dir, **kwargs)
