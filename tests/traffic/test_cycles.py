"""Drive-cycle loading, validation and resampling (sumo_acc.cycles)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sumo_acc.cycles import SHIPPED_CYCLES, available_cycles, find_cycle, load_cycle
from sumo_acc.errors import UserInputError

# Figures of the EPA schedules (routes/cycles/README.md): duration [s], distance [km], top [m/s].
EPA = {"hwfet": (765, 16.51, 26.8), "ftp75": (1874, 17.77, 25.3), "us06": (600, 12.89, 35.9)}


@pytest.mark.parametrize("name", SHIPPED_CYCLES)
def test_shipped_cycles_match_the_epa_figures(name: str) -> None:
    cycle = find_cycle(name)
    duration, km, top = EPA[name]
    assert cycle.duration == duration
    assert cycle.distance / 1000 == pytest.approx(km, abs=0.01)
    assert cycle.speed.max() == pytest.approx(top, abs=0.05)
    assert name in available_cycles()


def test_resampling_is_linear_interpolation_at_the_control_step(tmp_path: Path) -> None:
    path = tmp_path / "ramp.csv"
    path.write_text("time_s,speed_mps\n0,0\n1,2\n2,2\n")
    v = load_cycle(path).resample(0.1)
    assert len(v) == 21
    np.testing.assert_allclose(v[:11], np.linspace(0, 2, 11), atol=1e-12)
    np.testing.assert_allclose(v[10:], 2.0)
    assert load_cycle(path).distance == pytest.approx(1.0 + 2.0)


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("time_s,speed_mps\n0,0\n2,1\n1,1\n", 4, "time must increase"),
        ("time_s,speed_mps\n0,0\n1,1\n1,2\n", 4, "time must increase"),
        ("time_s,speed_mps\n0,0\n1,-0.5\n", 3, "speed must be >= 0"),
        ("time_s,speed_mps\n0,0\n1,fast\n", 3, "not a number"),
        ("time_s,speed_mps\n0,0\n1,nan\n", 3, "finite"),
        ("t,v\n0,0\n1,1\n", 1, "header"),
        ("time_s,speed_mps\n1,0\n2,1\n", 2, "start at 0"),
        ("time_s,speed_mps\n0,0,1\n", 2, "2 columns"),
    ],
)
def test_bad_cycle_files_name_file_and_line(
    tmp_path: Path, text: str, line: int, words: str
) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(UserInputError, match=words) as err:
        load_cycle(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}:{line}:") and "\n" not in msg


def test_unknown_cycle_name_lists_the_available_ones() -> None:
    with pytest.raises(UserInputError, match="unknown drive cycle 'wltp'.*ftp75, hwfet, us06"):
        find_cycle("wltp", where="r.rou.xml:7")


def test_a_cycle_next_to_the_route_file_is_found_first(tmp_path: Path) -> None:
    (tmp_path / "cycles").mkdir()
    (tmp_path / "cycles" / "mine.csv").write_text("time_s,speed_mps\n0,0\n10,5\n")
    cycle = find_cycle("mine", tmp_path)
    assert cycle.duration == 10 and "mine" in available_cycles(tmp_path)
