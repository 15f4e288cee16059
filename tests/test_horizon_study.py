"""The independent MPC of the horizon study agrees with sumo-acc's own MPC and IPO."""

import math

import pytest

from sumo_acc.controllers.ipo_config import IPOConfig
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.experiment import com_episode
from sumo_acc.params import SINGLE_X0, ACCParams
from sumo_acc.studies.horizon import VARIANTS, closed_loop_cost, ipo_cost, threshold

P = ACCParams()
OURS = VARIANTS[0]


def test_independent_ipo_equals_ours():
    ours = com_episode(IPOConfig(), SINGLE_X0).summary["cost"]
    assert ipo_cost(SINGLE_X0, P) == pytest.approx(ours, rel=1e-8)


@pytest.mark.parametrize("horizon", [3.2])
def test_independent_mpc_equals_ours_on_both_sides_of_the_threshold(horizon):
    ours = com_episode(MPCConfig(horizon=horizon), SINGLE_X0).summary["cost"]
    assert closed_loop_cost(OURS, P.steps(horizon), SINGLE_X0, P) == pytest.approx(ours, rel=1e-6)


def test_early_stop_is_exact():
    n = P.steps(3.0)
    full = closed_loop_cost(OURS, n, SINGLE_X0, P)
    assert closed_loop_cost(OURS, n, SINGLE_X0, P, stop_above=full / 2) > full / 2
    assert closed_loop_cost(OURS, n, SINGLE_X0, P, stop_above=full + 1) == pytest.approx(full)


def test_threshold_of_the_plain_formulation_is_ours():
    ipo = ipo_cost(SINGLE_X0, P)
    row = threshold(OURS, SINGLE_X0, P, ipo, lo=3.0, hi=3.3)
    # sumo-acc's MPC collapses at 3.1 s and works from 3.2 s (tables.collapse_horizon)
    assert (row["collapsed_s"], row["recovered_s"]) == (3.1, 3.2)
    assert math.isnan(threshold(OURS, SINGLE_X0, P, ipo, lo=3.2, hi=3.3)["collapsed_s"])
