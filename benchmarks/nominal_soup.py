r"""Weight averages ("soups") of fine-tuned nominal agents, chosen by selection (docs/rl.md).

The fine-tunes of ``ddpg_com`` (``benchmarks/nominal_seeds.py``, recipes ``ft*``) all start from
the same weights, so their actors stay in one basin and can be averaged parameter by parameter
(the "model soups" of Wortsman et al., 2022). The ingredients are each run's snapshot with the
best selection score (``sumo_acc.rl.evaluation.selection_figures``: 100 states from each test
grid's box, never the grid states), read from the rows ``benchmarks/nominal_selection.py --csv``
wrote. The greedy soup (Wortsman's) takes them best first and keeps each one whose addition
lowers the soup's selection score; the uniform soup averages all of them. The test grids of
section 4.2 are scored after the choice only, as ``nominal_selection.py`` scores them (the COM
episodes of ``com_episode_costs`` against IPO), beside each ingredient's own figures.

    nice python benchmarks/nominal_soup.py --rows runs/nominal3/sel.csv \\
        --runs ftwideclr-s0 ftwideclr-s1 ... --out runs/nominal3/soup/ddpg_nom.zip

``--out`` writes the greedy soup as an agent file (the SB3 zip with every network of the policy
averaged, the first ingredient's optimiser state and spaces, and its numpy actor beside it) and
``<out>.soup.json`` with the ingredients and every figure printed. ``--ship NAME`` writes it as
``agents/NAME.zip`` with the files ``scripts/ship_agent.py`` writes (its functions: the test
figures with the DRL controller in the loop, the metadata, the training curve of the
ingredients' runs), the metadata's run being the best ingredient's and ``soup`` listing all.
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sumo_acc.controllers.drl import load_actor, load_policy, numpy_actor, save_numpy_actor
from sumo_acc.params import GRIDS
from sumo_acc.paths import data_dir
from sumo_acc.rl.evaluation import (
    com_episode_costs,
    selection_figures,
    selection_states,
    validation_states,
)
from sumo_acc.rl.reference import increase_pct, ipo_costs
from sumo_acc.threads import single_threaded_blas


def soup_params(paths: Sequence[Path]) -> tuple[dict[str, Any], dict[str, Any], Any]:
    """The first agent zip's (data, params, torch variables), its policy's tensors averaged.

    Every floating-point tensor of the policy (actor, critic and their targets) is the plain
    mean over ``paths``; integer buffers and the optimiser states are the first agent's.
    """
    from stable_baselines3.common.save_util import load_from_zip_file

    loaded = [load_from_zip_file(Path(p), device="cpu", print_system_info=False) for p in paths]
    data, params, variables = loaded[0]
    policies = [p[1]["policy"] for p in loaded]
    if any(set(p) != set(policies[0]) for p in policies):
        raise SystemExit("soup: the agents have different networks")
    mean = {}
    for key, first in policies[0].items():
        if first.is_floating_point():
            stack = [p[key].double() for p in policies]
            mean[key] = (sum(stack[1:], stack[0]) / len(stack)).to(first.dtype)
        else:
            mean[key] = first
    return data, {**params, "policy": mean}, variables


def write_soup(paths: Sequence[Path], out: Path) -> Any:
    """Write the soup of ``paths`` as the agent file ``out`` (zip and numpy actor); its policy."""
    from stable_baselines3.common.save_util import save_to_zip_file

    data, params, variables = soup_params(paths)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_to_zip_file(out, data=data, params=params, pytorch_variables=variables)
    policy = load_policy(out)
    save_numpy_actor(policy, out)
    return policy


def greedy_soup(
    ranked: Sequence[Path], score: Callable[[Sequence[Path]], float]
) -> tuple[list[Path], list[float]]:
    """Wortsman's greedy soup: best ingredient first, each next one kept if the score drops.

    ``ranked`` is sorted best first; ``score`` is lower-is-better. Returns the ingredients kept
    and the score after each candidate was tried (the soup's running score).
    """
    soup = [ranked[0]]
    best = score(soup)
    trace = [best]
    for cand in ranked[1:]:
        trial = score([*soup, cand])
        if trial < best:
            soup, best = [*soup, cand], trial
        trace.append(best)
    return soup, trace


class Scorer:
    """Selection figures (what chooses) and grid figures (the test) of an actor, vs IPO [%]."""

    def __init__(self, ipo_cache: Path, sel_cache: Path) -> None:
        self.sel = selection_states()
        self.sel_ipo = {k: float(ipo_costs(x, sel_cache).mean()) for k, x in self.sel.items()}
        self.grids = {k: g.states() for k, g in GRIDS.items()}
        self.grid_ipo = {k: ipo_costs(x, ipo_cache) for k, x in self.grids.items()}

    def selection(self, paths: Sequence[Path]) -> float:
        """The soup's selection score (the mean of its two grid boxes' figures)."""
        return selection_figures(_actor(paths), self.sel, self.sel_ipo)["score"]

    def figures(self, paths: Sequence[Path]) -> dict[str, float]:
        """Selection figures and the test grids' figures of the soup of ``paths``."""
        actor = _actor(paths)
        figs = {f"sel_{k}": v for k, v in selection_figures(actor, self.sel, self.sel_ipo).items()}
        for k, x in self.grids.items():
            figs[k] = increase_pct(com_episode_costs(actor, x), self.grid_ipo[k])
        return figs


def _actor(paths: Sequence[Path]) -> Any:
    """The numpy actor of the soup of ``paths`` (not written anywhere)."""
    _, params, _ = soup_params(paths)
    policy = load_policy(Path(paths[0]))
    policy.load_state_dict(params["policy"])
    return numpy_actor(policy)


def ingredients(rows_csv: Path, runs: Sequence[str]) -> list[dict[str, Any]]:
    """Each run's snapshot with the best selection score, best first (rows of nominal_selection)."""
    with rows_csv.open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["run"] in runs]
    picks = []
    for run in runs:
        mine = [r for r in rows if r["run"] == run]
        if not mine:
            raise SystemExit(f"soup: no rows of run {run} in {rows_csv}")
        picks.append(min(mine, key=lambda r: float(r["sel_score"])))
    return sorted(picks, key=lambda r: float(r["sel_score"]))


def _ship_agent() -> Any:
    """scripts/ship_agent.py as a module (a script, not part of the package)."""
    path = Path(__file__).resolve().parents[1] / "scripts" / "ship_agent.py"
    spec = importlib.util.spec_from_file_location("ship_agent", path)
    module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(module)  # type: ignore[union-attr]
    return module


def ship(name: str, soup: Sequence[Path], record: dict[str, Any], args: Any) -> dict[str, Any]:
    """``agents/NAME.*`` of the soup, as ``scripts/ship_agent.py`` writes an agent's files.

    The metadata's ``training_run`` is the best ingredient's run, at the latest ingredient's
    step (the soup needs every ingredient up to its own step); ``soup`` holds every ingredient.
    """
    from sumo_acc.report import training

    tool = _ship_agent()
    runs = [tool.summarise_run(Path(p).parents[1]) for p in soup]
    agent = data_dir("agents") / f"{name}.zip"
    write_soup(soup, agent)
    steps = [int(Path(p).stem.split("_")[0]) for p in soup]
    walls = [
        next(
            float(r["wall_s"]) for r in tool._eval_rows(Path(p).parents[1]) if int(r["steps"]) == k
        )
        for p, k in zip(soup, steps, strict=True)
    ]
    val20 = float(com_episode_costs(load_actor(agent), validation_states()).mean())
    chosen = {
        **runs[0],
        "best_val_cost": val20,  # the training's validation states, as ship_agent's --select grids
        "best_step": max(steps),
        "wall_s_at_best": sum(walls),  # every ingredient's training up to its snapshot [s]
        "agent_file": str(agent),
        "selection": {
            **{k[4:]: v for k, v in record["greedy"].items() if k[:4] == "sel_"},
            "snapshot": f"greedy soup of {len(soup)}",
        },
    }
    with single_threaded_blas():
        figures, eval_s = tool.test_figures(agent, args.ipo_cache)
    meta_args = argparse.Namespace(
        name=name, select="grids", ipo_cache=args.ipo_cache, command=args.command
    )
    meta = tool.metadata(meta_args, runs, chosen, figures, eval_s)
    meta["soup"] = record
    agent.with_suffix(".json").write_text(json.dumps(meta, indent=2))
    (agent.parent / f"{name}_per_state.json").write_text(json.dumps(figures, indent=1))
    curve = [*map(str, sorted({Path(p).parents[1] for p in soup})), "--out"]
    training.main(
        [*curve, str(agent.parent / f"{name}_training.png"), "--ipo-cache", str(args.ipo_cache)]
    )
    return dict(meta["test"])


def _line(label: str, figs: dict[str, float]) -> str:
    return (
        f"  {label:34s} sel {figs['sel_score']:+6.2f}  normal {figs['normal']:+6.2f}  "
        f"cutin {figs['cutin']:+6.2f}"
    )


def main(argv: list[str] | None = None) -> None:
    """Score the ingredients, the uniform and the greedy soup; write the greedy one (--out)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=Path, required=True, help="nominal_selection.py --csv rows")
    ap.add_argument("--runs", nargs="+", required=True, help="run names whose picks are mixed")
    ap.add_argument("--ipo-cache", type=Path, default=Path("agents/ddpg_com_ipo_reference.json"))
    ap.add_argument(
        "--selection-ipo-cache", type=Path, default=Path("agents/selection_ipo_reference.json")
    )
    ap.add_argument("--out", type=Path, default=None, help="write the greedy soup here (.zip)")
    ap.add_argument("--ship", default="", help="ship the greedy soup as agents/NAME.zip")
    ap.add_argument("--command", default="", help="the command lines that produced the runs")
    args = ap.parse_args(argv)
    picks = ingredients(args.rows, args.runs)
    paths = [Path(r["path"]) for r in picks]
    with single_threaded_blas():
        scorer = Scorer(args.ipo_cache, args.selection_ipo_cache)
        print("ingredients (each run's pick by the selection score), best first:")
        for r in picks:
            figs = {k: float(r[k]) for k in ("sel_score", "normal", "cutin")}
            print(_line(f"{r['run']} {int(float(r['step']))} {r['kind']}", figs))
        uniform = scorer.figures(paths)
        soup, trace = greedy_soup(paths, scorer.selection)
        greedy = scorer.figures(soup)
    print(_line(f"uniform soup of {len(paths)}", uniform))
    print(_line(f"greedy soup of {len(soup)}", greedy))
    print("  greedy trace (selection score):", " ".join(f"{s:.3f}" for s in trace))
    record = {
        "ingredients": [str(p) for p in soup],
        "candidates": [
            {k: r[k] for k in ("run", "step", "kind", "path", "sel_score")} for r in picks
        ],
        "greedy": greedy,
        "greedy_trace": trace,
        "uniform": uniform,
    }
    if args.out:
        write_soup(soup, args.out)
        args.out.with_suffix(".soup.json").write_text(json.dumps(record, indent=2))
    if args.ship:
        test = ship(args.ship, soup, record, args)
        print(json.dumps({k: v.get("vs_ipo_pct") for k, v in test.items() if "vs_ipo_pct" in v}))
    print(json.dumps({"greedy": greedy, "uniform": uniform, "n_greedy": len(soup)}))


if __name__ == "__main__":
    main()
