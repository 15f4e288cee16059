"""The paper's COM tables: section 4.2's grids on real solvers."""

import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.tables import Method, com_grid, com_single, default_methods


@pytest.fixture(scope="module", params=["normal", "cutin"])
def grid(request):
    return com_grid(request.param, default_methods((5.0,)), workers=2)


def test_mpc_within_half_a_percent_of_ipo_on_average(grid):
    rows = {r["method"]: r for r in grid["rows"]}
    assert grid["n_states"] == 75 and len(grid["per_state"]) == 75 * len(grid["rows"])
    assert rows["IPO"]["vs_ipo_pct"] == 0.0
    assert 0.0 <= rows["MPC h=5 s"]["vs_ipo_pct"] < 0.5
    assert rows["MPC h=5 s"]["solver_failures"] == 0
    # IPO is the optimum of each episode, so no state may beat it (to solver tolerance).
    assert all(r["vs_ipo_pct"] > -1e-6 for r in grid["per_state"])


def test_tables_need_the_ipo_reference():
    with pytest.raises(UserInputError, match="IPO"):
        com_single([m for m in default_methods() if m.label != "IPO"])
    with pytest.raises(UserInputError, match="unknown grid"):
        com_grid("rush-hour")
    with pytest.raises(UserInputError, match="workers"):
        com_grid("normal", workers=0)


def test_methods_are_open_for_more_controllers():
    methods = default_methods((2.5, 5.0))
    assert [m.label for m in methods][-3:] == ["MPC h=2.5 s", "MPC h=5 s", "IPO"]
    assert all(isinstance(m, Method) for m in methods)


BATCH_FILE = """
[batch]
name = "grid_table"
seeds = [0]

[params]
episode_s = 0.5

[[scenarios]]
name = "normal"
kind = "com"
grid = "normal"
v0 = 20.0

[[controllers]]
kind = "linear"

[[controllers]]
kind = "ipo"

[[plants]]
kind = "com"
"""


def test_grid_table_is_the_batch_files_episodes_under_the_reports_arithmetic(tmp_path):
    """com-grid's figures: a batch file's episodes, compared with IPO as the report compares."""
    from sumo_acc.batch import load_batch, load_episodes, run_batch
    from sumo_acc.controllers.ipo_config import IPOConfig
    from sumo_acc.controllers.linear import LinearACCConfig
    from sumo_acc.params import ACCParams
    from sumo_acc.report.results import IPO, pct, pick, with_methods
    from sumo_acc.report.results import Method as Key
    from sumo_acc.report.sec42 import per_state_increase

    methods = [Method("linear", LinearACCConfig()), Method("IPO", IPOConfig())]
    table = com_grid("normal", methods, params=ACCParams(episode_s=0.5), workers=1)
    path = tmp_path / "grid.toml"
    path.write_text(BATCH_FILE, encoding="utf-8")
    rep = run_batch(load_batch(path), tmp_path / "out", workers=0, progress=False)
    df = with_methods(load_episodes(rep.out_dir))
    ref = float(pick(df, IPO)["cost"].mean())
    for row, key in zip(table["rows"], (Key("linear"), IPO), strict=True):
        mean = float(pick(df, key)["cost"].mean())
        assert row["mean_cost"] == pytest.approx(mean, rel=1e-12)
        assert row["vs_ipo_pct"] == pytest.approx(pct(mean, ref), rel=1e-12)
    increase = per_state_increase(df)  # the report's per-state comparison with IPO
    ours = {(r["e0"], r["e_v0"], r["a0"]): r["vs_ipo_pct"] for r in table["per_state"][:75]}
    theirs = {(r.e0, r.ev0, r.a0): r.increase for r in increase.itertuples()}
    assert ours.keys() == theirs.keys() and len(ours) == 75
    for state, value in ours.items():
        assert value == pytest.approx(theirs[state], rel=1e-12, abs=1e-12)
