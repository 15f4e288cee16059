"""Component flags shared by the commands: derived from the registered configs, one flag per
field, read back into the chosen kind's config; another kind's flag is a one-line error."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from sumo_acc.commands._common import add_component_flags, component_from_args
from sumo_acc.configs import field_types
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.plants import PLANTS
from sumo_acc.plants.prius.params import HFMConfig


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser()
    add_component_flags(p, CONTROLLERS, default="mpc")
    add_component_flags(p, PLANTS, default="com")
    return p


def test_every_field_of_every_kind_has_a_flag() -> None:
    flags = {a.dest for a in _parser()._actions}
    for registry in (CONTROLLERS, PLANTS):
        for kind in registry:
            assert set(field_types(registry.config_class(kind))) <= flags, kind


@pytest.mark.parametrize(
    ("argv", "controller", "plant"),
    [
        ([], MPCConfig(), PLANTS.config_class("com")()),
        (["--horizon", "2.5", "--solver", "ipopt"], MPCConfig(2.5, "ipopt"), None),
        (["--controller", "linear", "--k-e", "0.2"], LinearACCConfig(k_e=0.2), None),
        (["--plant", "hfm", "--mass", "1700", "--delay", "0.3"], None, HFMConfig(0.3, 1700.0)),
    ],
)
def test_flags_build_the_chosen_kinds_config(argv, controller, plant) -> None:
    args = _parser().parse_args(argv)
    if controller is not None:
        assert component_from_args(args, CONTROLLERS) == controller
    if plant is not None:
        assert component_from_args(args, PLANTS) == plant


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--k-e", "0.2"], "--k-e applies to --controller linear only, not mpc"),
        (
            ["--controller", "ipo", "--horizon", "3"],
            "--horizon applies to --controller mpc or",
        ),
        (["--horizon", "soon"], "--horizon must be a number, got 'soon'"),
        (["--solver", "magic"], "--solver must be one of 'newton', 'ipopt', got 'magic'"),
        (["--controller", "drl", "--agent", ""], "--agent must be a file path or none"),
    ],
)
def test_wrong_flags_are_one_line_errors(argv, message) -> None:
    args = _parser().parse_args(argv)
    with pytest.raises(UserInputError) as info:
        component_from_args(args, CONTROLLERS)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_a_base_config_gives_the_unset_flags(tmp_path: Path) -> None:
    args = _parser().parse_args(["--controller", "linear", "--k-v", "0.5"])
    base = LinearACCConfig(k_e=0.3, k_v=0.9, k_a=0.1)
    assert component_from_args(args, CONTROLLERS, base=base) == LinearACCConfig(0.3, 0.5, 0.1)
