"""The agents section: every shipped agent beside MPC and the references, c3 per agent."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import BatchSpec, load_batch, run_batches
from sumo_acc.commands.reproduce import _chosen
from sumo_acc.paths import data_dir
from sumo_acc.report import claims, render, sec43, sec44, sec45, sec_agents
from sumo_acc.report.context import Context, Facts
from sumo_acc.report.results import DRL, IPO, MPC5, Method, Results, pct, pick
from sumo_acc.rl import agents

OTHER = Method("drl", None, agents.available()[-1])  # a shipped agent that is not the default


def _one_cycle(spec: BatchSpec) -> BatchSpec:
    """A drive-cycle batch on its first route only (the shortest test of the cycle table)."""
    if spec.scenarios[0][1] != "sumo":
        return spec
    name, kind, cases = spec.scenarios[0]
    return dataclasses.replace(spec, scenarios=((name, kind, cases[:1]),))


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    """Quick results of sections 4.2-4.5 and of the agents batches (one drive cycle)."""
    out = tmp_path_factory.mktemp("agents")
    folder = data_dir("experiments")
    files = [f for e in _chosen([sec_agents.KEY]) for f in e.files]
    specs = [_one_cycle(load_batch(folder / f).reduced()) for f in files]
    reports = run_batches(specs, out, workers=0, progress=False)
    assert all((r.table["status"] != "failed").all() and r.ran == r.planned for r in reports)
    return out


def test_every_shipped_agent_is_in_every_table(results: Path, tmp_path: Path) -> None:
    ctx = Context(Results(results), tmp_path)
    text = sec_agents.section(ctx)
    tables = tmp_path / "tables"
    for name in ("grids", "delay", "hfm", "cycles"):
        methods = set(pd.read_csv(tables / f"agents_{name}.csv")["method"])
        assert {agents.describe(a) for a in agents.available()} <= methods, name
        assert MPC5.label in methods
    assert "### The delay table (section 4.3)" in text
    assert ctx.facts == Facts()  # the claims table's facts are the paper sections' own


def test_grid_rows_equal_the_stored_costs(results: Path, tmp_path: Path) -> None:
    res = Results(results)
    rows = sec_agents.grid_table(sec_agents.both(Context(res, tmp_path), "4.2"))
    for r in rows:
        grid = pd.concat([res.ok("4.2"), res.ok("agents 4.2")])
        grid = grid[grid["scenario"] == r["scenario"]]
        mine = grid[[m.label == r["method"] for m in grid["method"]]]
        ipo = float(pick(grid, IPO)["cost"].mean())
        assert r["vs IPO [%]"] == pytest.approx(pct(float(mine["cost"].mean()), ipo), rel=1e-12)


def test_the_default_agents_delay_rows_are_section_43s(results: Path, tmp_path: Path) -> None:
    """The same function on more rows: the rows the paper's section has are unchanged."""
    ctx = Context(Results(results), tmp_path)
    paper = {(r["method"], r["delay [s]"]): r for r in sec43.table(ctx, sec43.episodes(ctx))}
    rows, facts = sec_agents.delay_table(ctx)
    ours = {(r["method"], r["delay [s]"]): r for r in rows}
    assert paper.keys() < ours.keys()
    for key, r in paper.items():
        assert {k: v for k, v in r.items() if k != "_method"} == ours[key]
    assert (OTHER, 0.4) in facts.delay_vs_none and (DRL, 0.4) in facts.delay_vs_none


def test_the_default_agents_c3_evidence_is_the_claims_tables(results: Path, tmp_path: Path):
    """The default agent's c3 row equals claim c3 from the paper sections' own facts."""
    assert (sec_agents.KEY, sec_agents.TITLE, sec_agents.section) in render.SECTIONS
    ctx = Context(Results(results), tmp_path)
    sec43.table(ctx, sec43.episodes(ctx))
    sec44.table(ctx, ctx.res.ok("4.4"))
    cycles = ctx.res.ok("4.5")
    sec45.table(ctx, cycles.assign(cycle=cycles["route"].map(sec45.cycle_name)))
    c3 = {v.claim: v for v in claims.claims(ctx.facts, ctx.quick)}["c3"]
    sec_agents.section(dataclasses.replace(ctx, facts=Facts()))
    verdicts = pd.read_csv(tmp_path / "tables" / "agents_c3.csv").set_index("agent")
    assert verdicts.loc[DRL.label, "evidence"] == c3.evidence
    assert "vs delayed IPO" in c3.evidence and "MPC" in c3.evidence
    assert list(verdicts.index) == [agents.describe(a) for a in agents.available()]
    assert verdicts["c3"].str.startswith("not tested (quick").all()  # reduced: no verdicts


@pytest.mark.parametrize(
    ("other", "default", "verdict"), [(5.0, 9.0, "supported"), (9.0, 5.0, "not supported")]
)
def test_c3_reads_the_agent_it_is_given(other, default, verdict) -> None:
    f = Facts()
    f.delay_vs_delayed_ipo = {(OTHER, 0.4): other, (DRL, 0.4): default, (MPC5, 0.4): 7.0}
    f.safety_delay = {("DRL", 0.3): 1.0, ("paper MPC", 0.3): 2.0}  # the default agent's
    assert claims.c3(f, OTHER) == (
        verdict,
        f"delay 0.4 s vs delayed IPO: DRL {other:+.1f} %, MPC +7.0 %",
    )
    state, evidence = claims.c3(f)
    assert "0.3 s" in evidence and state != verdict
