"""The plant step: ten 10 ms model steps per control step (docs/prius.md section 7).

In every model step: the transport delay picks the command issued ``delay`` seconds ago; the
low-level controller (:mod:`.llc`) turns it into a wheel-force demand; the energy management
(:mod:`.ems`) sets engine, MG1, MG2 and brakes within their limits and response lags; the
vehicle (:mod:`.vehicle`) moves under the forces held over the step; and the power flows
(:func:`power_flows`) are booked with the step's mean speed, so the energy balance closes up to
the RK4 error of the road-load work.

The state is a :class:`State` NamedTuple inside the step and a float array (or list) between
steps: :func:`packed_step` is the entry point, the same source run as plain Python or compiled
(:mod:`.jit`).
"""

from __future__ import annotations

from collections.abc import MutableSequence, Sequence
from typing import NamedTuple

from sumo_acc.plants.prius.constants import N_FLOATS, HFMConstants, Tables
from sumo_acc.plants.prius.ems import Actuators, ems_step
from sumo_acc.plants.prius.jit import kernel_function
from sumo_acc.plants.prius.llc import llc_force, llc_integrate
from sumo_acc.plants.prius.powertrain import (
    battery_current,
    electrical_power,
    fuel_power,
    open_circuit_voltage,
    sun_speed,
)
from sumo_acc.plants.prius.vehicle import Motion, acceleration, motion_step, road_load


class Energy(NamedTuple):
    """Energy terms since reset [J] (the balance of ``docs/prius.md`` section 8)."""

    fuel: float
    battery: float  # chemical energy drawn from the battery
    road_load: float
    brake: float
    engine_loss: float
    motor_loss: float
    converter_loss: float
    battery_loss: float
    driveline_loss: float
    regen: float  # mechanical energy MG2 recovered (not a balance term)


class State(NamedTuple):
    """Everything the plant carries between model steps; SI units."""

    s: float  # position [m]
    v: float  # speed [m/s]
    a: float  # acceleration [m/s^2]
    z: float  # low-level controller integrator [m/s]
    soc: float  # state of charge [-]
    cs: bool  # charge-sustaining mode latched
    act: Actuators
    firing: bool  # engine injecting fuel
    f_trac: float  # wheel force from the powertrain [N]
    p_fuel: float  # fuel power over the last model step [W]
    p_batt: float  # battery terminal power [W]
    p1m: float  # MG1 mechanical power [W]
    p2m: float  # MG2 mechanical power [W]
    starts: float  # engine starts since reset [-]
    energy: Energy


# the packed state: the fields of State in order, Actuators and Energy flattened (flags as 0/1)
PACKED_FIELDS = (
    ("s", "v", "a", "z", "soc", "cs")
    + Actuators._fields
    + ("firing", "f_trac", "p_fuel", "p_batt", "p1m", "p2m", "starts")
    + Energy._fields
)
N_STATE = len(PACKED_FIELDS)
# then: control steps since reset, the command applied last, the last q + 2 commands (a ring)
I_STEPS, I_APPLIED, I_HISTORY = N_STATE, N_STATE + 1, N_STATE + 2


def packed_size(c: HFMConstants) -> int:
    """Length of the packed state for constants ``c`` (its delay sets the command history)."""
    return I_HISTORY + int(c.q_delay) + 2


class Flows(NamedTuple):
    """Power flows over one model step [W] (> 0: delivered to the shafts / drawn from the bus)."""

    p_eng: float  # engine shaft
    p_fuel: float  # fuel
    p1m: float  # MG1 mechanical
    p1e: float  # MG1 electrical
    p2m: float  # MG2 mechanical
    p2e: float  # MG2 electrical
    p_ring: float  # delivered to the ring gear
    bus: float  # motor bus
    p_dc: float  # battery side of the converter
    p_t: float  # battery terminal (with auxiliaries)
    voc: float  # open-circuit voltage [V]
    cur: float  # battery current [A]


@kernel_function
def power_flows(
    vm: float, w_e: float, t_e: float, t2: float, firing: bool, soc: float, c: HFMConstants
) -> Flows:
    """Power flows at mean speed ``vm`` [m/s] with the engine and MG2 torques of the step."""
    w_r = vm * c.k_ring
    w1 = sun_speed(w_e, w_r, c.kr, c.ks)
    p_fuel = fuel_power(t_e, w_e, c.fric_c0, c.fric_c1, c.eta_ind) if firing else 0.0
    p1m = -c.ks * t_e * w1
    p2m = t2 * w_r * c.g2
    p1e = electrical_power(p1m, c.eta1)
    p2e = electrical_power(p2m, c.eta2)
    bus = p1e + p2e
    p_dc = electrical_power(bus, c.eta_c)
    p_t = p_dc + c.aux
    voc = open_circuit_voltage(soc, c.voc_empty, c.voc_full)
    cur = battery_current(p_t, voc, c.r_b)
    p_ring = (c.kr * t_e + c.g2 * t2) * w_r
    return Flows(t_e * w_e, p_fuel, p1m, p1e, p2m, p2e, p_ring, bus, p_dc, p_t, voc, cur)


@kernel_function
def book_energy(e: Energy, f: Flows, m: Motion, f_trac: float, c: HFMConstants) -> Energy:
    """Add one model step's energy terms (each power over the step, each loss) to ``e``."""
    h = c.h
    regen = e.regen - f.p2m * h if f.p2m < 0.0 else e.regen
    return Energy(
        e.fuel + f.p_fuel * h,
        e.battery + f.voc * f.cur * h,
        e.road_load + m.w_road,
        e.brake + m.w_brake,
        e.engine_loss + (f.p_fuel - f.p_eng) * h,
        e.motor_loss + (f.p1e - f.p1m + f.p2e - f.p2m) * h,
        e.converter_loss + (f.p_dc - f.bus) * h,
        e.battery_loss + c.r_b * f.cur * f.cur * h,
        e.driveline_loss + (f.p_ring * h - f_trac * m.ds),
        regen,
    )


@kernel_function
def model_step(st: State, ua: float, c: HFMConstants, tab: Tables) -> State:
    """One 10 ms model step under applied (delayed) command ``ua`` [m/s^2]."""
    f_ff = road_load(st.v, c.c_aero, c.f_roll)
    f_dem = llc_force(ua, st.a, st.z, f_ff, c.m_eff, c.kp, c.ki)
    res = ems_step(f_dem, st.v, st.soc, st.cs, st.act, c, tab)
    r = res.act
    act = Actuators(r.on, r.t_mode + c.h, r.w_e, r.t_e, r.t2, r.fb)
    starts = st.starts + 1.0 if res.act.on and not st.act.on else st.starts
    z = llc_integrate(st.z, ua - st.a, f_dem, res.f_cmd, st.v, c.h)
    f_road = c.f_roll + c.f_grade  # the speed-independent road load on this road [N]
    m = motion_step(st.v, res.f_trac, act.fb, c.c_aero, f_road, c.m_eff, c.h, c.v_wind)
    f = power_flows(m.ds / c.h, act.w_e, act.t_e, act.t2, res.firing, st.soc, c)
    soc = st.soc - f.cur * c.h * c.inv_q
    cs = st.cs or soc <= c.soc_cs
    a = acceleration(m.v, res.f_trac - act.fb, c.c_aero, f_road, c.m_eff, c.v_wind)
    energy = book_energy(st.energy, f, m, res.f_trac, c)
    return State(
        st.s + m.ds, m.v, a, z, soc, cs, act, res.firing, res.f_trac,
        f.p_fuel, f.p_t, f.p1m, f.p2m, starts, energy,
    )  # fmt: skip


@kernel_function
def control_step(st: State, u_old: float, u_new: float, c: HFMConstants, tab: Tables) -> State:
    """One control step of ``c.n_sub`` model steps [m/s^2 commands].

    The transport delay puts the first ``c.r_old`` model steps under the command ``u_old``
    issued one control step before ``u_new``.
    """
    n_sub = int(c.n_sub)
    r_old = int(c.r_old)
    for i in range(n_sub):
        st = model_step(st, u_old if i < r_old else u_new, c, tab)
    return st


@kernel_function
def unpack_constants(k: Sequence[float]) -> HFMConstants:
    """:class:`HFMConstants` from the first ``N_FLOATS`` values of ``k``, in field order."""
    return HFMConstants(
        k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7],
        k[8], k[9], k[10], k[11], k[12], k[13], k[14], k[15],
        k[16], k[17], k[18], k[19], k[20], k[21], k[22], k[23],
        k[24], k[25], k[26], k[27], k[28], k[29], k[30], k[31],
        k[32], k[33], k[34], k[35], k[36], k[37], k[38], k[39],
        k[40], k[41], k[42], k[43], k[44], k[45], k[46], k[47],
        k[48], k[49], k[50], k[51], k[52], k[53], k[54], k[55],
        k[56], k[57], k[58], k[59], k[60],
    )  # fmt: skip


@kernel_function
def unpack_tables(k: Sequence[float], c: HFMConstants) -> Tables:
    """:class:`Tables` from the values of ``k`` after the constants (as ``pack_constants``)."""
    m, n, o = int(c.n_eng), int(c.n_ool), N_FLOATS
    return Tables(
        k[o : o + m], k[o + m : o + 2 * m], k[o + 2 * m : o + 2 * m + n], k[o + 2 * m + n :]
    )


@kernel_function
def load_state(x: Sequence[float]) -> State:
    """:class:`State` from its packed form (``N_STATE`` floats in ``PACKED_FIELDS`` order)."""
    act = Actuators(x[6] != 0.0, x[7], x[8], x[9], x[10], x[11])
    energy = Energy(x[19], x[20], x[21], x[22], x[23], x[24], x[25], x[26], x[27], x[28])
    return State(
        x[0], x[1], x[2], x[3], x[4], x[5] != 0.0, act, x[12] != 0.0, x[13],
        x[14], x[15], x[16], x[17], x[18], energy,
    )  # fmt: skip


@kernel_function
def store_state(st: State, x: MutableSequence[float]) -> None:
    """Write ``st`` into its packed form ``x`` (the inverse of :func:`load_state`)."""
    x[0], x[1], x[2], x[3], x[4] = st.s, st.v, st.a, st.z, st.soc
    x[5] = 1.0 if st.cs else 0.0
    x[6] = 1.0 if st.act.on else 0.0
    x[7], x[8], x[9], x[10], x[11] = st.act.t_mode, st.act.w_e, st.act.t_e, st.act.t2, st.act.fb
    x[12] = 1.0 if st.firing else 0.0
    x[13], x[14], x[15], x[16], x[17] = st.f_trac, st.p_fuel, st.p_batt, st.p1m, st.p2m
    x[18] = st.starts
    e = st.energy
    x[19], x[20], x[21], x[22], x[23] = e.fuel, e.battery, e.road_load, e.brake, e.engine_loss
    x[24], x[25], x[26] = e.motor_loss, e.converter_loss, e.battery_loss
    x[27], x[28] = e.driveline_loss, e.regen


@kernel_function
def delayed_commands(x: MutableSequence[float], u: float, c: HFMConstants) -> tuple[float, float]:
    """Record command ``u`` [m/s^2] in ``x``; the commands issued q + 1 and q control steps ago.

    q is the delay in whole control steps; the history holds q + 2 commands, filled with the
    steady-state command at reset (:func:`reset_history`).
    """
    q = int(c.q_delay)
    n_hist = q + 2
    k = int(x[I_STEPS])
    x[I_HISTORY + k % n_hist] = u
    u_new = x[I_HISTORY + (k - q) % n_hist]
    u_old = x[I_HISTORY + (k - q - 1) % n_hist]
    x[I_STEPS] = k + 1.0
    x[I_APPLIED] = u_new
    return u_old, u_new


def reset_history(x: MutableSequence[float], a0: float) -> None:
    """No control steps yet; every earlier command ``a0`` (the steady state before t = 0)."""
    x[I_STEPS] = 0.0
    for i in range(I_APPLIED, len(x)):
        x[i] = a0


@kernel_function
def packed_step(
    x: MutableSequence[float], k: Sequence[float], u: float
) -> tuple[float, float, float]:
    """One control step under command ``u`` [m/s^2] on the packed state ``x`` (in place).

    ``k`` the constants as :func:`~sumo_acc.plants.prius.constants.pack_constants` (a float
    array when compiled). Returns the position [m], speed [m/s] and acceleration [m/s^2].
    """
    c = unpack_constants(k)
    u_old, u_new = delayed_commands(x, u, c)
    st = control_step(load_state(x), u_old, u_new, c, unpack_tables(k, c))
    store_state(st, x)
    return st.s, st.v, st.a
