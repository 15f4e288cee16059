"""The string-stability study: Parseval's bound for the linear controllers, saturation, figures."""

from dataclasses import replace

import numpy as np
import pytest

from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.studies.platoon import (
    StringStudy,
    format_table,
    platoon_figures,
    run_case,
    run_study,
    string_row,
)

SHORT = StringStudy(n=4, duration=30.0, controllers=("linear", "linear-cacc"))


def test_linear_l2_ratios_are_bounded_by_the_transfer_function(params):
    """Identical linear followers: ||e_i||_2 / ||e_{i-1}||_2 <= sup |G_d| for cars 3..N."""
    rows, results = run_study(SHORT, params)
    for row in rows:
        assert row["saturated_steps"] == 0 and row["status"] == "ok"
        assert np.isfinite(row["sup_G_d"])
        assert max(row["r_e"][1:]) <= row["sup_G_d"] + 1e-9
        assert row["stable"] == (max(row["r_e"] + row["r_v"]) <= 1.0)
        peaks = np.abs(results[row["controller"]].columns["e"]).max(axis=1)
        np.testing.assert_array_equal(row["peak_e"], peaks)
    assert "| linear-cacc |" in format_table(rows, SHORT)


def test_a_saturating_run_says_so(params):
    """A hard brake beyond u_min: the row counts exactly the steps the linear ACC clipped."""
    study = replace(SHORT, disturbance=LeadDisturbance("brake", depth=12.0, length=2.0))
    res = run_case(study, "linear", params)
    row = string_row("linear", res, params, study)
    u = res.columns["u"]
    assert row["saturated_steps"] > 0
    assert row["saturated_steps"] == int(np.sum(u <= params.u_min + 1e-9))


def test_figures_are_written(tmp_path, params):
    _, results = run_study(replace(SHORT, duration=10.0, controllers=("linear",)), params)
    paths = platoon_figures(results, tmp_path, "_t")
    assert [p.name for p in paths] == [
        "spacing_error_t.png",
        "peak_error_t.png",
        "space_time_t.png",
    ]
    assert all(p.stat().st_size > 1000 for p in paths)


@pytest.mark.parametrize("kind", ["mpc-cacc", "drl"])
def test_other_controllers_run_without_a_transfer_function(params, kind):
    study = replace(SHORT, n=3, duration=8.0, controllers=(kind,))
    (row,), _ = run_study(study, params)
    assert np.isnan(row["sup_G_d"]) and len(row["peak_e"]) == 3


def test_native_sumo_acc_platoon_starts_at_equilibrium_and_is_measured():
    """SUMO's ACC in SUMO: at rest before the dip, the lead drives it, same metrics."""
    from sumo_acc.paths import project_root
    from sumo_acc.platoon.sumo_native import native_platoon
    from sumo_acc.studies.platoon import native_row

    route = project_root() / "routes" / "platoon5_native_acc.rou.xml"
    run = native_platoon(route, warmup=2.0)
    before = run.t < 5.0  # the dip starts at 5 s
    np.testing.assert_allclose(run.e[1:, before], 0.0, atol=1e-6)
    dip = LeadDisturbance("dip", depth=2.0, start=5.0, length=6.0)
    np.testing.assert_allclose(run.v[0], dip.speeds(20.0, 0.1, len(run.t))[: len(run.t)], atol=1e-6)
    row = native_row(run)
    assert row["controller"] == "sumo:ACC" and len(row["peak_e"]) == 5
    assert row["stable"] == (max(row["r_e"] + row["r_v"]) <= 1.0)
