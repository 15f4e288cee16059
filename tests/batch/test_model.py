"""Batch episodes and their result columns: derived from the registered configs, absent = None;
labels generated from the configs; parsing checks everything and builds nothing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.model import FIXED_COLUMNS, config_columns
from sumo_acc.controllers.linear import LinearACC, LinearACCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig

SCEN = "[[scenarios]]\nname='s'\nkind='com'\nx0=[5.0, 5.0, 0.0]\n"

MIXED = f"""
[batch]
name = "mixed"
[params]
episode_s = 1.0
{SCEN}
[[controllers]]
kind = "mpc"
horizon = 0.5
[[controllers]]
kind = "ipo"
solver = "ipopt"
[[controllers]]
kind = "linear"
k_e = [0.1, 0.2]
[[plants]]
kind = "com"
[[plants]]
kind = "hfm"
mass = 1700.0
"""


def test_every_row_has_every_field_column_and_none_where_absent(write) -> None:
    eps = load_batch(write(MIXED)).episodes()
    ctrl, plant = config_columns()
    rows = [e.config() for e in eps]
    assert len({tuple(r) for r in rows}) == 1  # one set of columns for every row
    assert set(FIXED_COLUMNS) | set(ctrl) | set(plant) <= set(rows[0])
    for ep, row in zip(eps, rows, strict=True):
        mine = set(vars(ep.controller.config)) | set(vars(ep.plant.config))
        for name in (*ctrl, *plant):
            if name in mine:
                assert row[name] == getattr(ep.controller.config, name, None) or row[
                    name
                ] == getattr(ep.plant.config, name, None)
            else:
                assert row[name] is None, (ep.controller.kind, name)
    hfm = [r for r in rows if r["plant_kind"] == "hfm"]
    assert hfm and all(r["mass"] == 1700.0 and r["delay"] == 0.2 for r in hfm)


def test_labels_are_generated_from_the_configs(write) -> None:
    spec = load_batch(write(MIXED))
    assert [c.label for c in spec.controllers] == [
        "mpc h=0.5",
        "ipo solver=ipopt",
        "linear k_e=0.1",
        "linear k_e=0.2",
    ]
    assert [p.label for p in spec.plants] == ["com", "hfm mass=1700"]


def test_a_missing_agent_fails_at_parse_in_one_line(write) -> None:
    text = f"[batch]\nname='x'\n{SCEN}[[controllers]]\nkind='drl'\nagent='none/such.zip'\n"
    with pytest.raises(UserInputError) as info:
        load_batch(write(text))
    msg = str(info.value)
    assert "[[controllers]] #1: agent file 'none/such.zip' not found" in msg and "\n" not in msg


def test_parsing_builds_no_controller_and_imports_no_solver(write) -> None:
    """An IPOPT IPO and an MPC in a batch: parsing imports neither controller nor CasADi."""
    path = write(MIXED)
    probe = (
        "import sys\nfrom sumo_acc.batch.parsing import load_batch\n"
        f"spec = load_batch({str(path)!r})\nassert len(spec.controllers) == 4\n"
        "print(' '.join(sorted(sys.modules)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=120
    )
    mods = set(out.stdout.split())
    solvers = {"casadi", "sumo_acc.controllers.ipo", "sumo_acc.controllers.mpc"}
    solvers |= {"sumo_acc.controllers._shooting", "sumo_acc.controllers._newton", "numba"}
    assert not mods & solvers, mods & solvers


def test_a_linear_gain_sweep_runs_end_to_end(write, tmp_path: Path) -> None:
    """TOML sweep of the linear ACC's gains: each row equals the same episode run directly."""
    text = """
    [batch]
    name = "gains"
    [params]
    episode_s = 1.5
    [[scenarios]]
    name = "small"
    kind = "com"
    x0 = [1.0, 0.5, 0.0]  # small enough that no gain saturates the input
    [[controllers]]
    kind = "linear"
    k_e = [0.1, 0.3]
    k_v = [0.5, 1.0]
    """
    rep = run_batch(load_batch(write(text)), tmp_path, workers=0, progress=False)
    table = rep.table
    assert len(table) == 4 and set(table["status"]) == {"ok"}
    assert set(zip(table["k_e"], table["k_v"], strict=True)) == {
        (0.1, 0.5),
        (0.1, 1.0),
        (0.3, 0.5),
        (0.3, 1.0),
    }
    assert table["horizon"].isna().all() and table["agent"].isna().all()
    params = ACCParams(episode_s=1.5)
    for row in table.itertuples():
        config = LinearACCConfig(k_e=row.k_e, k_v=row.k_v, k_a=row.k_a)
        ctrl = LinearACC(params, config)
        direct = com_episode(ctrl, [1.0, 0.5, 0.0], COMConfig(), params=params)
        assert row.cost == pytest.approx(direct.summary["cost"], rel=1e-12)
    assert table["cost"].nunique() == 4  # the gains reach the controller


def test_an_episode_id_is_kept_once_computed_and_travels_with_it(write) -> None:
    import dataclasses
    import pickle

    eps = load_batch(write(MIXED)).episodes()
    ids = [ep.id for ep in eps]
    assert len(set(ids)) == len(eps)  # each episode its own, not one cached for the class
    for ep, eid in zip(eps, ids, strict=True):
        fresh = dataclasses.replace(ep)  # the same fields, nothing computed yet
        assert "id" not in vars(fresh) and fresh.id == eid
        sent = pickle.loads(pickle.dumps(ep))  # as a worker receives it
        assert vars(sent)["id"] == eid and sent == ep
