"""Riccati against dense Newton on every MPC episode of the report's sections (issue 16, item 2).

docs/mpc.md, "Choosing a method". For each experiment file it runs every MPC episode (not a
sample) through the batch engine's own :func:`sumo_acc.batch.runner.execute` with the
controller's ``newton_method`` set to ``"dense"`` (the reference) and to each of ``--methods``
(default ``"dense-riccati"`` and ``"riccati"``, docs/mpc.md), in a process
warmed up as a batch worker is (``sumo_acc.batch._warm``: the compiled kernels loaded, so the
dense method's auto mode runs its compiled port from the first solve). It prints per file,
plant and method: the episodes, the largest relative difference of the closed-loop cost from
the dense method's and the episode it belongs to, how many episodes differ by more than 1e-9
(the issue's criterion for a Riccati method), and each method's CPU time, summed and of the
longest single episode (same process, same machine load). With ``--lockstep`` it explains
each worst episode above 1e-10: along its dense closed loop every solve is repeated by the
other method from the same state and warm start, and the step whose first inputs differ most
is printed with both solves' iterations and status. Last, the floor: each file's MPC episode
CPU with the method its own file sets against all dense, the longest single episode (the
critical path) and the CPU sum over 2 cores.

Usage: ``nice python benchmarks/riccati_sections.py [--files sec4_2_grids.toml ...]
[--methods dense-riccati riccati] [--quick] [--lockstep] [--json out.json]``
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from collections import defaultdict
from typing import Any

import numpy as np

from sumo_acc.batch import _warm
from sumo_acc.batch.cache import cached_controller
from sumo_acc.batch.model import Episode
from sumo_acc.batch.parsing import load_batch
from sumo_acc.batch.runner import execute
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers import make_controller
from sumo_acc.controllers._shooting import NewtonShooting, Solution
from sumo_acc.paths import data_dir

FILES = (
    "sec4_1_single.toml",
    "sec4_2_grids.toml",
    "sec4_3_delay.toml",
    "sec4_4_hfm_speeds.toml",
    "sec4_5_hfm_cycles.toml",
)
METHODS = ("dense-riccati", "riccati")  # each compared with "dense"
CRITERION = 1e-9  # relative closed-loop cost (issue 16, item 2)


def with_method(ep: Episode, method: str) -> Episode:
    """``ep`` with its MPC's Newton method set to ``method``."""
    config = dataclasses.replace(ep.controller.config, newton_method=method)
    return dataclasses.replace(ep, controller=dataclasses.replace(ep.controller, config=config))


def where(ep: Episode) -> str:
    """The episode's case and plant, as short text (to find it again)."""
    case = ep.case.config()
    keys = ("scenario", "e0", "ev0", "a0", "v0", "route")
    text = " ".join(f"{k}={case[k]}" for k in keys if case.get(k) is not None)
    delay = getattr(ep.plant.config, "delay", None)
    return f"{text} h={ep.controller.config.horizon:g} plant={ep.plant.kind} delay={delay}"


def run(ep: Episode, method: str) -> tuple[float, float]:
    """The episode's closed-loop cost with ``method`` and its CPU time [s] (build excluded)."""
    ep = with_method(ep, method)
    cached_controller(ep.controller.spec, ep.params)  # built once per config, as in a worker
    t0 = time.process_time()
    out = execute(ep, keep_result=True, raise_errors=True)
    return float(out.record["cost"]), time.process_time() - t0


def measure(file: str, quick: bool, methods: list[str]) -> list[dict[str, Any]]:
    """Dense and each of ``methods`` on every MPC episode of ``file``; one record per episode."""
    spec = load_batch(data_dir("experiments") / file)
    if quick:
        spec = spec.reduced()
    rows = []
    for ep in spec.episodes():
        if ep.controller.kind != "mpc":
            continue
        row: dict[str, Any] = {"file": file, "plant": ep.plant.label, "where": where(ep)}
        row["episode"] = ep
        row["configured"] = ep.controller.config.newton_method  # the file's own method
        for method in ("dense", *methods):
            row[method], row[f"cpu {method}"] = run(ep, method)
            row[f"rel {method}"] = abs(row[method] - row["dense"]) / abs(row["dense"])
        rows.append(row)
    return rows


def report(rows: list[dict[str, Any]], methods: list[str], explain: bool) -> None:
    """Print one line per file, plant and method, with its worst episode."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        groups[(row["file"], row["plant"])].append(row)
    head = f"{'file':24s} {'plant':14s} {'method':14s} {'eps':>4s} {'max rel':>8s} {'> 1e-9':>6s}"
    print(f"{head} {'CPU [s]':>8s} {'longest [s]':>11s}  worst episode")
    for (file, plant), group in groups.items():
        for method in ("dense", *methods):
            worst = max(group, key=lambda r: r[f"rel {method}"])
            above = sum(r[f"rel {method}"] > CRITERION for r in group)
            cpu = [r[f"cpu {method}"] for r in group]
            print(
                f"{file:24s} {plant:14s} {method:14s} {len(group):4d} "
                f"{worst[f'rel {method}']:8.1e} {above:6d} {sum(cpu):8.2f} {max(cpu):11.2f}  "
                + (worst["where"] if method != "dense" else "")
            )
            if explain and method != "dense" and worst[f"rel {method}"] > CRITERION / 10:
                print(f"    lockstep: {lockstep(worst['episode'], method)}")


def lockstep(ep: Episode, method: str) -> str:
    """Along the dense closed loop of ``ep``, each solve repeated by ``method``; the worst step.

    Same state, same warm start: the step whose first inputs differ most, with both solves'
    iterations and status (what makes the closed loops part).
    """
    ctrl = make_controller(with_method(ep, "dense").controller.config, ep.params)
    other = NewtonShooting(ctrl.n, ctrl.model, 1e-7, method=method, compiled=True)
    solve, log = ctrl._solve, []

    def both(x0: np.ndarray, offset: np.ndarray | None) -> tuple[Solution, Solution | None]:
        warm = ctrl._warm
        sol, nxt = solve(x0, offset)
        alt = other.solve(x0, warm)
        log.append((abs(sol.u[0] - alt.u[0]), len(log), sol, alt))
        return sol, nxt

    ctrl._solve = both  # type: ignore[method-assign]
    kind = SCENARIO_KINDS[ep.case.kind]
    assert kind.episode is not None
    kind.episode(ep.case, ctrl, ep.plant.spec, ep.params, ep.seed)
    du, step, sol, alt = max(log, key=lambda t: t[0])
    return (
        f"step {step}: first inputs {du:.1e} apart; dense {sol.iterations} it {sol.status}, "
        f"{method} {alt.iterations} it {alt.status}; steps whose iterations or status differ: "
        f"{sum(a.iterations != b.iterations or a.status != b.status for _, _, a, b in log)}"
    )


def floor(rows: list[dict[str, Any]]) -> None:
    """MPC episode CPU per file with each file's own method against all dense, and the totals.

    The longest single episode is the critical path of a run on many cores; the CPU sum over
    2 cores the least wall time on this machine.
    """
    print(
        f"{'file':24s} {'method':14s} {'CPU [s]':>8s} {'dense':>8s} {'longest':>8s} {'dense':>8s}"
    )
    total = {"own": 0.0, "dense": 0.0}
    longest = {"own": 0.0, "dense": 0.0}
    for file in dict.fromkeys(r["file"] for r in rows):
        group = [r for r in rows if r["file"] == file]
        own = [r[f"cpu {r['configured']}"] for r in group]
        dense = [r["cpu dense"] for r in group]
        print(
            f"{file:24s} {group[0]['configured']:14s} {sum(own):8.2f} {sum(dense):8.2f} "
            f"{max(own):8.2f} {max(dense):8.2f}"
        )
        for key, cpu in (("own", own), ("dense", dense)):
            total[key] += sum(cpu)
            longest[key] = max(longest[key], max(cpu))
    print(
        f"{'all':24s} {'':14s} {total['own']:8.2f} {total['dense']:8.2f} "
        f"{longest['own']:8.2f} {longest['dense']:8.2f}   CPU / 2 cores: "
        f"{total['own'] / 2:.2f} s (all dense {total['dense'] / 2:.2f} s)"
    )


def main() -> None:
    """Measure the files given (default: sections 4.1-4.5) and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", nargs="+", default=list(FILES))
    ap.add_argument("--quick", action="store_true", help="the files' [quick] reduction")
    ap.add_argument("--methods", nargs="+", default=list(METHODS), help="against dense")
    ap.add_argument("--json", help="also write every episode's record to this file")
    ap.add_argument(
        "--lockstep", action="store_true", help="explain each worst episode above 1e-10"
    )
    args = ap.parse_args()
    _warm.warm({"mpc", "ipo", "hfm", "sumo"})
    print(f"load (1 min) {os.getloadavg()[0]:.1f}")
    # the first episode of the process pays the imports of the episode code: run one untimed
    first = next(e for e in load_batch(data_dir("experiments") / args.files[0]).episodes())
    run(first, "dense") if first.controller.kind == "mpc" else execute(first, keep_result=True)
    rows = [row for file in args.files for row in measure(file, args.quick, args.methods)]
    report(rows, args.methods, args.lockstep)
    floor(rows)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump([{k: v for k, v in r.items() if k != "episode"} for r in rows], fh, indent=1)
    print(f"load (1 min) {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
