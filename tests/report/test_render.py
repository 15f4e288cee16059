"""The report's sections rendered by forked processes equal the sections rendered in turn."""

from __future__ import annotations

from pathlib import Path

from sumo_acc.commands.reproduce import run_experiments
from sumo_acc.report import render
from sumo_acc.report.context import Context
from sumo_acc.report.results import Results


def test_forked_sections_equal_serial_ones(tmp_path: Path, monkeypatch, capsys) -> None:
    results = tmp_path / "results"
    run_experiments(results, quick=False, workers=0, only=["4.1"], progress=False)
    capsys.readouterr()
    res = Results(results)
    forked = Context(res, tmp_path / "forked")
    texts = render._sections(forked)
    monkeypatch.setattr(render.os, "cpu_count", lambda: 1)  # one core: in turn
    serial = Context(res, tmp_path / "serial")
    assert render._sections(serial) == texts
    assert forked.facts == serial.facts
    assert forked.facts.single_vs_ipo and forked.facts.step_s_median  # came back from 4.1
    assert [t.split("\n", 1)[0] for t in texts] == [f"## {s} {t}" for s, t, _ in render.SECTIONS]
    for name in ("sec4_1_timeseries.png", "sec4_1_cost_vs_horizon.png"):  # by the processes
        assert (tmp_path / "forked" / "figures" / name).read_bytes() == (
            tmp_path / "serial" / "figures" / name
        ).read_bytes()
