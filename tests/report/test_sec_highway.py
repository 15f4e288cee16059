"""Report section "highway": rows selected by columns from a real (tiny) highway_dense batch."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.paths import data_dir
from sumo_acc.report import render, sec_highway
from sumo_acc.report.context import Context
from sumo_acc.report.results import Results

BATCH = f"""
[batch]
name = "{sec_highway.BATCH}"
seeds = [0, 1]
[params]
episode_s = 1.0
[[scenarios]]
name = "dense"
kind = "highway"
vehicles = 10
density = 2.0
[[scenarios]]
name = "cutin"
kind = "sumo"
route = "{data_dir("routes") / "cutin.rou.xml"}"
duration_s = 1.0
[[controllers]]
kind = "linear"
[[controllers]]
kind = "mpc"
horizon = 1.0
"""


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("results")
    src = root / "b.toml"
    src.write_text(BATCH, encoding="utf-8")
    run_batch(load_batch(src), root, workers=0, progress=False)
    return root


def test_table_is_the_stored_rows_by_simulator_and_method(results: Path) -> None:
    ctx = Context(Results(results), results / "report")
    df = sec_highway.load(ctx)
    rows = sec_highway.table(df)
    assert len(rows) == 4  # 2 simulators x 2 controllers
    stored = pd.read_parquet(results / sec_highway.BATCH / "episodes.parquet")
    for row in rows:
        kind = "highway" if row["simulator"].startswith("highway") else "sumo"
        ctrl = "linear" if row["controller"] == "linear" else "mpc"
        sel = stored[(stored["scenario_kind"] == kind) & (stored["controller_kind"] == ctrl)]
        assert row["episodes"] == len(sel) == 2
        assert row["cost mean (completed)"] == pytest.approx(sel["cost"].mean(), rel=1e-12)
    for sim in sec_highway.SIMULATORS.values():
        block = [r for r in rows if r["simulator"] == sim]
        by_cost = sorted(block, key=lambda r: r["cost mean (completed)"])
        assert [r["rank"] for r in by_cost] == [1, 2]


def test_section_renders_in_the_report(results: Path) -> None:
    assert (sec_highway.KEY, sec_highway.TITLE, sec_highway.section) in render.SECTIONS
    ctx = Context(Results(results), results / "report")
    text = sec_highway.section(ctx)
    assert "| highway-env (IDM/MOBIL, 3 lanes) | linear |" in text
    assert (results / "report" / "tables" / "highway_dense.csv").is_file()
    assert (results / "report" / "figures" / "highway_dense_timeseries.png").is_file()
    empty = Context(Results(results / "nothing"), results / "r2")
    assert "_not run_" in sec_highway.section(empty)
