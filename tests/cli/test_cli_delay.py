"""``episode`` with an actuation delay: the delayed IPO and the delay-aware MPC (docs/mpc.md)."""

from __future__ import annotations

import json

import pytest

from .conftest import call


def _json(*args: str) -> dict:
    out = call("episode", *args, "--json")
    assert out.code == 0, out.err
    return json.loads(out.out)


def test_ipo_with_a_delay_plans_for_it():
    res = _json("--controller", "ipo", "--delay", "0.4")
    assert res["config"]["model_delay"] == 0.4
    assert res["diagnostics"]["predicted_cost"] == pytest.approx(res["cost"], rel=1e-11)


def test_mpc_delay_auto_is_the_plant_delay():
    auto = _json(
        "--controller", "mpc", "--delay", "0.2", "--model-delay", "auto", "--x0", "2", "1", "0"
    )
    given = _json(
        "--controller", "mpc", "--delay", "0.2", "--model-delay", "0.2", "--x0", "2", "1", "0"
    )
    assert auto["cost"] == given["cost"] and auto["config"]["model_delay"] == 0.2


@pytest.mark.parametrize(
    "args",
    [
        ("--controller", "drl", "--model-delay", "0.2"),
        ("--controller", "ipo", "--model-tau", "0.2"),
        ("--controller", "mpc", "--model-delay", "soon"),
        ("--controller", "mpc", "--model-tau", "0"),
    ],
)
def test_bad_delay_options_are_one_line_errors(args):
    assert call("episode", *args).one_line_error
