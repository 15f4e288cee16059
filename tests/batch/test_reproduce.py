"""The paper suite: shipped batch files load and reduce, the report builds."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import load_batch
from sumo_acc.cli import main
from sumo_acc.commands.reproduce import EXPERIMENTS, run_experiments
from sumo_acc.paths import data_dir, project_root

SHIPPED = sorted(p.name for p in data_dir("experiments").glob("*.toml"))


def test_every_section_has_a_shipped_file() -> None:
    assert {f for e in EXPERIMENTS for f in e.files} <= set(SHIPPED)


def test_a_section_of_several_files_loads_them_all_under_its_row(capsys) -> None:
    """The safety section (docs/safety.md section 6): four batches, one status row."""
    from sumo_acc.commands.reproduce import _load_all

    chosen = [e for e in EXPERIMENTS if e.section == "safety"]
    rows, specs = _load_all(chosen, data_dir("experiments"), quick=True)
    capsys.readouterr()
    assert len(rows) == 1 and all(row is rows[0] for row, _ in specs)
    names = [spec.name for _, spec in specs]
    assert names == [load_batch(data_dir("experiments") / f).name for f in chosen[0].files]
    assert rows[0]["batches"] == names and all(spec.is_quick for _, spec in specs)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_batch_files_are_valid(name) -> None:
    spec = load_batch(data_dir("experiments") / name)
    assert spec.episodes()
    assert spec.reduced().episodes()
    assert len(spec.reduced().episodes()) <= len(spec.episodes())


def test_grid_sections_hold_the_papers_rows() -> None:
    spec = load_batch(data_dir("experiments") / "sec4_2_grids.toml")
    eps = spec.episodes()
    per = {
        (e.case.scenario, e.controller.kind, getattr(e.controller.config, "horizon", None))
        for e in eps
    }
    assert {("normal", "mpc", 5.0), ("normal", "ipo", None), ("cutin", "drl", None)} <= per
    assert sum(e.case.scenario == "normal" and e.controller.kind == "ipo" for e in eps) == 75
    delay = load_batch(data_dir("experiments") / "sec4_3_delay.toml")
    assert {p.spec.delay for p in delay.plants} == {0.1, 0.2, 0.4}
    single = load_batch(data_dir("experiments") / "sec4_1_single.toml")
    assert {c.label for c in single.controllers} >= {
        "mpc h=2.5 newton=dense-riccati",
        "mpc h=2.7 newton=dense-riccati",
        "mpc h=2.8 newton=dense-riccati",
        "mpc h=3 newton=dense-riccati",
        "mpc h=5 newton=dense-riccati",
        "ipo",
    }


def test_reproduce_quick_41_and_report(tmp_path: Path, capsys) -> None:
    rows = run_experiments(tmp_path, quick=True, workers=0, only=["4.1"], progress=False)
    capsys.readouterr()
    assert [r["section"] for r in rows] == ["4.1"]
    assert rows[0]["failed"] == 0 and rows[0]["ran"] == rows[0]["episodes"] > 0
    done = subprocess.run(
        [
            sys.executable,
            str(project_root() / "analysis" / "report.py"),
            "--results",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    report = (tmp_path / "report" / "report.md").read_text()
    assert "MPC h=2.5 s" in report and "quick smoke test" in report
    # reduced runs are never compared with the paper's experiment
    assert "paper vs IPO [%]" not in report and "1413.10" not in report
    verdicts = pd.read_csv(tmp_path / "report" / "tables" / "claims.csv")["verdict"]
    assert not verdicts.str.contains("supported").any()
    assert (tmp_path / "report" / "figures" / "sec4_1_cost_vs_horizon.png").stat().st_size > 0
    assert (tmp_path / "report" / "figures" / "sec4_1_timeseries.png").stat().st_size > 0
    assert "Claims of the paper" in report


def test_full_41_report_sets_the_papers_figures_beside_ours(tmp_path: Path) -> None:
    from sumo_acc.report import build_report

    run_experiments(tmp_path, quick=False, workers=0, only=["4.1"], progress=False)
    report = build_report(tmp_path, tmp_path / "report").read_text()
    assert "quick smoke test" not in report
    table = pd.read_csv(tmp_path / "report" / "tables" / "sec4_1.csv").set_index("method")
    assert table.loc["MPC h=2.5 s", "paper vs IPO [%]"] == 1413.1
    diff = table["ours vs IPO [%]"] - table["paper vs IPO [%]"]
    assert (table["diff [pp]"] - diff).abs().max() < 1e-9
    claims = pd.read_csv(tmp_path / "report" / "tables" / "claims.csv").set_index("claim")
    assert claims.loc["c5", "verdict"] in ("supported", "not supported")
    assert claims.loc["c1", "verdict"] == "not tested"  # needs section 4.2


def test_reproduce_rejects_unknown_section(tmp_path: Path, capsys) -> None:
    assert main(["reproduce", "--out", str(tmp_path), "--only", "9.9"]) == 2
    assert "unknown section '9.9'" in capsys.readouterr().err
