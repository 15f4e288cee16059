"""The Prius HFM as a :class:`~sumo_acc.plants.base.Plant` (PAPER.md section 4.4).

Each 0.1 s control step holds the command u for ten 10 ms model steps (100 Hz). In every model
step: the transport delay picks the command issued ``delay`` seconds ago; the low-level
controller (:mod:`.llc`) turns it into a wheel-force demand; the energy management (:mod:`.ems`)
sets engine, MG1, MG2 and brakes within their limits and response lags (:mod:`.powertrain`); the
vehicle (:mod:`.vehicle`) integrates speed, distance and road-load work with RK4 under the forces
held over the step; and the power flows are booked with the step's mean speed, so the energy
balance closes up to the RK4 error of the road-load work.

Simplifications (documented so a reader knows what the model is not): the engine and MG1
rotors are massless (their speed follows the EMS's target with a first-order response, so engine
power builds up with engine speed but no kinetic energy is stored in them); machine and converter
efficiencies are constant in both directions; the engine's efficiency is a Willans line; the
battery is an open-circuit voltage linear in SOC behind a constant resistance; no thermal or
cold-start effects; MG2 top speed and the car's 180 km/h governor are not modelled (irrelevant
below the study's 36 m/s).

The inner loop is plain Python floats on purpose (speed: see ``benchmarks/hfm_speed.py``).
"""

from __future__ import annotations

import math

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams, is_multiple
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius.ems import EV, HYBRID, EMSConstants, ems_step
from sumo_acc.plants.prius.llc import llc_force, llc_integrate
from sumo_acc.plants.prius.params import MODEL_DT, PriusParams
from sumo_acc.plants.prius.powertrain import OperatingLine, fuel_power
from sumo_acc.plants.prius.vehicle import aero_coefficient, rk4_motion, rolling_force

DEFAULT_DELAY = 0.2  # actuation delay of the paper's HFM (PAPER.md section 4.4) [s]

_ENERGY_KEYS = (
    "fuel",
    "battery",
    "road_load",
    "brake",
    "kinetic",
    "engine_loss",
    "motor_loss",
    "converter_loss",
    "battery_loss",
    "driveline_loss",
    "aux",
)


def check_delay(delay: float) -> float:
    """Return ``delay`` [s] if it is >= 0 and a multiple of the 10 ms model step, else raise."""
    if not (isinstance(delay, (int, float)) and math.isfinite(delay) and delay >= 0):
        raise UserInputError(f"HFM delay must be a finite number of seconds >= 0, got {delay!r}")
    if not is_multiple(float(delay), MODEL_DT):
        raise UserInputError(
            f"HFM delay ({delay} s) must be a multiple of the model step {MODEL_DT} s (100 Hz)"
        )
    return float(delay)


class PriusPlant:
    """Toyota Prius power-split plug-in hybrid with low-level control and actuation delay.

    Args:
        params: the ACC problem (its ``dt`` is the control step; a multiple of 10 ms).
        prius: powertrain and vehicle parameters (defaults: :class:`PriusParams`).
        delay: transport delay of the command [s], a multiple of 10 ms; None = 0.2 s.

    Before t = 0 the vehicle is taken to have been in steady state: the commands it received
    equal its initial acceleration, the integrator and actuators hold that acceleration.
    """

    def __init__(
        self,
        params: ACCParams | None = None,
        prius: PriusParams | None = None,
        delay: float | None = None,
    ) -> None:
        self.params = params or ACCParams()
        self.prius = prius or PriusParams()
        self.delay = check_delay(DEFAULT_DELAY if delay is None else delay)
        self.dt = self.params.dt
        if not is_multiple(self.dt, MODEL_DT):
            raise UserInputError(
                f"ACCParams.dt ({self.dt} s) must be a multiple of the HFM model step {MODEL_DT} s"
            )
        p = self.prius
        self._h = MODEL_DT
        self._n_sub = round(self.dt / MODEL_DT)
        self._d_sub = round(self.delay / MODEL_DT)
        self._c = EMSConstants.from_params(p)
        self._ool = OperatingLine(p)
        self._c_aero = aero_coefficient(p)
        self._f_roll = rolling_force(p)
        self._m_eff = p.mass_eff
        self._q = p.battery_capacity_c
        h = self._h
        self._decay_w = math.exp(-h / p.engine_speed_tau)
        self._decay_te = math.exp(-h / p.engine_torque_tau)
        self._decay_m = math.exp(-h / p.mg2_tau)
        self._decay_b = math.exp(-h / p.brake_tau)
        self.reset(EgoState(0.0, 0.0, 0.0))

    # --- protocol --------------------------------------------------------------------------
    def reset(self, ego: EgoState) -> EgoState:
        """Start from ``ego`` (speed >= 0) in steady state; returns the state actually used."""
        if not (math.isfinite(ego.v) and ego.v >= 0.0):
            raise UserInputError(f"HFM initial speed must be finite and >= 0 m/s, got {ego.v!r}")
        p = self.prius
        self._s, self._v, self._a0 = float(ego.s), float(ego.v), float(ego.a)
        self._cmds: list[float] = []
        self._n = 0
        self._soc = p.soc0
        self._cs = self._soc <= p.soc_cs
        self._on, self._t_mode = False, 1e9
        self._w_e = self._t_e = self._t2 = self._fb = 0.0
        self._firing = False
        self._starts = 0
        self._z = self._a0 / p.llc_ki
        # settle the EMS and actuators on the demand that holds a0 (instantaneous responses)
        f_ff = self._c_aero * self._v * self._v + self._f_roll
        f_dem = llc_force(self._a0, self._a0, self._z, f_ff, self._m_eff, p.llc_kp, p.llc_ki)
        for _ in range(3):
            out = ems_step(
                f_dem,
                self._v,
                self._soc,
                self._cs,
                self._on,
                self._t_mode,
                self._w_e,
                self._t_e,
                self._t2,
                self._fb,
                self._c,
                p,
                self._ool,
                0.0,
                0.0,
                0.0,
                0.0,
            )
            self._on, _, self._w_e, self._t_e, self._t2, self._fb, f_trac, _, self._firing = out
        self._t_mode = 1e9
        self._f_trac = f_trac
        self._a = self._accel(self._v, f_trac - self._fb)
        self._applied = self._a0
        self._p_fuel = self._p_batt = self._p1m = self._p2m = 0.0
        self._e = dict.fromkeys(_ENERGY_KEYS, 0.0)
        self._e_regen = 0.0
        self._soc0 = self._soc
        self._ke0 = 0.5 * self._m_eff * self._v * self._v
        return EgoState(self._s, self._v, self._a)

    def _accel(self, v: float, f_net: float) -> float:
        if v <= 0.0 and f_net <= self._f_roll:
            return 0.0
        return (f_net - self._c_aero * v * v - self._f_roll) / self._m_eff

    def step(self, u: float) -> EgoState:
        """Hold command ``u`` [m/s^2] for one control step (ten 10 ms model steps)."""
        if not math.isfinite(u):
            raise UserInputError(f"HFM command must be finite, got {u!r}")
        cmds = self._cmds
        cmds.append(float(u))
        p, c, ool = self.prius, self._c, self._ool
        h, n_sub, d_sub, a0 = self._h, self._n_sub, self._d_sub, self._a0
        kp, ki, m_eff = p.llc_kp, p.llc_ki, self._m_eff
        c_aero, f_roll, inv_q = self._c_aero, self._f_roll, 1.0 / self._q
        dw, dte, dm, db = self._decay_w, self._decay_te, self._decay_m, self._decay_b
        kr, ks, k_ring, g2 = c.kr, c.ks, c.k_ring, c.g2
        eta1, eta2, eta_c, aux = c.eta1, c.eta2, c.eta_c, c.aux
        r_b, soc_cs = p.battery_resistance, p.soc_cs
        voc0, dvoc = p.battery_voc_empty, p.battery_voc_full - p.battery_voc_empty
        s, v, a, z, soc, cs = self._s, self._v, self._a, self._z, self._soc, self._cs
        on, t_mode, w_e = self._on, self._t_mode, self._w_e
        t_e, t2, fb = self._t_e, self._t2, self._fb
        e = self._e
        e_fuel, e_batt, e_road, e_brake = e["fuel"], e["battery"], e["road_load"], e["brake"]
        l_eng, l_mg, l_conv, l_batt, l_drv = (
            e["engine_loss"],
            e["motor_loss"],
            e["converter_loss"],
            e["battery_loss"],
            e["driveline_loss"],
        )
        e_regen, starts = self._e_regen, self._starts
        n = self._n
        ua = a0
        f_trac = self._f_trac
        p_fuel = p_t = p1m = p2m = 0.0
        firing = self._firing
        for _ in range(n_sub):
            j = n - d_sub
            ua = cmds[j // n_sub] if j >= 0 else a0
            n += 1
            # low-level controller
            f_ff = c_aero * v * v + f_roll
            err = ua - a
            f_dem = f_ff + m_eff * (kp * err + ki * z)
            was_on = on
            on, t_mode, w_e, t_e, t2, fb, f_trac, f_cmd, firing = ems_step(
                f_dem, v, soc, cs, on, t_mode, w_e, t_e, t2, fb, c, p, ool, dw, dte, dm, db
            )
            if on and not was_on:
                starts += 1
            t_mode += h
            z = llc_integrate(z, err, f_dem, f_cmd, v, h)
            # vehicle motion (forces held over the step)
            f_net = f_trac - fb
            if v <= 0.0 and f_net <= f_roll:
                v1, ds, w_road, w_br = 0.0, 0.0, 0.0, 0.0
            else:
                v1, ds, w_road = rk4_motion(v, f_net, c_aero, f_roll, m_eff, h)
                if v1 < 0.0:  # comes to rest within the step: static friction takes the rest
                    ds = 0.5 * v * h
                    w_road = (c_aero * v * v / 3.0 + f_roll) * ds
                    v1 = 0.0
                    w_br = f_trac * ds + 0.5 * m_eff * v * v - w_road
                else:
                    w_br = fb * ds
            # power flows over the step, booked at the step's mean speed
            vm = ds / h
            w_r = vm * k_ring
            w1 = (w_e - kr * w_r) / ks
            p_eng = t_e * w_e
            p_fuel = fuel_power(t_e, w_e, p) if firing else 0.0
            p1m = -ks * t_e * w1
            p2m = t2 * w_r * g2
            p_ring = (kr * t_e + g2 * t2) * w_r
            p1e = p1m / eta1 if p1m > 0.0 else p1m * eta1
            p2e = p2m / eta2 if p2m > 0.0 else p2m * eta2
            bus = p1e + p2e
            p_dc = bus / eta_c if bus > 0.0 else bus * eta_c
            p_t = p_dc + aux
            voc = voc0 + dvoc * soc
            disc = voc * voc - 4.0 * r_b * p_t
            cur = (voc - math.sqrt(disc if disc > 0.0 else 0.0)) / (2.0 * r_b)
            e_fuel += p_fuel * h
            e_batt += voc * cur * h
            l_batt += r_b * cur * cur * h
            l_eng += (p_fuel - p_eng) * h
            l_mg += (p1e - p1m + p2e - p2m) * h
            l_conv += (p_dc - bus) * h
            l_drv += p_ring * h - f_trac * ds
            e_road += w_road
            e_brake += w_br
            if p2m < 0.0:
                e_regen -= p2m * h
            soc -= cur * h * inv_q
            if not cs and soc <= soc_cs:
                cs = True
            s += ds
            v = v1
            if v <= 0.0 and f_net <= f_roll:
                a = 0.0
            else:
                a = (f_net - c_aero * v * v - f_roll) / m_eff
        self._n = n
        self._s, self._v, self._a, self._z, self._soc, self._cs = s, v, a, z, soc, cs
        self._on, self._t_mode, self._w_e = on, t_mode, w_e
        self._t_e, self._t2, self._fb = t_e, t2, fb
        self._firing, self._f_trac, self._applied = firing, f_trac, ua
        self._p_fuel, self._p_batt, self._p1m, self._p2m = p_fuel, p_t, p1m, p2m
        e["fuel"], e["battery"], e["road_load"], e["brake"] = e_fuel, e_batt, e_road, e_brake
        e["engine_loss"], e["motor_loss"], e["converter_loss"] = l_eng, l_mg, l_conv
        e["battery_loss"], e["driveline_loss"] = l_batt, l_drv
        e["aux"] = aux * n * h
        self._e_regen, self._starts = e_regen, starts
        return EgoState(s, v, a)

    def signals(self) -> dict[str, float]:
        """Powertrain signals at the end of the last step, SI units (speeds rad/s, powers W)."""
        c = self._c
        w_r = self._v * c.k_ring
        return {
            "u_applied": self._applied,
            "mode": float(HYBRID if self._on else EV),
            "cs_mode": float(self._cs),
            "engine_on": float(self._firing),
            "engine_speed": self._w_e,
            "engine_torque": self._t_e,
            "mg1_speed": (self._w_e - c.kr * w_r) / c.ks,
            "mg1_torque": -c.ks * self._t_e,
            "mg1_power": self._p1m,
            "mg2_speed": w_r * c.g2,
            "mg2_torque": self._t2,
            "mg2_power": self._p2m,
            "battery_power": self._p_batt,
            "soc": self._soc,
            "fuel_power": self._p_fuel,
            "fuel_energy": self._e["fuel"],
            "battery_energy": self._e["battery"],
            "wheel_force": self._f_trac,
            "brake_force": self._fb,
        }

    def energy_balance(self) -> dict[str, float]:
        """Energy terms since reset [J] and the relative residual of the balance [-].

        Sources (fuel + battery chemical energy drawn) = road load + friction braking + change of
        kinetic energy + engine, motor, converter, battery and driveline losses + auxiliaries.
        """
        e = dict(self._e)
        e["kinetic"] = 0.5 * self._m_eff * self._v * self._v - self._ke0
        sources = e["fuel"] + e["battery"]
        sinks = sum(e[k] for k in _ENERGY_KEYS if k not in ("fuel", "battery"))
        scale = max(abs(e["fuel"]) + abs(e["battery"]), e["road_load"] + e["brake"], 1.0)
        e["residual"] = sources - sinks
        e["relative_error"] = (sources - sinks) / scale
        return e

    def summary(self) -> dict[str, float]:
        """Episode energy use since reset: fuel, battery, SOC, braking, engine starts."""
        eb = self.energy_balance()
        return {
            "fuel_energy_J": eb["fuel"],
            "fuel_mass_kg": eb["fuel"] / self.prius.fuel_lhv,
            "battery_energy_J": eb["battery"],
            "soc_initial": self._soc0,
            "soc_final": self._soc,
            "road_load_energy_J": eb["road_load"],
            "brake_energy_J": eb["brake"],
            "regen_energy_J": self._e_regen,
            "engine_starts": self._starts,
            "energy_balance_error": eb["relative_error"],
            "hfm_delay_s": self.delay,
        }
