"""Section 4.3 scores each delayed cost against both optima, and claim c3 reads the delayed one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sumo_acc.report import claims, sec43
from sumo_acc.report.context import Context, Facts
from sumo_acc.report.results import DRL, IPO, MPC5, Results, pct


def _rows(costs):
    return [{"_method": m, "delay [s]": d, "mean cost": c} for (m, d), c in costs.items()]


def test_rows_are_scored_against_the_undelayed_and_the_delayed_optimum(tmp_path: Path):
    costs = {(IPO, 0.0): 10.0, (IPO, 0.4): 10.5, (MPC5, 0.4): 13.0, (DRL, 0.2): 12.0}
    ctx = Context(Results(tmp_path), tmp_path)
    rows = _rows(costs)
    for r in rows:
        sec43._vs_optima(ctx, r, rows)
    mpc, drl, ipo = rows[2], rows[3], rows[1]
    assert mpc["vs IPO, no delay [%]"] == pytest.approx(pct(13.0, 10.0))
    assert mpc["vs delayed IPO [%]"] == pytest.approx(pct(13.0, 10.5))
    assert ipo["vs delayed IPO [%]"] == 0.0
    assert drl["vs delayed IPO [%]"] is None  # no IPO at 0.2 s: no delayed reference
    assert ctx.facts.delay_vs_delayed_ipo == {
        (MPC5, 0.4): mpc["vs delayed IPO [%]"],
        (IPO, 0.4): 0.0,
    }


@pytest.mark.parametrize(("drl", "mpc", "votes"), [(5.0, 9.0, 1), (9.0, 5.0, 0)])
def test_c3_is_retested_against_the_delayed_optimum(drl, mpc, votes):
    f = Facts()
    f.delay_vs_delayed_ipo = {(DRL, 0.4): drl, (MPC5, 0.4): mpc}
    verdict = {v.claim: v for v in claims.claims(f)}["c3"]
    assert "vs delayed IPO" in verdict.evidence
    assert verdict.verdict == ("supported" if votes else "not supported")


def test_steady_state_equals_the_stored_logs_read_by_pandas(tmp_path: Path, capsys) -> None:
    """The column reader gives the numbers of the whole log read as a DataFrame, bit for bit."""
    from sumo_acc.commands.reproduce import run_experiments

    run_experiments(tmp_path, quick=True, workers=0, only=["4.3"], progress=False)
    capsys.readouterr()
    ctx = Context(Results(tmp_path), tmp_path / "report")
    eps = sec43.episodes(ctx)
    for _, g in eps.groupby(["method", "delay"]):
        es, us = [], []
        for r in g.itertuples():
            t = ctx.res.trajectory(r.section, r.episode_id)
            tail = t[t["t"] >= t["t"].max() - sec43.TAIL_S + 1e-9]
            es.append(float(tail["e"].abs().mean()))
            us.append(float(tail["u"].std()))
        assert sec43.steady_state(ctx, g) == (float(np.mean(es)), float(np.mean(us)))
