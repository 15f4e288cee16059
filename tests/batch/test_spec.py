"""Batch files: validation (each error names the key), the cross product, stable episode ids."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.case import resolve_path
from sumo_acc.cli import main
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.errors import UserInputError
from sumo_acc.params import GRIDS
from sumo_acc.paths import project_root
from sumo_acc.plants import PLANTS


def test_cross_product_counts_and_labels(small_batch: Path) -> None:
    spec = load_batch(small_batch)
    eps = spec.episodes()
    assert len(eps) == 2 * 2 * 2  # states x horizons x delays
    assert [e.index for e in eps] == list(range(8))
    assert {e.controller.label for e in eps} == {"mpc h=0.5", "mpc h=1"}
    assert {e.plant.label for e in eps} == {"com delay=0", "com delay=0.2"}
    assert len({e.id for e in eps}) == 8
    assert spec.params.episode_s == 1.0


def test_ids_depend_on_config_not_position(write, small_text: str) -> None:
    a = load_batch(write(small_text, "a.toml")).episodes()
    swapped = small_text.replace("horizon = [0.5, 1.0]", "horizon = [1.0, 0.5]")
    b = load_batch(write(swapped, "b.toml")).episodes()
    assert {e.id for e in a} == {e.id for e in b}
    assert [e.id for e in a] != [e.id for e in b]


def test_grid_expands_to_the_papers_75_states(write) -> None:
    spec = load_batch(
        write("""
        [batch]
        name = "g"
        [[scenarios]]
        name = "normal"
        kind = "com"
        grid = "normal"
        v0 = [10.0, 20.0]
        [[controllers]]
        kind = "ipo"
        """)
    )
    eps = spec.episodes()
    assert len(eps) == 2 * 75
    assert [e.case.x0 for e in eps[:75]] == [tuple(r) for r in GRIDS["normal"].states()]
    assert {e.case.v0 for e in eps} == {10.0, 20.0}


def test_quick_reduction(write, small_text: str) -> None:
    text = small_text + "\n[quick]\nmax_states = 1\nepisode_s = 0.5\n"
    spec = load_batch(write(text)).reduced()
    assert spec.params.episode_s == 0.5
    assert len(spec.episodes()) == 1 * 2 * 2


def test_quick_speeds(write) -> None:
    spec = load_batch(
        write("""
        [batch]
        name = "speeds"
        [[scenarios]]
        name = "s"
        kind = "com"
        x0 = [5.0, 5.0, 0.0]
        v0 = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0]
        [[controllers]]
        kind = "ipo"
        [quick]
        max_speeds = 2
        """)
    ).reduced()
    assert [e.case.v0 for e in spec.episodes()] == [0.0, 25.0]


def test_seeds_multiply(write, small_text: str) -> None:
    spec = load_batch(write(small_text.replace("seeds = [0]", "seeds = [0, 1, 2]")))
    assert len(spec.episodes()) == 8 * 3


BAD = [
    ("[batch]\nname='x'\n[wrong]\na=1\n", "unknown key 'wrong'"),
    ("[batch]\nname='x'\ncolour=1\n", "[batch]: unknown key 'colour'"),
    ("[batch]\nname='x y'\n", "[batch] name"),
    ("[batch]\nname='x'\nseeds=[1,1]\n", "seeds has duplicates"),
    ("[batch]\nname='x'\nseeds=[-1]\n", "seeds must be"),
    ("[batch]\nname='x'\n[params]\nepisode_s=-1\n", "ACCParams.episode_s"),
    ("[batch]\nname='x'\n[params]\ntgap=1\n", "[params]: unknown key(s) tgap"),
    ("[batch]\nname='x'\n", "at least one [[scenarios]]"),
]

SCEN = "[[scenarios]]\nname='s'\nkind='com'\nx0=[1.0,0.0,0.0]\n"
CTRL = "[[controllers]]\nkind='mpc'\nhorizon=1.0\n"

BAD += [
    ("[batch]\nname='x'\n" + SCEN, "at least one [[controllers]]"),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\nx0=[1.0,0.0]\n" + CTRL,
        "x0 must have 3 values",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\ngrid='huge'\n" + CTRL,
        "grid 'huge' is not known",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\ngrid='normal'\nx0=[0,0,0]\n"
        + CTRL,
        "exactly one of grid",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='teleport'\n" + CTRL,
        "kind 'teleport' is not known",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\nx0=[0,0,0]\nroute='a.xml'\n"
        + CTRL,
        "unknown key 'route'",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\nx0=[0,0,0]\nv0=-1.0\n" + CTRL,
        "v0 must be >= 0",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='com'\nx0=[0,0,0]\nv0=5.0\n"
        "lead_accel=-1.0\n" + CTRL,
        "drives the lead backwards",
    ),
    (
        "[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='sumo'\nroute='nowhere.rou.xml'\n" + CTRL,
        "route file 'nowhere.rou.xml' not found",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='mpc'\nhorizn=1.0\n",
        "[[controllers]] #1: unknown key 'horizn'",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='mpc'\nhorizon=0.25\n",
        "horizon (0.25 s) must be a positive multiple of dt",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='mpc'\nhorizon='long'\n",
        "horizon must be a number, got 'long'",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='mpc'\nhorizon=[]\n",
        "horizon must not be an empty list",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='mpc'\nsolver='magic'\n",
        "[[controllers]] #1: solver must be one of 'newton', 'ipopt', got 'magic'",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + "[[controllers]]\nkind='ipo'\nn_steps=0\n",
        "n_steps must be >= 1",
    ),
    ("[batch]\nname='x'\n" + SCEN + "[[controllers]]\nhorizon=1.0\n", "kind (a name) is required"),
    ("[batch]\nname='x'\n" + SCEN + CTRL + CTRL, "same name"),
    (
        "[batch]\nname='x'\n" + SCEN + CTRL + "[[plants]]\nkind='com'\ndelay=-0.1\n",
        "[[plants]] #1: delay must be",
    ),
    (
        "[batch]\nname='x'\n" + SCEN + CTRL + "[[plants]]\nkind='com'\nlag=0.1\n",
        "[[plants]] #1: unknown key 'lag'",
    ),
    ("[batch]\nname='x'\n" + SCEN + CTRL + "[quick]\nmax_states=0\n", "max_states"),
    ("[batch]\nname='x'\n" + SCEN + CTRL + "[quick]\nmax_speeds=1.5\n", "max_speeds"),
    ("[batch]\nname='x'\n" + SCEN + CTRL + "[quick]\nepisode_s=0.33\n", "[quick] episode_s"),
    ("[batch\nname='x'\n", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_files_name_the_key(write, text: str, message: str) -> None:
    path = write(text)
    with pytest.raises(UserInputError) as info:
        load_batch(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
    assert str(path) in str(info.value) or "not valid TOML" in str(info.value)


def test_missing_file() -> None:
    with pytest.raises(UserInputError, match="cannot read batch file"):
        load_batch("/nonexistent/batch.toml")


def test_malformed_file_rejected_before_anything_runs(write, small_text, tmp_path, capsys) -> None:
    bad = small_text.replace("horizon = [0.5, 1.0]", "horizon = [0.5, 1.0]\nsolvr = 'x'")
    out = tmp_path / "results"
    code = main(["batch", str(write(bad)), "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert "unknown key 'solvr'" in err and "Traceback" not in err
    assert not out.exists()  # nothing ran, nothing was written


@pytest.mark.parametrize("section", ["controllers", "plants"])
def test_unknown_kind_fails_at_parse_naming_the_registered_ones(write, section: str) -> None:
    extra = f"[[{section}]]\nkind='not-yet'\n"
    text = "[batch]\nname='x'\n" + SCEN + CTRL + extra
    with pytest.raises(UserInputError) as info:
        load_batch(write(text))
    msg = str(info.value)
    assert f"[[{section}]] #" in msg and "'not-yet'" in msg and "\n" not in msg
    registry = CONTROLLERS if section == "controllers" else PLANTS
    assert all(kind in msg for kind in registry)


def test_paths_resolve_beside_the_file_then_project(tmp_path) -> None:
    mine = tmp_path / "routes" / "constant.rou.xml"
    mine.parent.mkdir()
    mine.write_text("<routes/>", encoding="utf-8")
    # beside the batch file first ...
    assert resolve_path("routes/constant.rou.xml", "f", "route", tmp_path) == mine.resolve()
    # ... then in the project folder
    shipped = resolve_path("routes/constant.rou.xml", "f", "route", tmp_path / "elsewhere")
    assert shipped == (project_root() / "routes" / "constant.rou.xml").resolve()
    with pytest.raises(UserInputError, match="route file 'routes/none.rou.xml' not found"):
        resolve_path("routes/none.rou.xml", "f", "route", tmp_path)


def test_bad_route_file_rejected_at_load(write, tmp_path) -> None:
    bad = tmp_path / "broken.rou.xml"
    bad.write_text("<routes><vehicle id='ego'", encoding="utf-8")
    with pytest.raises(UserInputError, match=r"\[\[scenarios\]\] #1: route broken.rou.xml"):
        load_batch(
            write(
                f"[batch]\nname='x'\n[[scenarios]]\nname='s'\nkind='sumo'\nroute='{bad}'\n" + CTRL
            )
        )


def test_controller_delay_auto_is_bound_to_each_plants_delay(
    write, small_text: str, tmp_path: Path
) -> None:
    text = small_text.replace(
        'kind = "mpc"\nhorizon = [0.5, 1.0]', 'kind = "ipo"\nmodel_delay = "auto"'
    )
    spec = load_batch(write(text))
    pairs = {(e.controller.config.model_delay, e.plant.config.delay) for e in spec.episodes()}
    assert pairs == {(None, 0.0), (0.2, 0.2)}
    rep = run_batch(spec, tmp_path / "out", workers=0, progress=False)
    ok = rep.table[rep.table["status"] == "ok"]
    assert len(ok) == 4
    bad = small_text.replace("horizon = [0.5, 1.0]", 'model_delay = "soon"')
    with pytest.raises(UserInputError, match="model_delay"):
        load_batch(write(bad, "bad.toml"))
