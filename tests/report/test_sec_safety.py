"""Report section "safety": the hard-constraint table from a real (tiny) safety batch."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.report import sec_safety
from sumo_acc.report.context import Context
from sumo_acc.report.results import Results

BATCH = f"""
[batch]
name = "{sec_safety.BATCH}"
[params]
episode_s = 1.5
[[scenarios]]
name = "brake6"
kind = "com"
x0 = [0.0, 0.0, 0.0]
v0 = 15.0
lead_brake = [0.0, 6.0]
stop_at_collision = true
[[controllers]]
kind = "mpc-safe"
horizon = 1.0
lead_model = "braking"
[[controllers]]
kind = "mpc"
horizon = 1.0
[[controllers]]
name = "ipo-safe-brake6"
kind = "ipo-safe"
brake_decel = 6.0
[[controllers]]
name = "ipo-safe-cruise"
kind = "ipo-safe"
"""


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("results")
    src = root / "b.toml"
    src.write_text(BATCH, encoding="utf-8")
    run_batch(load_batch(src), root, workers=0, progress=False)
    return root


def test_table_is_the_stored_rows_and_drops_the_ipo_planned_for_another_lead(
    results: Path,
) -> None:
    stored = pd.read_parquet(results / sec_safety.BATCH / "episodes.parquet")
    assert len(stored) == 4
    table = sec_safety.hard_constraint_table(sec_safety.load(Context(Results(results), results)))
    assert len(table) == 3  # the cruise-planned constrained IPO does not face a cruising lead
    for row in table.to_dict("records"):
        sel = stored[stored["controller_kind"] == row["controller_kind"]]
        if row["controller_kind"] == "ipo-safe":
            sel = sel[sel["brake_decel"] == 6.0]
        assert len(sel) == 1
        assert row["cost"] == pytest.approx(float(sel["cost"].iloc[0]), rel=1e-12)
        assert row["violations [steps]"] == int(sel["safety_violations"].iloc[0])
        assert row["min gap [m]"] == float(sel["gap_min"].iloc[0])
    # feasible from the start: the constrained optimum knows the lead and keeps the margin
    ipo = table[table["controller_kind"] == "ipo-safe"].iloc[0]
    assert ipo["violations [steps]"] == 0 and ipo["infeasible steps"] == 0


def test_c4_needs_drl_and_the_section_renders(results: Path) -> None:
    ctx = Context(Results(results), results / "report")
    state, _ = sec_safety.c4_verdict(sec_safety.hard_constraint_table(sec_safety.load(ctx)))
    assert state == "not tested"  # no DRL in this batch
    text = sec_safety.section(ctx)
    assert "mpc-safe (braking)" in text and "**c4** (not tested)" in text
    assert "_not run_" in sec_safety.section(Context(Results(results / "none"), results / "r"))


DELAY_BATCH = f"""
[batch]
name = "{sec_safety.DELAY_BATCH}"
[params]
episode_s = 1.5
[[scenarios]]
name = "normal"
kind = "com"
x0 = [[5.0, 2.0, 0.0], [-3.0, 1.0, 0.0]]
v0 = 20.0
[[controllers]]
kind = "mpc"
horizon = 1.0
[[controllers]]
kind = "mpc"
horizon = 1.0
model_delay = "auto"
[[controllers]]
kind = "ipo"
model_delay = "auto"
[[plants]]
kind = "com"
delay = [0.2, 0.3]
"""


@pytest.fixture(scope="module")
def delay_results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("delay")
    src = root / "d.toml"
    src.write_text(DELAY_BATCH, encoding="utf-8")
    run_batch(load_batch(src), root, workers=0, progress=False)
    return root


def test_delay_table_tells_the_mpcs_apart_by_column_and_scores_against_the_delayed_ipo(
    delay_results: Path,
) -> None:
    ctx = Context(Results(delay_results), delay_results / "report")
    stored = pd.read_parquet(delay_results / sec_safety.DELAY_BATCH / "episodes.parquet")
    rows = sec_safety.delay_table(ctx, sec_safety.load(ctx, sec_safety.DELAY_BATCH))
    assert {r["method"] for r in rows} == {"paper MPC", "delay-aware MPC", "delayed IPO"}
    assert len(rows) == 6 and all(r["episodes"] == 2 for r in rows)
    for r in rows:
        at = stored[stored["delay"] == r["delay [s]"]]
        told = at["model_delay"].notna()
        kind = {"paper MPC": "mpc", "delay-aware MPC": "mpc", "delayed IPO": "ipo"}[r["method"]]
        sel = at[(at["controller_kind"] == kind) & (told == (r["method"] != "paper MPC"))]
        opt = at[(at["controller_kind"] == "ipo") & told]["cost"].mean()
        assert r["mean cost"] == pytest.approx(sel["cost"].mean(), rel=1e-12)
        expect = 100.0 * (sel["cost"].mean() - opt) / opt
        assert r["vs delayed IPO [%]"] == pytest.approx(expect, rel=1e-9, abs=1e-12)
        assert ctx.facts.safety_delay[(r["method"], r["delay [s]"])] == r["vs delayed IPO [%]"]
    # the optimum for the plant's delay is no dearer than either MPC that faces the same delay
    for d in (0.2, 0.3):
        best = [r for r in rows if r["delay [s]"] == d and r["method"] == "delayed IPO"][0]
        assert all(r["mean cost"] >= best["mean cost"] - 1e-9 for r in rows if r["delay [s]"] == d)
    text = sec_safety.section(ctx)
    assert "Actuation delay" in text and "figures/safety_cost_vs_delay.png" in text


def test_claims_read_the_safety_sections_facts() -> None:
    from sumo_acc.report import claims
    from sumo_acc.report.context import Facts

    f = Facts()
    assert claims._c4(f)[0] == "not tested"
    f.c4 = ("supported", "evidence")
    assert claims._c4(f) == ("supported", "evidence")
    f.safety_delay = {("DRL", 0.3): 5.0, ("paper MPC", 0.3): 9.0, ("DRL", 0.4): 1.0}
    f.delay_vs_delayed_ipo = {}
    tests = claims._c3_safety_delays(f)
    assert len(tests) == 1 and tests[0][1]  # 0.4 lacks the MPC; at 0.3 DRL loses less
