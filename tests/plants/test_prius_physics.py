"""Prius HFM components against closed forms, and parameter validation."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.plants.prius import PriusParams
from sumo_acc.plants.prius.ems import EMSConstants, bus_limits
from sumo_acc.plants.prius.powertrain import (
    OperatingLine,
    battery_current,
    brake_efficiency,
    electrical_power,
    engine_speed_limit,
    engine_torque_max,
    planetary_split,
    sun_speed,
)
from sumo_acc.plants.prius.vehicle import aero_coefficient, rk4_motion, road_load, rolling_force

P = PriusParams()


@pytest.mark.parametrize(
    ("changes", "fragment"),
    [
        ({"mass": -1500.0}, "mass must be > 0"),
        ({"soc_min": 0.5, "soc_cs": 0.3}, "SOC limits"),
        ({"soc_max": 0.2}, "SOC limits"),
        ({"soc0": 0.95}, "soc0"),
        ({"mg2_eff": 1.2}, "mg2_eff"),
        ({"cd": math.nan}, "cd"),
        ({"z_sun": 80}, "z_ring > z_sun"),
        ({"engine_torque_pts": (100.0, 120.0)}, "same length"),
        ({"ev_off_frac": 0.99}, "ev_off_frac"),
    ],
)
def test_bad_parameters_raise_one_line(changes, fragment):
    with pytest.raises(UserInputError, match=fragment) as err:
        replace(P, **changes)
    assert "\n" not in str(err.value)


def test_published_figures_are_the_defaults():
    assert P.z_sun == 30 and P.z_ring == 78
    assert P.final_drive == pytest.approx(3.267)
    assert P.mg2_ratio == pytest.approx(2.636)
    # 73 kW at 5,200 rpm and 142 N m peak (PRIUS.md)
    assert P.engine_power_max == pytest.approx(73e3, rel=0.01)
    assert max(P.engine_torque_pts) == pytest.approx(142.0)
    # 4.4 kWh battery at 207 V nominal
    assert P.battery_capacity_ah * 207.0 / 1e3 == pytest.approx(4.4, rel=0.02)


def test_peak_brake_efficiency_in_published_band():
    eff = max(
        brake_efficiency(engine_torque_max(w, P), w, P)
        for w in (r * math.pi / 30 for r in range(1000, 5201, 100))
    )
    assert 0.38 <= eff <= 0.40


def test_willis_relation_and_power_conservation():
    kr, ks = planetary_split(P)
    assert kr + ks == pytest.approx(1.0)
    # rigid rotation: all three members at the same speed
    assert sun_speed(300.0, 300.0, P) == pytest.approx(300.0)
    # Willis: (Zs + Zr) w_c = Zs w_s + Zr w_r
    w_c, w_r = 400.0, 150.0
    w_s = sun_speed(w_c, w_r, P)
    assert (30 + 78) * w_c == pytest.approx(30 * w_s + 78 * w_r)
    # engine power = ring power + sun power (massless gears)
    t_e = 120.0
    assert t_e * w_c == pytest.approx(kr * t_e * w_r + ks * t_e * w_s)
    # MG1 top speed bounds the engine speed
    w_max = engine_speed_limit(100.0, P)
    assert sun_speed(w_max, 100.0, P) == pytest.approx(P.mg1_speed_max)


def test_battery_current_solves_terminal_power():
    voc, r = 210.0, 0.1
    for p_t in (-25e3, -1e3, 0.0, 5e3, 27e3):
        i = battery_current(p_t, voc, r)
        assert voc * i - r * i * i == pytest.approx(p_t, abs=1e-6)


def test_machine_losses_are_positive_both_ways():
    for p_mech in (-20e3, 20e3):
        assert electrical_power(p_mech, 0.9) - p_mech > 0.0


def test_bus_limits_respect_soc_window():
    c = EMSConstants.from_params(P)
    lo, hi = bus_limits(0.5, c)
    assert lo < 0.0 < hi
    assert bus_limits(P.soc_min - 0.01, c)[1] < 0.0  # nothing to discharge: only aux
    assert bus_limits(P.soc_max + 0.001, c)[0] == pytest.approx(-P.aux_power / P.converter_eff)


def test_operating_line_inverts_its_power():
    line = OperatingLine(P)
    for power in (12e3, 30e3, 55e3):
        w = line.speed(power)
        assert P.engine_ool_load * engine_torque_max(w, P) * w == pytest.approx(power, rel=1e-3)
    assert line.speed(0.0) == P.engine_speed_min


def test_rk4_aero_coastdown_matches_closed_form():
    # with the rolling force cancelled, m v' = -c v^2  =>  v(t) = v0 / (1 + c v0 t / m)
    c, m, v0 = aero_coefficient(P), P.mass_eff, 30.0
    f_roll = rolling_force(P)
    v, s, work = v0, 0.0, 0.0
    for _ in range(2000):  # 20 s
        v, ds, w = rk4_motion(v, f_roll, c, f_roll, m, 0.01)
        s += ds
        work += w
    assert v == pytest.approx(v0 / (1 + c * v0 * 20.0 / m), rel=1e-9)
    assert s == pytest.approx(m / c * math.log(1 + c * v0 * 20.0 / m), rel=1e-9)
    # work of the road load = kinetic energy lost + work of the constant force
    assert work == pytest.approx(0.5 * m * (v0**2 - v**2) + f_roll * s, rel=1e-9)


def test_road_load_at_25_mps():
    # 0.5 rho cd A v^2 + crr m g
    expected = 0.5 * 1.2 * P.cd * P.frontal_area * 625.0 + P.crr * P.mass * 9.81
    assert road_load(25.0, P) == pytest.approx(expected)
