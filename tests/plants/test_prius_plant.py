"""The Prius HFM as a plant: protocol, delay, EMS behaviour, validation (docs/prius.md 9)."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from sumo_acc.cli import main
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant, plant_config
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.plants.prius import PriusParams, PriusPlant
from sumo_acc.plants.prius.params import HFMConfig
from sumo_acc.plants.prius.validation import (
    CYCLES,
    accel_at_speed,
    cruise_drift,
    cycle_energy_balance,
    drive_cycle,
    fit_lag_and_delay,
    identify_lag,
    load_cycle,
    zero_to_97,
)


def test_registered_and_satisfies_protocol():
    plant = make_plant(HFMConfig())
    assert isinstance(plant, PriusPlant)
    assert isinstance(plant, Plant)
    assert plant.delay == pytest.approx(0.2)  # None = the paper's 0.2 s
    assert make_plant(HFMConfig(delay=0.0)).delay == 0.0


@pytest.mark.parametrize("delay", [0.015, -0.1, float("nan"), 0.2001])
def test_bad_delay_is_one_line_error(delay):
    with pytest.raises(UserInputError) as err:
        make_plant(HFMConfig(delay=delay))
    assert "\n" not in str(err.value)


def test_delay_message_names_the_model_step():
    with pytest.raises(UserInputError, match="multiple of the model step 0.01"):
        PriusPlant(delay=0.015)


def test_control_step_must_be_a_multiple_of_model_step():
    with pytest.raises(UserInputError, match="dt"):
        PriusPlant(ACCParams(dt=0.025, episode_s=20.0))


@pytest.mark.parametrize("a0", [-1.0, 0.0, 1.0])
def test_steady_state_holds_initial_acceleration(a0):
    plant = PriusPlant()
    ego = plant.reset(EgoState(0.0, 15.0, a0))
    assert ego.a == pytest.approx(a0, abs=1e-6)
    for _ in range(5):
        ego = plant.step(a0)
    assert ego.a == pytest.approx(a0, abs=1e-3)


@pytest.mark.parametrize("delay", [0.0, 0.1, 0.15, 0.2, 0.3])
def test_transport_delay(delay):
    plant = PriusPlant(delay=delay)
    plant.reset(EgoState(0.0, 10.0, 0.0))
    accs = [plant.step(1.0).a for _ in range(8)]
    quiet = int(np.floor(delay / plant.dt + 1e-9))  # whole steps before the command arrives
    assert np.allclose(accs[:quiet], 0.0, atol=1e-9)
    assert accs[quiet] > 1e-3
    assert plant.signals()["u_applied"] == 1.0


def test_cruise_with_zero_command_holds_speed():
    assert abs(cruise_drift(25.0, 60.0)) < 0.05


def test_zero_to_97_kmh_in_published_band():
    assert 9.5 <= zero_to_97() <= 11.5


def test_power_limit_binds_at_25_mps_but_not_at_10():
    at25 = accel_at_speed(25.0)
    assert at25["from_rest"] < 2.0 and at25["from_cruise"] < 2.0
    assert accel_at_speed(10.0)["from_rest"] > 2.0


def test_standstill_with_negative_command_does_not_reverse():
    plant = PriusPlant(delay=0.0)
    plant.reset(EgoState(3.0, 0.0, 0.0))
    for _ in range(20):
        ego = plant.step(-2.0)
    assert ego.v == 0.0 and ego.s == 3.0 and ego.a == 0.0


def test_engine_starts_on_demand_and_stops_after():
    plant = PriusPlant(delay=0.0)
    plant.reset(EgoState(0.0, 10.0, 0.0))
    assert plant.signals()["mode"] == 0.0
    for _ in range(20):
        plant.step(2.0)
    assert plant.signals()["engine_on"] == 1.0 and plant.summary()["engine_starts"] == 1
    for _ in range(40):
        plant.step(-0.5)
    sig = plant.signals()
    assert sig["mode"] == 0.0 and sig["engine_speed"] == 0.0 and sig["fuel_power"] == 0.0


def test_regen_blended_with_friction_brakes():
    plant = PriusPlant(delay=0.0)
    plant.reset(EgoState(0.0, 20.0, 0.0))
    for _ in range(10):
        plant.step(-3.0)
    sig = plant.signals()
    assert sig["mg2_torque"] < 0.0 and sig["brake_force"] > 0.0  # both share the demand
    while plant.step(-3.0).v > 0.5:
        pass
    assert plant.signals()["mg2_torque"] == 0.0  # regeneration faded out at low speed
    s = plant.summary()
    assert s["regen_energy_J"] > 0.0 and s["brake_energy_J"] > 0.0


@pytest.mark.parametrize("cycle", CYCLES)
def test_identified_lag_in_paper_band(cycle):
    fit, _ = identify_lag(cycle)
    assert 0.08 <= fit.tau <= 0.15
    assert fit.r2 > 0.9


def test_energy_balance_closes_over_hwfet_charge_depleting():
    eb = cycle_energy_balance("hwfet")
    assert abs(eb["relative_error"]) < 0.01
    assert eb["battery"] > 0.0 and eb["road_load"] > 0.0


def test_charge_sustaining_on_us06_holds_soc_and_closes_balance():
    prius = replace(PriusParams(), soc0=0.25)  # at the CS threshold: CS from the start
    plant = PriusPlant(prius=prius)
    t, v = load_cycle("us06")
    trace = drive_cycle(plant, t, v)
    s = plant.summary()
    eb = plant.energy_balance()
    assert s["fuel_energy_J"] > 0.0 and s["engine_starts"] >= 1
    assert abs(s["soc_final"] - prius.soc_cs) < 0.05
    assert abs(eb["relative_error"]) < 0.01
    assert np.sqrt(np.mean((trace.v - trace.v_ref) ** 2)) < 1.5


def test_cli_episode_reports_energy(capsys):
    code = main(
        [
            "episode",
            "--plant",
            "hfm",
            "--v0",
            "25",
            "--x0",
            "5",
            "5",
            "0",
            "--controller",
            "mpc",
            "--json",
        ]
    )
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok"
    for key in ("fuel_energy_J", "battery_energy_J", "fuel_mass_kg", "soc_final"):
        assert key in out
    assert out["fuel_energy_J"] + out["battery_energy_J"] > 0.0


def test_cli_bad_delay_exits_2(capsys):
    code = main(["episode", "--plant", "hfm", "--controller", "mpc", "--delay", "0.015"])
    assert code == 2
    err = capsys.readouterr().err
    assert "multiple of the model step" in err and err.count("\n") == 1


def test_cli_hfm_speeds_writes_table_and_trajectories(tmp_path, capsys):
    code = main(["hfm-speeds", "--v0", "25", "--out", str(tmp_path), "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    # the batch file's controllers (experiments/sec4_4_hfm_speeds.toml), one row each
    assert sorted(r["controller"] for r in out["rows"]) == ["drl", "mpc"]
    (row,) = [r for r in out["rows"] if r["controller"] == "mpc"]
    assert row["v0"] == 25.0 and row["v_lead"] == 30.0 and row["status"] == "ok"
    # the power limit binds: the HFM cannot follow the MPC's 2 m/s^2, the cost exceeds the COM's
    assert row["u_max"] == pytest.approx(2.0, abs=1e-3) and row["a_max"] < 1.9
    assert row["cost"] > row["cost_com"]
    assert (tmp_path / "mpc_v0_25.csv").is_file()
    stored = json.loads((tmp_path / "hfm_speeds.json").read_text())
    assert stored["rows"] == out["rows"]
    assert "git_revision" in stored


def test_free_delay_fit_finds_the_plant_delay():
    _, trace = identify_lag("us06", delay=0.3)
    assert fit_lag_and_delay(trace).delay == pytest.approx(0.3)


@pytest.mark.parametrize("kind", ["com", "hfm"])
def test_plants_share_the_protocol(kind):
    plant = make_plant(plant_config(kind, delay=0.2))
    ego = plant.reset(EgoState(1.0, 20.0, 0.0))
    assert ego == EgoState(1.0, 20.0, 0.0) or ego.a == pytest.approx(0.0, abs=1e-9)
    for _ in range(30):
        ego = plant.step(1.0)
    # both follow a 1 m/s^2 command with a ~0.1 s lag after the 0.2 s delay
    assert ego.a == pytest.approx(1.0, abs=0.05)
    assert ego.v > 20.0 and ego.s > 1.0 + 20.0 * 3.0
    sig = plant.signals()
    assert sig["u_applied"] == 1.0
    assert all(isinstance(v, float) for v in sig.values())
    assert isinstance(plant.summary(), dict)
