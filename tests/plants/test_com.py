"""The COM plant: exact integration of the shared model, with and without a transport delay."""

import math

import numpy as np
import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.model import ego_step
from sumo_acc.plants import PLANTS, EgoState, Plant, make_plant, plant_config
from sumo_acc.plants.com import COMConfig, COMPlant


def test_is_a_plant(params):
    assert isinstance(COMPlant(params), Plant)


def test_undelayed_plant_is_the_model(params):
    plant = COMPlant(params)
    plant.reset(EgoState(0.0, 20.0, 0.5))
    x = np.array([0.0, 20.0, 0.5])
    for u in np.linspace(-3, 2, 30):
        ego = plant.step(u)
        x = ego_step(x, u, params)
        assert (ego.s, ego.v, ego.a) == pytest.approx(tuple(x), abs=1e-12)


@pytest.mark.parametrize("delay", [0.1, 0.2, 0.4])
def test_delay_multiple_of_dt_shifts_the_command(params, delay):
    rng = np.random.default_rng(0)
    cmds = rng.uniform(-3, 2, 60)
    m = round(delay / params.dt)
    a0 = -1.0
    delayed, plain = COMPlant(params, delay=delay), COMPlant(params)
    delayed.reset(EgoState(0.0, 10.0, a0))
    plain.reset(EgoState(0.0, 10.0, a0))
    # Before t = 0 the vehicle held a0 (steady state), so the delayed plant first sees a0.
    shifted = np.concatenate([np.full(m, a0), cmds[:-m]])
    for u, us in zip(cmds, shifted, strict=True):
        d, p = delayed.step(u), plain.step(us)
        assert (d.s, d.v, d.a) == pytest.approx((p.s, p.v, p.a), abs=1e-12)
        assert delayed.signals()["u_applied"] == us


def test_fractional_delay_matches_first_order_lag_closed_form(params):
    # Step 0 -> 2 m/s^2 at t = 0 through a 0.15 s delay: a(t) = 2 (1 - exp(-(t - 0.15)/tau)).
    # Integrate with a fine plant step (dt/20) so RK4's error is negligible.
    fine = type(params)(dt=params.dt / 20, episode_s=params.episode_s)
    plant = COMPlant(fine, delay=0.15)
    plant.reset(EgoState(0.0, 0.0, 0.0))
    for k in range(1, 200):
        a = plant.step(2.0).a
        t = k * fine.dt
        exact = 0.0 if t <= 0.15 else 2.0 * (1 - math.exp(-(t - 0.15) / params.tau))
        assert a == pytest.approx(exact, abs=1e-6)


def test_fractional_delay_at_control_rate_lies_between_neighbours(params):
    outs = {}
    for d in (0.1, 0.15, 0.2):
        plant = COMPlant(params, delay=d)
        plant.reset(EgoState(0.0, 0.0, 0.0))
        outs[d] = [plant.step(2.0).a for _ in range(10)]
    for lo, mid, hi in zip(outs[0.2], outs[0.15], outs[0.1], strict=True):
        assert lo - 1e-15 <= mid <= hi + 1e-15


@pytest.mark.parametrize("delay", [-0.1, math.nan, math.inf])
def test_bad_delay(params, delay):
    with pytest.raises(UserInputError, match="delay"):
        COMPlant(params, delay=delay)


def test_registry(params):
    assert "com" in PLANTS
    plant = make_plant(COMConfig(delay=0.2), params)
    assert plant.delay == 0.2
    with pytest.raises(UserInputError, match="unknown plant 'nope'"):
        make_plant(plant_config("nope"), params)


def _lag(t: float, s0: float, v0: float, a0: float, u: float, tau: float) -> tuple[float, float]:
    """Closed-form first-order lag with constant u: position [m] and speed [m/s] at t [s]."""
    decay = 1.0 - math.exp(-t / tau)
    v = v0 + u * t + (a0 - u) * tau * decay
    s = s0 + v0 * t + 0.5 * u * t * t + (a0 - u) * tau * (t - tau * decay)
    return s, v


@pytest.mark.parametrize("v0, a0, u", [(0.3, -1.0, -3.0), (1.0, 0.5, -2.0), (0.05, -0.2, -0.1)])
def test_braking_to_rest_stops_where_the_lag_stops_and_holds(params, v0, a0, u):
    """The ego stops at the closed-form stop point of the lag, then stays: v = 0, a = 0."""
    fine = type(params)(dt=params.dt / 20, episode_s=params.episode_s)
    lo, hi = 0.0, 10.0  # the stop time t*: v(t*) = 0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _lag(mid, 0.0, v0, a0, u, params.tau)[1] > 0 else (lo, mid)
    s_stop = _lag(lo, 0.0, v0, a0, u, params.tau)[0]
    plant = COMPlant(fine)
    plant.reset(EgoState(0.0, v0, a0))
    n = math.ceil(lo / fine.dt) + 40
    states = [plant.step(u) for _ in range(n)]
    assert all(e.v >= 0.0 for e in states)
    assert all(b.s >= a.s for a, b in zip(states, states[1:], strict=False))
    for e in states[math.ceil(lo / fine.dt) :]:
        assert (e.v, e.a) == (0.0, 0.0)
        assert e.s == pytest.approx(s_stop, abs=1e-6)


def test_release_from_rest_follows_the_lag_from_zero(params):
    """Held at rest, a positive command starts the lag from a = 0 (closed form)."""
    fine = type(params)(dt=params.dt / 20, episode_s=params.episode_s)
    plant = COMPlant(fine)
    plant.reset(EgoState(7.0, 0.0, -1.5))
    for _ in range(10):
        held = plant.step(-1.0)
        assert (held.s, held.v, held.a) == (7.0, 0.0, 0.0)
    for k in range(1, 60):
        ego = plant.step(1.5)
        s, v = _lag(k * fine.dt, 7.0, 0.0, 0.0, 1.5, params.tau)
        assert (ego.s, ego.v) == pytest.approx((s, v), abs=1e-6)


@pytest.mark.parametrize("delay", [0.0, 0.1, 0.15, 0.4])
def test_never_reverses_and_is_held_at_rest(params, delay):
    """Random low-speed stop-and-go commands: v >= 0, s never decreases, held at rest: a = 0."""
    rng = np.random.default_rng(round(delay * 100))
    for _ in range(40):
        plant = COMPlant(params, delay=delay)
        prev = plant.reset(EgoState(0.0, rng.uniform(0.0, 3.0), rng.uniform(-3.0, 2.0)))
        # runs of braking and of throttle, so the ego stops, is held and starts again
        commands = np.repeat(rng.uniform(params.u_min, params.u_max, 12), rng.integers(1, 15, 12))
        for u in commands:
            ego = plant.step(float(u))
            applied = plant.signals()["u_applied"]
            assert ego.v >= 0.0 and ego.s >= prev.s
            if prev.v == 0.0 and prev.a == 0.0 and applied <= 0.0 and delay == 0.0:
                assert (ego.s, ego.v, ego.a) == (prev.s, 0.0, 0.0)
            if ego.v == 0.0 and ego.a != 0.0:
                pytest.fail(f"at rest with a = {ego.a} m/s^2")
            prev = ego


@pytest.mark.parametrize("delay", [0.0, 0.2, 0.25])
def test_signal_log_is_every_step_s_signals_since_reset(params, delay):
    plant = COMPlant(params, delay)
    for _ in range(2):  # a second episode starts a new log
        plant.reset(EgoState(0.0, 10.0, 0.3))
        polled = []
        for k in range(12):
            plant.step(math.sin(k))
            polled.append(plant.signals()["u_applied"])
        assert plant.signal_log() == {"u_applied": polled}
