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
