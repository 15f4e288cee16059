"""The per-episode overhead of ``reproduce`` outside the controllers, beside a baseline revision.

Issue 16, item 5: what a COM episode costs a worker (its controller's solves included: the
loop, the log, the row and the log's Arrow table are what changed) and what it costs the main
process (receiving the outcome, writing its row and log, consolidating the table, reading its
episode id as a run does) and what sending an outcome costs the worker, in CPU time
(``process_time``) per episode. An episode's wall time outside its controller's calls is no
measure of it: on a loaded machine its noise exceeds the parts, and IPO plans in ``reset``.
A second child times a worker's whole episode of each kind reproduce runs in numbers (an MPC of
4.2, the delayed IPO, MPC and DRL of 4.3, a DRL and an MPC on the HFM of 4.4), each controller
built before the timing. The baseline revision is exported with ``git archive`` and both
revisions run in fresh processes through ``SUMO_ACC_ROOT``, alternately, each with its own numba
cache folder; medians of the repeats, the ratios in the same run.

    nice python benchmarks/episode_overhead.py [--baseline e0234d0] [--episodes 40] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from reproduce_speed import export

ROOT = Path(__file__).resolve().parent.parent

# Times the parts on section 4.3's batch (the delayed COM: IPO, DRL and their logs).
CHILD = r"""
import json, pickle, sys, tempfile, time
import sumo_acc
assert sumo_acc.__file__.startswith(sys.argv[2]), sumo_acc.__file__
from sumo_acc.batch import runner
from sumo_acc.batch.parsing import load_batch
from sumo_acc.batch.store import ResultStore
from sumo_acc.paths import data_dir

n = int(sys.argv[1])
path = data_dir("experiments") / "sec4_3_delay.toml"
by_kind = {}
for ep in load_batch(path).episodes():
    by_kind.setdefault(ep.controller.kind, []).append(ep)


def cpu(f):
    t = time.process_time()
    f()
    return (time.process_time() - t) / n * 1e3


out = {}
for kind in ("ipo", "drl"):
    sample = by_kind[kind][1 : n + 1]
    runner.execute(by_kind[kind][0])  # builds the controller, loads its kernels
    out[f"worker: {kind} episode"] = cpu(lambda: [runner.execute(ep) for ep in sample])
# what a pool worker does with an outcome before sending it (pickling it; the tree encodes
# its log to its file's bytes first), as this revision's worker loop does
encoded = getattr(runner, "_encoded", lambda outcome, episode_id: outcome)
sample = by_kind["ipo"][1 : n + 1]
outcomes = [runner.execute(ep) for ep in sample]
blobs = []
out["worker: send outcome"] = cpu(
    lambda: blobs.extend(pickle.dumps(encoded(o, ep.id)) for o, ep in zip(outcomes, sample))
)
with tempfile.TemporaryDirectory() as folder:
    store = ResultStore(folder, "b")
    store.prepare()

    def receive_and_store():
        for blob in blobs:
            outcome = pickle.loads(blob)
            store.save(outcome.record, outcome.trajectory)

    out["main: receive + store"] = cpu(receive_and_store)
    rows = {str(o.record["episode_id"]): o.record for o in outcomes}
    out["main: consolidate"] = cpu(lambda: store.consolidate(list(rows), rows))
fresh = load_batch(path).episodes()[:n]  # a run reads an episode's id about ten times
out["main: 10 id reads"] = cpu(lambda: [[ep.id for _ in range(10)] for ep in fresh])
print(json.dumps(out))
"""


# A worker's episode of each kind reproduce runs many of (docs/runner.md section "A worker's
# episode"): every distinct controller is built and its kernels loaded before the timing.
WORKER_CHILD = r"""
import json, math, sys, time
import sumo_acc
assert sumo_acc.__file__.startswith(sys.argv[2]), sumo_acc.__file__
from sumo_acc.batch import runner
from sumo_acc.batch.parsing import load_batch
from sumo_acc.paths import data_dir

n = int(sys.argv[1])
GROUPS = (
    ("4.2 mpc com", "sec4_2_grids.toml", "mpc", "com"),
    ("4.3 ipo com (delayed)", "sec4_3_delay.toml", "ipo", "com"),
    ("4.3 mpc com (delayed)", "sec4_3_delay.toml", "mpc", "com"),
    ("4.3 drl com (delayed)", "sec4_3_delay.toml", "drl", "com"),
    ("4.4 drl hfm", "sec4_4_hfm_speeds.toml", "drl", "hfm"),
    ("4.4 mpc hfm", "sec4_4_hfm_speeds.toml", "mpc", "hfm"),
)
out = {}
for name, file, kind, plant in GROUPS:
    eps = [
        ep
        for ep in load_batch(data_dir("experiments") / file).episodes()
        if ep.controller.kind == kind and ep.plant.kind == plant
    ]
    step = max(1, len(eps) // n)
    sample = (eps[::step] * math.ceil(n / len(eps[::step])))[:n]
    seen = set()
    for ep in sample:  # build each controller once (the batch's cache), outside the timing
        if ep.controller.spec not in seen:
            seen.add(ep.controller.spec)
            runner.execute(ep)
    t = time.process_time()
    for ep in sample:
        runner.execute(ep)
    out[f"worker: {name}"] = (time.process_time() - t) / n * 1e3
print(json.dumps(out))
"""


def measure(root: Path, cache: Path, episodes: int, child: str) -> dict[str, float]:
    """One run of ``child`` (:data:`CHILD` or :data:`WORKER_CHILD`) from ``root``.

    Returns the CPU [ms] per episode of each part the child times.
    """
    env = dict(os.environ, SUMO_ACC_ROOT=str(root), NUMBA_CACHE_DIR=str(cache))
    done = subprocess.run(
        [sys.executable, "-c", child, str(episodes), str(root)],
        env=env,
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    )
    result: dict[str, float] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def main() -> None:
    """Run both revisions alternately; print the medians and the ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="e0234d0", help="git revision to compare with")
    ap.add_argument("--episodes", type=int, default=40, help="episodes per part")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each revision")
    ap.add_argument(
        "--numba-cache", type=Path, default=None, help="keep the numba caches here (default: temp)"
    )
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="episode-overhead-") as tmp:
        roots = {"baseline": export(args.baseline, Path(tmp) / "baseline"), "tree": ROOT}
        caches = args.numba_cache or Path(tmp)
        runs: dict[str, list[dict[str, float]]] = {name: [] for name in roots}
        for _ in range(args.repeat):
            for name, root in roots.items():
                cache = caches / f"numba-{name}"
                parts = measure(root, cache, args.episodes, CHILD)
                parts.update(measure(root, cache, args.episodes, WORKER_CHILD))
                runs[name].append(parts)
    median = {
        name: {k: statistics.median(r[k] for r in rs) for k in rs[0]} for name, rs in runs.items()
    }
    print(f"CPU per episode [ms], median of {args.repeat}; load {os.getloadavg()[0]:.1f}")
    print(f"{'part':36s}{'baseline ' + args.baseline:>18s}{'tree':>10s}{'ratio':>8s}")
    for key, base in median["baseline"].items():
        tree = median["tree"][key]
        print(f"{key:36s}{base:18.3f}{tree:10.3f}{base / tree:8.2f}")


if __name__ == "__main__":
    main()
