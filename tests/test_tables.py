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
