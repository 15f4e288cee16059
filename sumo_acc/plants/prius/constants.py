"""The numbers the plant step reads, derived once from :class:`PriusParams` (flat NamedTuples).

:class:`HFMConstants` holds floats only and :class:`Tables` the engine's lookup tables, so
numba's nopython mode can take them (``docs/prius.md`` section 10). The compiled
step receives both as one float array (:func:`constants_array`) and rebuilds the NamedTuples
inside (:func:`~sumo_acc.plants.prius.kernel.unpack_constants`): passing a NamedTuple of 61
fields from Python to compiled code costs more than the whole step.
The tables stay out of :class:`HFMConstants` because compiled code counts references to every
array it passes to a function: with arrays in it, each call taking the constants would pay that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from sumo_acc.plants.prius.params import MODEL_DT, PriusParams
from sumo_acc.plants.prius.powertrain import OperatingLine, planetary_split
from sumo_acc.plants.prius.vehicle import aero_coefficient, rolling_force


class HFMConstants(NamedTuple):
    """Flat copy of the parameters the plant step reads, in SI units."""

    h: float  # model step [s]
    n_sub: float  # model steps per control step [-]
    q_delay: float  # whole control steps of transport delay [-]
    r_old: float  # model steps of a control step still under the older command [-]
    n_eng: float  # breakpoints of the full-load curve [-]
    n_ool: float  # points of the operating line [-]
    c_aero: float  # drag per squared speed [N s^2/m^2]
    f_roll: float  # rolling resistance [N]
    m_eff: float  # effective mass [kg]
    inv_q: float  # 1 / battery charge capacity [1/C]
    kp: float  # low-level controller, proportional [-]
    ki: float  # low-level controller, integral [1/s]
    decay_w: float  # exp(-h / engine speed tau) [-]
    decay_te: float  # exp(-h / engine torque tau) [-]
    decay_m: float  # exp(-h / MG2 tau) [-]
    decay_b: float  # exp(-h / brake tau) [-]
    kr: float  # ring share of engine torque [-]
    ks: float  # sun share of engine torque [-]
    k_ring: float  # ring speed per vehicle speed [rad/m]
    g2: float  # MG2 reduction [-]
    eta_fd: float  # final drive efficiency [-]
    eta1: float  # MG1 efficiency [-]
    eta2: float  # MG2 efficiency [-]
    eta_c: float  # converter efficiency [-]
    t1_max: float  # [N m]
    p1_max: float  # [W]
    w1_max: float  # [rad/s]
    t2_max: float  # [N m]
    p2_max: float  # [W]
    p_dis: float  # battery discharge limit [W]
    p_chg: float  # battery charge limit [W]
    aux: float  # [W]
    soc_min: float  # [-]
    soc_max: float  # [-]
    soc_cs: float  # [-]
    v_ev: float  # [m/s]
    v_ev_off: float  # [m/s]
    on_frac: float  # [-]
    off_frac: float  # [-]
    cs_on: float  # [W]
    cs_off: float  # [W]
    cs_gain: float  # [W]
    cs_chg_max: float  # [W]
    min_on: float  # [s]
    min_off: float  # [s]
    path_eff: float  # [-]
    p_e_min: float  # [W]
    p_e_max: float  # [W]
    w_e_top: float  # [rad/s]
    w_fire: float  # [rad/s]
    fade_lo: float  # [m/s]
    fade_hi: float  # [m/s]
    fb_max: float  # [N]
    fric_c0: float  # [N m]
    fric_c1: float  # [N m s/rad]
    eta_ind: float  # Willans indicated efficiency [-]
    r_b: float  # battery resistance [Ohm]
    voc_empty: float  # [V]
    voc_full: float  # [V]
    # road load beyond the flat road in still air (docs/prius.md section 3.1); the low-level
    # controller's feedforward does not know them
    f_grade: (
        float  # the grade's force beyond flat rolling resistance, m g (sin + crr (cos - 1)) [N]
    )
    v_wind: float  # headwind [m/s]


class Tables(NamedTuple):
    """The engine's lookup tables (tuples in plain Python, arrays when compiled)."""

    eng_w: Sequence[float]  # full-load curve speeds [rad/s]
    eng_t: Sequence[float]  # full-load curve torques [N m]
    ool_p: Sequence[float]  # operating line powers [W]
    ool_w: Sequence[float]  # operating line speeds [rad/s]


N_FLOATS = len(HFMConstants._fields)
OOL_POINTS = 64  # tabulated points of the operating line


def hfm_constants(p: PriusParams, n_sub: int = 10, d_sub: int = 20) -> HFMConstants:
    """Constants for control steps of ``n_sub`` model steps and a delay of ``d_sub`` steps."""
    return HFMConstants(
        **_step_fields(p, n_sub, d_sub), **_powertrain_fields(p), f_grade=0.0, v_wind=0.0
    )


def _step_fields(p: PriusParams, n_sub: int, d_sub: int) -> dict[str, float]:
    """Timing, vehicle, controller and response-lag fields of :class:`HFMConstants`."""
    h = MODEL_DT
    return dict(
        h=h,
        n_sub=float(n_sub),
        q_delay=float(d_sub // n_sub),
        r_old=float(d_sub % n_sub),
        n_eng=float(len(p.engine_speed_pts)),
        n_ool=float(OOL_POINTS),
        c_aero=aero_coefficient(p),
        f_roll=rolling_force(p),
        m_eff=p.mass_eff,
        inv_q=1.0 / p.battery_capacity_c,
        kp=p.llc_kp,
        ki=p.llc_ki,
        decay_w=math.exp(-h / p.engine_speed_tau),
        decay_te=math.exp(-h / p.engine_torque_tau),
        decay_m=math.exp(-h / p.mg2_tau),
        decay_b=math.exp(-h / p.brake_tau),
    )


def _powertrain_fields(p: PriusParams) -> dict[str, float]:
    """Powertrain, battery and energy-management fields of :class:`HFMConstants`."""
    kr, ks = planetary_split(p)
    return dict(
        kr=kr,
        ks=ks,
        k_ring=p.k_ring,
        g2=p.mg2_ratio,
        eta_fd=p.final_drive_eff,
        eta1=p.mg1_eff,
        eta2=p.mg2_eff,
        eta_c=p.converter_eff,
        t1_max=p.mg1_torque_max,
        p1_max=p.mg1_power_max,
        w1_max=p.mg1_speed_max,
        t2_max=p.mg2_torque_max,
        p2_max=p.mg2_power_max,
        p_dis=p.battery_discharge_max,
        p_chg=p.battery_charge_max,
        aux=p.aux_power,
        soc_min=p.soc_min,
        soc_max=p.soc_max,
        soc_cs=p.soc_cs,
        v_ev=p.ev_speed_max,
        v_ev_off=p.ev_speed_max - p.ev_speed_hyst,
        on_frac=p.ev_on_frac,
        off_frac=p.ev_off_frac,
        cs_on=p.cs_power_on,
        cs_off=p.cs_power_off,
        cs_gain=p.cs_soc_gain,
        cs_chg_max=p.cs_charge_max,
        min_on=p.engine_min_on,
        min_off=p.engine_min_off,
        path_eff=p.path_eff,
        p_e_min=p.engine_power_min,
        p_e_max=p.engine_power_max,
        w_e_top=p.engine_speed_pts[-1],
        w_fire=p.engine_speed_fire,
        fade_lo=p.regen_fade_low,
        fade_hi=p.regen_fade_high,
        fb_max=p.brake_force_max,
        fric_c0=p.engine_friction_c0,
        fric_c1=p.engine_friction_c1,
        eta_ind=p.engine_eta_ind,
        r_b=p.battery_resistance,
        voc_empty=p.battery_voc_empty,
        voc_full=p.battery_voc_full,
    )


def hfm_tables(p: PriusParams) -> Tables:
    """The full-load curve and the operating line of ``p`` as tuples."""
    ool = OperatingLine(p, OOL_POINTS)
    return Tables(
        tuple(float(w) for w in p.engine_speed_pts),
        tuple(float(t) for t in p.engine_torque_pts),
        ool.powers,
        ool.speeds,
    )


def instantaneous(c: HFMConstants) -> HFMConstants:
    """``c`` with every actuator response instantaneous (to settle the plant at reset)."""
    return c._replace(decay_w=0.0, decay_te=0.0, decay_m=0.0, decay_b=0.0)


def pack_constants(c: HFMConstants, t: Tables) -> tuple[float, ...]:
    """The fields of ``c`` in field order, then the tables' (the step's ``k`` argument)."""
    return tuple(c) + t.eng_w + t.eng_t + t.ool_p + t.ool_w  # type: ignore[operator]


def constants_array(c: HFMConstants, t: Tables) -> np.ndarray:
    """:func:`pack_constants` as a float array, as the compiled step takes it."""
    return np.array(pack_constants(c, t), dtype=np.float64)
