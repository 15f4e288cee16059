"""Report section "platoon": rows selected by columns from a real (tiny) platoon batch."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.store import load_vehicles
from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.params import ACCParams
from sumo_acc.report import render, sec_platoon
from sumo_acc.report.context import Context
from sumo_acc.report.results import Results
from sumo_acc.string_stability import acc_string_stable

BATCH = f"""
[batch]
name = "{sec_platoon.BATCHES[0]}"
[params]
episode_s = 3.0
[[scenarios]]
name = "dip"
kind = "platoon"
n = [2, 3]
disturbance = {{kind = "dip", depth = 2.0, start = 0.5, length = 1.5}}
[[controllers]]
kind = "linear"
[[controllers]]
kind = "linear"
name = "weak"
k_v = 0.2
[[controllers]]
kind = "mpc-cacc"
horizon = 1.0
"""


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("platoon")
    path = root / "batch.toml"
    path.write_text(textwrap.dedent(BATCH), encoding="utf-8")
    run_batch(load_batch(path), root / "results", workers=0, progress=False)
    return root / "results"


def _ctx(results: Path, tmp_path: Path) -> Context:
    return Context(Results(results), tmp_path)


def test_table_rows_come_from_the_stored_columns(results: Path, tmp_path: Path) -> None:
    ctx = _ctx(results, tmp_path)
    eps, cars, params = sec_platoon.load(ctx, sec_platoon.BATCHES[0])
    assert params == ACCParams(episode_s=3.0)  # the batch's [params], read from its manifest
    rows = sec_platoon.string_table(eps, sec_platoon._with_peaks(cars), params)
    assert len(rows) == len(eps) == 6
    for row, ep in zip(
        rows, eps.sort_values(["platoon_vehicles", "index"]).itertuples(), strict=True
    ):
        mine = cars[cars["episode_id"] == ep.episode_id]
        assert row["N"] == len(mine) == ep.platoon_vehicles
        assert row["cost per car"] == pytest.approx(mine["cost"].mean())
        assert row["max r_e (L2)"] == pytest.approx(mine["r_e"].max())
        assert (row["string stable"] == "yes") == (max(ep.r_e_max, ep.r_v_max) <= 1.0)
        assert row["saturated car-steps"] == mine["saturated_steps"].sum()
        linear = ep.controller_kind == "linear"
        assert (row["sup abs G_d"] is not None) == linear
        if linear and row["N"] >= 3:  # Parseval: identical linear followers stay under sup|G_d|
            assert row["r_e(3..N) <= sup abs G_d"] == "yes"


@pytest.mark.parametrize(("k_e", "k_v", "k_a"), [(0.2, 1.0, 0.0), (0.5, 0.2, 0.0), (0.1, 0.9, 0.0)])
def test_linear_peak_agrees_with_the_analytic_condition(k_e: float, k_v: float, k_a: float) -> None:
    params = ACCParams()
    row = type("Row", (), {"controller_kind": "linear", "k_e": k_e, "k_v": k_v, "k_a": k_a})
    peak = sec_platoon.linear_peak(row, params)
    assert peak is not None and np.isfinite(peak)
    stable = acc_string_stable(LinearACCConfig(k_e=k_e, k_v=k_v, k_a=k_a), params.t_g, params.tau)
    assert (peak <= 1.0 + 1e-6) == stable


def test_section_renders_tables_and_figures(results: Path, tmp_path: Path) -> None:
    ctx = _ctx(results, tmp_path)
    text = sec_platoon.section(ctx)
    assert "| COM | 3 | linear |" in text and "mpc-cacc" in text
    figs = sorted(p.name for p in (tmp_path / "figures").glob("platoon_*.png"))
    kinds = ("peak", "space_time", "spacing")
    assert figs == sorted(f"platoon_com_n{n}_{k}.png" for n in (2, 3) for k in kinds)
    assert (tmp_path / "tables" / "platoon_string.csv").is_file()
    assert sec_platoon.KEY in [key for key, _title, _fn in render.SECTIONS]


def test_section_says_not_run_without_results(tmp_path: Path) -> None:
    assert "not run" in sec_platoon.section(_ctx(tmp_path / "none", tmp_path))
    assert load_vehicles(tmp_path).empty
