"""The weight averages of benchmarks/nominal_soup.py (docs/rl.md, "Ninth stop")."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from sumo_acc.controllers.drl import load_actor, load_policy, numpy_actor
from sumo_acc.paths import data_dir

ROOT = Path(__file__).resolve().parents[2]
COM, FT = data_dir("agents") / "ddpg_com.zip", data_dir("agents") / "ddpg_ft.zip"
STATES = np.random.default_rng(2).uniform([-20, -5, -3], [5, 5, 2], (64, 3))


@pytest.fixture(scope="module")
def soup():
    spec = importlib.util.spec_from_file_location(
        "nominal_soup", ROOT / "benchmarks" / "nominal_soup.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_soup_of_one_agent_is_that_agent(soup, tmp_path):
    out = tmp_path / "one.zip"
    soup.write_soup([COM], out)
    assert np.array_equal(load_actor(out)(STATES), load_actor(COM)(STATES))


def test_a_soup_is_the_mean_of_every_network_and_its_files_agree(soup, tmp_path):
    """Each tensor of the written policy is the two agents' mean; its npz acts as its zip."""
    out = tmp_path / "two.zip"
    policy = soup.write_soup([COM, FT], out)
    parents = [load_policy(p).state_dict() for p in (COM, FT)]
    mine = load_policy(out).state_dict()
    assert set(mine) == set(parents[0]) and any("critic" in k for k in mine)
    for key, value in mine.items():
        if value.is_floating_point():
            want = (parents[0][key].double() + parents[1][key].double()) / 2
            np.testing.assert_allclose(value.double().numpy(), want.numpy(), rtol=1e-6, atol=1e-7)
    acts = load_actor(out)(STATES)
    np.testing.assert_allclose(acts, numpy_actor(policy)(STATES), rtol=1e-12, atol=1e-12)
    for parent in (COM, FT):
        assert np.max(np.abs(acts - load_actor(parent)(STATES))) > 1e-4


def test_greedy_soup_keeps_an_ingredient_only_when_the_score_drops(soup):
    """Ingredients are numbers here; the score is the distance of their mean from 2."""
    ranked = [Path("3"), Path("9"), Path("1"), Path("2")]

    def score(paths):
        return abs(np.mean([float(str(p)) for p in paths]) - 2.0)

    kept, trace = soup.greedy_soup(ranked, score)
    # 3 (1.0); +9 -> 6 (worse, dropped); +1 -> 2 (0.0, kept); +2 -> 2 (not lower, dropped)
    assert [str(p) for p in kept] == ["3", "1"]
    assert trace == [1.0, 1.0, 0.0, 0.0]
