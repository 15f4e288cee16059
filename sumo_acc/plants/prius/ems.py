"""Rule-based energy management: charge depleting then charge sustaining (PAPER.md section 4.4).

Each 10 ms model step the EMS turns the low-level controller's wheel-force demand into actuator
commands:

* **Mode (engine start/stop).** Charge depleting (CD, SOC above ``soc_cs``): electric unless the
  speed exceeds the EV top speed or the demand exceeds ``ev_on_frac`` of the electric force
  capability (MG2 torque and power, battery discharge limit). Charge sustaining (CS, latched once
  SOC reaches ``soc_cs``): the engine also runs when wheel power plus the SOC-feedback charging
  power exceeds ``cs_power_on``. Hysteresis and minimum on/off times prevent chattering.
* **Hybrid split.** A running engine is asked for the wheel power (over the path efficiency)
  plus the charging power, on its operating line; MG1 holds the engine speed (first-order
  response, capped by MG1's top speed through the Willis relation) and reacts its torque; MG2
  supplies the remaining wheel torque within its limits and the battery's.
* **Braking.** Regeneration by MG2 up to its torque/power limits, the battery charge limit and a
  low-speed fade; friction brakes take the rest (blended).

The power limit at high speed is not placed by hand: it is what the engine (speed-limited by MG1,
torque-limited by its full-load curve), MG2 and the battery can deliver at that speed.
"""

from __future__ import annotations

from dataclasses import dataclass

from sumo_acc.plants.prius.params import PriusParams
from sumo_acc.plants.prius.powertrain import (
    OperatingLine,
    engine_torque_max,
    planetary_split,
)

EV, HYBRID = 0, 1  # mode codes reported in the plant's signals


@dataclass(frozen=True, slots=True)
class EMSConstants:
    """Flat copy of the parameters the EMS reads every step (derived once from PriusParams)."""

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

    @classmethod
    def from_params(cls, p: PriusParams) -> EMSConstants:
        """Derive the constants from the validated parameters."""
        kr, ks = planetary_split(p)
        return cls(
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
        )


def cs_charge_power(soc: float, c: EMSConstants) -> float:
    """Charge-sustaining SOC feedback: engine power added to charge the battery [W]."""
    p = c.cs_gain * (c.soc_cs - soc)
    return min(max(p, -c.cs_chg_max), c.cs_chg_max)


def bus_limits(soc: float, c: EMSConstants) -> tuple[float, float]:
    """Lowest and highest motor-bus power the battery allows now [W] (converter, aux included)."""
    p_dis = c.p_dis if soc > c.soc_min else 0.0
    p_chg = c.p_chg if soc < c.soc_max else 0.0
    hi = p_dis - c.aux
    hi = hi * c.eta_c if hi > 0.0 else hi / c.eta_c
    lo = (-p_chg - c.aux) / c.eta_c
    return lo, hi


def ems_step(
    f_dem: float,
    v: float,
    soc: float,
    cs: bool,
    on: bool,
    t_mode: float,
    w_e: float,
    t_e: float,
    t2: float,
    fb: float,
    c: EMSConstants,
    p: PriusParams,
    ool: OperatingLine,
    decay_w: float,
    decay_te: float,
    decay_m: float,
    decay_b: float,
) -> tuple[bool, float, float, float, float, float, float, float, bool]:
    """One EMS + actuator step for wheel-force demand ``f_dem`` [N] at speed ``v`` [m/s].

    ``decay_*`` are the per-step factors exp(-h / tau) of the engine speed, engine torque, MG2
    torque and friction brake responses (0 = instantaneous).

    Returns:
        (engine on, time in mode [s], engine speed [rad/s], engine torque [N m], MG2 torque
        [N m], friction brake force [N], wheel force from the powertrain [N], wheel force
        commanded [N] (net of brakes, for the controller's anti-windup), engine firing).
    """
    k_ring, g2, eta_fd = c.k_ring, c.g2, c.eta_fd
    w_r = v * k_ring
    w2 = w_r * g2
    t2_lim = c.t2_max
    if w2 * t2_lim > c.p2_max:
        t2_lim = c.p2_max / w2
    bus_lo, bus_hi = bus_limits(soc, c)

    # --- mode decision ---------------------------------------------------------------------
    f_ev = t2_lim * g2 * k_ring * eta_fd
    if v > 0.0:
        p2m_ev = bus_hi * c.eta2 if bus_hi > 0.0 else 0.0
        f_batt = p2m_ev * eta_fd / v
        if f_batt < f_ev:
            f_ev = f_batt
    p_wheel = f_dem * v if f_dem > 0.0 else 0.0
    p_cs = cs_charge_power(soc, c) if cs else 0.0
    if on:
        want_off = (
            v < c.v_ev_off and f_dem < c.off_frac * f_ev and (not cs or p_wheel + p_cs < c.cs_off)
        )
        if want_off and t_mode >= c.min_on:
            on, t_mode = False, 0.0
    else:
        want_on = v > c.v_ev or f_dem > c.on_frac * f_ev or (cs and p_wheel + p_cs > c.cs_on)
        if want_on and t_mode >= c.min_off:
            on, t_mode = True, 0.0

    # --- engine (speed held by MG1, torque reacted by MG1) ----------------------------------
    kr, ks = c.kr, c.ks
    firing = False
    if on:
        if f_dem > 0.0:
            p_e = p_wheel / c.path_eff + p_cs
            p_e = min(max(p_e, c.p_e_min), c.p_e_max)
        else:
            p_e = 0.0  # fuel cut while braking; the engine idles on its line
        w_tgt = ool.speed(p_e)
        w_cap = ks * c.w1_max + kr * w_r
        if w_cap > c.w_e_top:
            w_cap = c.w_e_top
        if w_tgt > w_cap:
            w_tgt = w_cap
        w_e = w_tgt + (w_e - w_tgt) * decay_w
        if w_e >= c.w_fire:
            firing = True
            t_cmd = p_e / w_e
            t_full = engine_torque_max(w_e, p)
            if t_cmd > t_full:
                t_cmd = t_full
            t_e = t_cmd + (t_e - t_cmd) * decay_te
        else:
            t_e = -(c.fric_c0 + c.fric_c1 * w_e)  # cranking: MG1 motors the engine
        t_react = c.t1_max / ks
        if t_e > t_react:
            t_e = t_react
        w1 = (w_e - kr * w_r) / ks
        aw1 = w1 if w1 >= 0.0 else -w1
        if ks * abs(t_e) * aw1 > c.p1_max:
            t_e = (c.p1_max / (ks * aw1)) * (1.0 if t_e > 0.0 else -1.0)
    else:
        w_e = 0.0
        t_e = 0.0
        w1 = -kr * w_r / ks
    p1m = -ks * t_e * w1
    p1e = p1m / c.eta1 if p1m > 0.0 else p1m * c.eta1
    tr_e = kr * t_e

    # --- MG2: the remaining ring torque, within its own and the battery's limits -------------
    if f_dem >= 0.0:
        t_ring_need = f_dem / (k_ring * eta_fd)
    else:
        t_ring_need = f_dem * eta_fd / k_ring
    t2_hi = t2_lim
    t2_lo = -t2_lim
    if f_dem < 0.0 and v < c.fade_hi:  # regenerative braking fades out at low speed
        fade = (v - c.fade_lo) / (c.fade_hi - c.fade_lo)
        t2_lo *= fade if fade > 0.0 else 0.0
    if w2 > 1e-6:
        e_hi = bus_hi - p1e
        e_lo = bus_lo - p1e
        m_hi = e_hi * c.eta2 if e_hi > 0.0 else e_hi / c.eta2
        m_lo = e_lo * c.eta2 if e_lo > 0.0 else e_lo / c.eta2
        if m_hi / w2 < t2_hi:
            t2_hi = m_hi / w2
        if m_lo / w2 > t2_lo:
            t2_lo = m_lo / w2
        if t2_lo > t2_hi:
            t2_lo = t2_hi
    t2_cmd = (t_ring_need - tr_e) / g2
    if t2_cmd > t2_hi:
        t2_cmd = t2_hi
    elif t2_cmd < t2_lo:
        t2_cmd = t2_lo
    t2 = t2_cmd + (t2 - t2_cmd) * decay_m
    if t2 > t2_hi:
        t2 = t2_hi
    elif t2 < t2_lo:
        t2 = t2_lo

    # --- friction brakes blended with regeneration ------------------------------------------
    t_ring_cmd = tr_e + g2 * t2_cmd
    f_ring_cmd = t_ring_cmd * k_ring * (eta_fd if t_ring_cmd >= 0.0 else 1.0 / eta_fd)
    fb_cmd = 0.0
    if f_dem < f_ring_cmd:
        fb_cmd = f_ring_cmd - f_dem
        if fb_cmd > c.fb_max:
            fb_cmd = c.fb_max
    fb = fb_cmd + (fb - fb_cmd) * decay_b
    t_ring = tr_e + g2 * t2
    f_trac = t_ring * k_ring * (eta_fd if t_ring >= 0.0 else 1.0 / eta_fd)
    return on, t_mode, w_e, t_e, t2, fb, f_trac, f_ring_cmd - fb_cmd, firing
