"""Power-split powertrain components: planetary gear, engine, motor-generators, battery.

PAPER.md section 4.4; figures in :class:`~sumo_acc.plants.prius.params.PriusParams`. Torques and
speeds are quasi-static (massless gears and engine/MG1 rotors); their dynamics are the response
lags of the engine speed and torque and the MG2 torque, applied by the plant. Sign convention:
mechanical power > 0 means the component delivers power to the shafts (motoring); electrical
power > 0 means it draws from the bus.
"""

from __future__ import annotations

import bisect
import math

from sumo_acc.plants.prius.params import PriusParams


def planetary_split(p: PriusParams) -> tuple[float, float]:
    """Shares of the carrier (engine) torque on the ring and on the sun: (kr, ks), kr + ks = 1."""
    z = p.z_sun + p.z_ring
    return p.z_ring / z, p.z_sun / z


def sun_speed(w_carrier: float, w_ring: float, p: PriusParams) -> float:
    """MG1 (sun) speed from the Willis relation (Zs + Zr) w_c = Zs w_s + Zr w_r [rad/s]."""
    return ((p.z_sun + p.z_ring) * w_carrier - p.z_ring * w_ring) / p.z_sun


def engine_speed_limit(w_ring: float, p: PriusParams) -> float:
    """Highest engine speed MG1's top speed allows at ring speed ``w_ring`` [rad/s].

    From Willis, w_c = ks w_s + kr w_r with w_s <= mg1_speed_max, also capped by the engine's
    top breakpoint speed.
    """
    kr, ks = planetary_split(p)
    return min(ks * p.mg1_speed_max + kr * w_ring, p.engine_speed_pts[-1])


def engine_torque_max(w: float, p: PriusParams) -> float:
    """Full-load engine torque at speed ``w`` [rad/s], linear between breakpoints [N m]."""
    ws, ts = p.engine_speed_pts, p.engine_torque_pts
    if w <= ws[0]:
        return ts[0]
    if w >= ws[-1]:
        return ts[-1]
    i = bisect.bisect_left(ws, w)
    f = (w - ws[i - 1]) / (ws[i] - ws[i - 1])
    return ts[i - 1] + f * (ts[i] - ts[i - 1])


def engine_friction(w: float, p: PriusParams) -> float:
    """Willans friction torque c0 + c1 w of the engine at speed ``w`` [N m]."""
    return p.engine_friction_c0 + p.engine_friction_c1 * w


def fuel_power(torque: float, w: float, p: PriusParams) -> float:
    """Willans-line fuel power (T + T_f(w)) w / eta_ind of the firing engine [W] (>= 0)."""
    return max(0.0, (torque + engine_friction(w, p)) * w / p.engine_eta_ind)


def brake_efficiency(torque: float, w: float, p: PriusParams) -> float:
    """Engine brake efficiency T w / fuel power [-]."""
    pf = fuel_power(torque, w, p)
    return torque * w / pf if pf > 0 else 0.0


def electrical_power(p_mech: float, eta: float) -> float:
    """Bus power of a machine delivering ``p_mech`` [W] with efficiency ``eta`` both ways [W]."""
    return p_mech / eta if p_mech > 0.0 else p_mech * eta


def mechanical_power_limit(p_elec: float, eta: float) -> float:
    """Mechanical power corresponding to bus power ``p_elec`` (inverse of electrical_power) [W]."""
    return p_elec * eta if p_elec > 0.0 else p_elec / eta


def open_circuit_voltage(soc: float, p: PriusParams) -> float:
    """Battery open-circuit voltage, linear in state of charge [V]."""
    return p.battery_voc_empty + (p.battery_voc_full - p.battery_voc_empty) * soc


def battery_current(p_terminal: float, voc: float, r: float) -> float:
    """Current [A] (> 0 discharging) delivering ``p_terminal`` [W] through resistance ``r`` [Ohm].

    Solves p = voc I - r I^2 on the low-current branch; beyond the pack's maximum power
    voc^2 / (4 r) it returns the current of maximum power.
    """
    disc = voc * voc - 4.0 * r * p_terminal
    if disc < 0.0:
        disc = 0.0
    return (voc - math.sqrt(disc)) / (2.0 * r)


class OperatingLine:
    """The engine's operating line: for a power request, the speed of best efficiency.

    With a Willans line the best efficiency at a given power is at the lowest speed, i.e. the
    highest torque; the line runs at ``engine_ool_load`` of full-load torque (the Prius's
    operating line sits just below full load), from ``engine_speed_min`` to top speed.
    Tabulated once at construction; :meth:`speed` is a bisection plus a linear interpolation.
    """

    def __init__(self, p: PriusParams, n: int = 64) -> None:
        w0, w1 = p.engine_speed_min, p.engine_speed_pts[-1]
        self.speeds = tuple(w0 + (w1 - w0) * i / (n - 1) for i in range(n))
        self.powers = tuple(p.engine_ool_load * engine_torque_max(w, p) * w for w in self.speeds)
        if any(b <= a for a, b in zip(self.powers, self.powers[1:], strict=False)):
            raise ValueError("operating-line power must increase with speed")

    def speed(self, power: float) -> float:
        """Engine speed [rad/s] for the requested engine power [W] (clipped to the line)."""
        ps, ws = self.powers, self.speeds
        if power <= ps[0]:
            return ws[0]
        if power >= ps[-1]:
            return ws[-1]
        i = bisect.bisect_left(ps, power)
        f = (power - ps[i - 1]) / (ps[i] - ps[i - 1])
        return ws[i - 1] + f * (ws[i] - ws[i - 1])
