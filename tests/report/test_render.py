"""The report's jobs: forked processes write what one process writes; failures are named."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from sumo_acc.commands.reproduce import run_experiments
from sumo_acc.report import build_report, render, sec41
from sumo_acc.report.context import Context
from sumo_acc.report.results import Results


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("report") / "results"
    run_experiments(root, quick=False, workers=0, only=["4.1"], progress=False)
    return root


def _files(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def test_forked_sections_equal_serial_ones(results: Path, tmp_path: Path, monkeypatch) -> None:
    res = Results(results)
    forked = Context(res, tmp_path / "forked")
    texts = render._sections(forked)
    monkeypatch.setattr(render.os, "cpu_count", lambda: 1)  # one core: in turn
    serial = Context(res, tmp_path / "serial")
    assert render._sections(serial) == texts
    assert forked.facts == serial.facts
    assert forked.facts.single_vs_ipo and forked.facts.step_s_median  # came back from 4.1
    assert [t.split("\n", 1)[0] for t in texts] == [f"## {s} {t}" for s, t, _ in render.SECTIONS]
    assert _files(tmp_path / "forked") == _files(tmp_path / "serial")


def test_forked_report_equals_serial_one(results: Path, tmp_path: Path, monkeypatch) -> None:
    """``report.md``, every table and every figure: the same bytes from both builds."""
    build_report(results, tmp_path / "forked")
    monkeypatch.setattr(render.os, "cpu_count", lambda: 1)
    build_report(results, tmp_path / "serial")
    forked = _files(tmp_path / "forked")
    assert forked == _files(tmp_path / "serial")
    assert {"report.md", "tables/claims.csv", "figures/sec4_1_timeseries.png"} <= set(forked)


def test_jobs_longest_first_each_figure_drawn_once_and_linked(results: Path, tmp_path) -> None:
    ctx = Context(Results(results), tmp_path)
    todo = render.jobs(ctx)
    assert [j.rows for j in todo] == sorted((j.rows for j in todo), reverse=True)
    figures = {j.name.removeprefix("figure ") for j in todo if j.name.startswith("figure ")}
    assert figures == set(ctx.elsewhere) == {"sec4_1_cost_vs_horizon", "sec4_1_timeseries"}
    section = next(j for j in todo if j.name == "section 4.1").run()
    assert isinstance(section, tuple)
    assert not (tmp_path / "figures").exists()  # the section links its figures, draws none
    for name in figures:
        assert section[0].count(f"(figures/{name}.png)") == 1
    drawn = {j.name: j.run() for j in todo if j.name.startswith("figure ")}
    assert {p.stem for p in (tmp_path / "figures").iterdir()} == figures
    assert sorted(drawn.values()) == sorted(f"figures/{n}.png" for n in figures)


def _fails(*args, **kwargs):
    raise ValueError("no figure today")


def _dies(*args, **kwargs):
    os._exit(3)  # a report process that dies without a word (a crash, the OOM killer)


@pytest.mark.parametrize("cores", [1, 2])
def test_a_failing_figure_job_is_named(results, tmp_path, monkeypatch, cores) -> None:
    monkeypatch.setattr(sec41, "horizon_figure", _fails)
    monkeypatch.setattr(render.os, "cpu_count", lambda: cores)
    with pytest.raises(render.ReportError, match="figure sec4_1_cost_vs_horizon failed: Value"):
        build_report(results, tmp_path / "out")


def test_a_dying_report_process_is_an_error_not_a_hang(results, tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(sec41, "horizon_figure", _dies)
    monkeypatch.setattr(render.os, "cpu_count", lambda: 2)
    with pytest.raises(render.ReportError, match="a report process died"):
        build_report(results, tmp_path / "out")
