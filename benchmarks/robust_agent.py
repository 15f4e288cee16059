"""The robust agent against the shipped one, in the same run (docs/rl.md, "The robust agent").

Targets (issue 13 item 2): a lower mean cost than the baseline agent at every plant delay
>= 0.2 s on the normal grid (COM), on each of the three HFM drive cycles (SUMO) and on 25 wide
random states (e in [-15, 15] m, COM, no delay); within 2 % of it on the normal grid without
delay. Every figure is a mean episode cost (docs/formulation.md section 2) of the batch engine's
episodes, both agents through the normal ``drl`` controller.

    python benchmarks/robust_agent.py [--agent agents/ddpg_robust.zip] [--baseline ...]
        [--compare OTHER.zip ...] [--quick] [--write-metadata] [--workers N]

``--compare`` measures more candidates in the same run (e.g. the robust agent a new one is
to replace), each against the same baseline figures. ``--write-metadata`` stores the
figures in the candidate agent's JSON (key ``targets``; the compared agents' rows under
``compared``). ``--quick``: two grid states, 60 s of each cycle (a smoke run, not the targets).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.batch.parsing import parse_batch
from sumo_acc.batch.runner import WorkerPool, run_in_memory
from sumo_acc.controllers.drl import default_agent_path, metadata_path
from sumo_acc.params import GRIDS, TRAINING_RANGE, StateRange
from sumo_acc.paths import data_dir

DELAYS = (0.0, 0.1, 0.2, 0.3, 0.4)  # plant delays of the normal grid [s]
WIDE_SEED, WIDE_N, WIDE_E = 1313, 25, (-15.0, 15.0)  # the wide random states [-, -, m]
CYCLES = ("routes/hwfet.rou.xml", "routes/ftp75.rou.xml", "routes/us06.rou.xml")
NOMINAL_TOL_PCT = 2.0  # allowed increase over the baseline at no delay [%]


def wide_states() -> np.ndarray:
    """25 states, e uniform in [-15, 15] m, e_v and a in the training ranges (fixed seed)."""
    box = StateRange(WIDE_E, TRAINING_RANGE.e_v, TRAINING_RANGE.a)
    return box.sample(np.random.default_rng(WIDE_SEED), WIDE_N)


def _controllers(agents: dict[str, Path]) -> list[dict[str, Any]]:
    return [{"name": n, "kind": "drl", "agent": str(p)} for n, p in agents.items()]


def _plain(column: str, value: Any) -> Any:
    """A row's value as a key: the COM's default delay (empty) is 0 s."""
    return float(value or 0.0) if column == "delay" else value


def _mean_costs(
    doc: dict[str, Any], agents: dict[str, Path], by: tuple[str, ...], pool: Any = None
) -> dict[tuple[Any, ...], float]:
    """Mean cost per (agent's name, *by) of a batch document run in this process."""
    root = data_dir("agents").parent  # the record's agent path is relative to the project
    names = {path.resolve(): name for name, path in agents.items()}
    spec = parse_batch(doc, data_dir("experiments") / "robust_agent.toml")
    rows = [o.record for o in run_in_memory(spec, pool=pool, raise_errors=True)]
    failed = [r for r in rows if r.get("status") == "failed"]  # a pool records errors
    if failed:
        raise RuntimeError(f"{len(failed)} episodes failed, e.g. {failed[0].get('error')}")
    groups: dict[tuple[Any, ...], list[float]] = {}
    for r in rows:
        key = (names[(root / r["agent"]).resolve()], *(_plain(k, r[k]) for k in by))
        groups.setdefault(key, []).append(float(r["cost"]))
    return {k: float(np.mean(v)) for k, v in groups.items()}


def com_figures(
    agents: dict[str, Path], quick: bool, pool: Any = None
) -> dict[tuple[Any, ...], float]:
    """Normal grid at every delay and the wide states, per agent."""
    grid = GRIDS["normal"].states()[: 2 if quick else None].tolist()
    doc = {
        "batch": {"name": "robust_agent_com"},
        "scenarios": [
            {"name": "normal", "kind": "com", "x0": grid, "v0": 20.0},
            {"name": "wide", "kind": "com", "x0": wide_states().tolist(), "v0": 20.0},
        ],
        "controllers": _controllers(agents),
        "plants": [{"kind": "com", "delay": list(DELAYS)}],
    }
    return _mean_costs(doc, agents, ("scenario", "delay"), pool)


def hfm_figures(
    agents: dict[str, Path], quick: bool, pool: Any = None
) -> dict[tuple[Any, ...], float]:
    """The three drive cycles on the HFM in SUMO, per agent."""
    scen: dict[str, Any] = {"name": "cycles", "kind": "sumo", "route": list(CYCLES)}
    scen |= {"x0": [0.0, 0.0, 0.0], "v0": 0.0}
    if quick:
        scen["duration_s"] = 60.0
    doc = {
        "batch": {"name": "robust_agent_hfm"},
        "scenarios": [scen],
        "controllers": _controllers(agents),
        "plants": [{"kind": "hfm"}],
    }
    return _mean_costs(doc, agents, ("route",), pool)


def targets(
    com: dict[tuple[Any, ...], float], hfm: dict[tuple[Any, ...], float], cand: str = "robust"
) -> list[dict]:
    """One row per target: the figure, the baseline's and ``cand``'s mean costs, verdict.

    The candidate's cost is under the key ``robust``, the change in ``change_pct``.
    """
    out = []

    def row(what: str, base: float, cand: float, limit_pct: float) -> None:
        change = 100.0 * (cand / base - 1.0)
        out.append(
            {
                "figure": what,
                "baseline": base,
                "robust": cand,
                "change_pct": change,
                "limit_pct": limit_pct,
                "met": bool(change < limit_pct),
            }
        )

    for d in DELAYS:
        limit = NOMINAL_TOL_PCT if d == 0.0 else 0.0
        if d == 0.0 or d >= 0.2 - 1e-9:
            row(
                f"normal grid, delay {d:g} s",
                com["baseline", "normal", d],
                com[cand, "normal", d],
                limit,
            )
    row(
        "wide states (e in [-15, 15] m)",
        com["baseline", "wide", 0.0],
        com[cand, "wide", 0.0],
        0.0,
    )
    for route in CYCLES:
        key = next(k for k in hfm if k[0] == "baseline" and str(k[1]).endswith(route))
        row(f"HFM {Path(route).name.split('.')[0]}", hfm[key], hfm[cand, key[1]], 0.0)
    return out


def _print_rows(name: str, rows: list[dict]) -> None:
    print(f"{'figure':34s} {'baseline':>10s} {name[:12]:>12s} {'change':>8s}  target")
    for r in rows:
        verdict = "met" if r["met"] else "MISSED"
        print(
            f"{r['figure']:34s} {r['baseline']:10.3f} {r['robust']:12.3f} "
            f"{r['change_pct']:+7.2f}%  < {r['limit_pct']:+.0f}% {verdict}"
        )
    print(f"{name}: {sum(r['met'] for r in rows)} of {len(rows)} targets met")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agent", type=Path, default=data_dir("agents") / "ddpg_robust.zip")
    ap.add_argument("--baseline", type=Path, default=default_agent_path())
    ap.add_argument("--compare", type=Path, nargs="*", default=[])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--write-metadata", action="store_true")
    ap.add_argument("--workers", type=int, default=1, help="episode processes (1: this one)")
    args = ap.parse_args(argv)
    others = {f"compare:{p.stem}": p for p in args.compare}
    agents = {"baseline": args.baseline, "robust": args.agent, **others}
    t0 = time.perf_counter()
    with contextlib.ExitStack() as stack:
        pool = stack.enter_context(WorkerPool(args.workers)) if args.workers > 1 else None
        com = com_figures(agents, args.quick, pool)
        t_com = time.perf_counter() - t0
        hfm = hfm_figures(agents, args.quick, pool)
    rows = targets(com, hfm)
    compared = {name: targets(com, hfm, name) for name in others}
    print(
        f"load average {os.getloadavg()[0]:.2f}; COM {t_com:.0f} s, all "
        f"{time.perf_counter() - t0:.0f} s; baseline {args.baseline}, robust {args.agent}"
    )
    for name, r in {f"robust ({args.agent.name})": rows, **compared}.items():
        _print_rows(name, r)
    delays = {f"{d:g}": {n: com[n, "normal", d] for n in agents} for d in DELAYS}
    print("normal grid by delay:", json.dumps(delays))
    if args.write_metadata and not args.quick:
        meta_file = metadata_path(args.agent)
        meta = json.loads(meta_file.read_text())
        meta["targets"] = {"baseline": args.baseline.name, "rows": rows, "normal_by_delay": delays}
        if compared:
            meta["targets"]["compared"] = {
                str(args.compare[i]): r for i, r in enumerate(compared.values())
            }
        meta_file.write_text(json.dumps(meta, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
