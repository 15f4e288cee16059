"""The Prius HFM as a :class:`~sumo_acc.plants.base.Plant` (``docs/prius.md``).

Each 0.1 s control step holds the command u for ten 10 ms model steps (100 Hz), computed by
:func:`~sumo_acc.plants.prius.kernel.packed_step`: the transport delay, the low-level controller,
the energy management, the powertrain and the vehicle (``docs/prius.md`` section 7). This class
keeps the packed state (with the command history) between steps and turns it into signals, the
energy balance and the episode summary.

Simplifications (``docs/prius.md`` section 11): the engine and MG1
rotors are massless (their speed follows the EMS's target with a first-order response, so engine
power builds up with engine speed but no kinetic energy is stored in them); machine and converter
efficiencies are constant in both directions; the engine's efficiency is a Willans line; the
battery is an open-circuit voltage linear in SOC behind a constant resistance; no thermal or
cold-start effects; MG2 top speed and the car's 180 km/h governor are not modelled (irrelevant
below the study's 36 m/s).

The step runs compiled by numba unless ``compiled=False`` or ``SUMO_ACC_HFM_JIT=0``
(:mod:`.jit`); both run the same source (``benchmarks/hfm_speed.py`` measures both).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sumo_acc.errors import SimulationError, UserInputError
from sumo_acc.params import ACCParams, is_multiple
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius import kernel
from sumo_acc.plants.prius.constants import (
    HFMConstants,
    constants_array,
    hfm_constants,
    hfm_tables,
    instantaneous,
    pack_constants,
)
from sumo_acc.plants.prius.ems import EV, HYBRID, Actuators, ems_step
from sumo_acc.plants.prius.jit import compiled_function, jit_enabled
from sumo_acc.plants.prius.kernel import (
    I_APPLIED,
    I_STEPS,
    Energy,
    State,
    load_state,
    packed_size,
    reset_history,
    store_state,
)
from sumo_acc.plants.prius.llc import llc_force
from sumo_acc.plants.prius.params import (
    DEFAULT_DELAY,
    MODEL_DT,
    PriusParams,
    RoadLoad,
    check_delay,
)
from sumo_acc.plants.prius.powertrain import sun_speed
from sumo_acc.plants.prius.vehicle import acceleration, drag, road_load

_I_GRADE = HFMConstants._fields.index("f_grade")  # where the step reads the grade's force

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


class PriusPlant:
    """Toyota Prius power-split plug-in hybrid with low-level control and actuation delay.

    Args:
        params: the ACC problem (its ``dt`` is the control step; a multiple of 10 ms).
        prius: powertrain and vehicle parameters (defaults: :class:`PriusParams`).
        delay: transport delay of the command [s], a multiple of 10 ms; None = 0.2 s.
        compiled: run the step compiled by numba (True), as plain Python (False), or as the
            environment variable ``SUMO_ACC_HFM_JIT`` says (None; default compiled).
        road: road grade and headwind (default: flat, still air; docs/prius.md section 3.1).
            The grade is read at the car's position at the start of each control step and
            held over it; neither is known to the low-level controller's feedforward.

    Before t = 0 the vehicle is taken to have been in steady state: the commands it received
    equal its initial acceleration, the integrator and actuators hold that acceleration.
    """

    def __init__(
        self,
        params: ACCParams | None = None,
        prius: PriusParams | None = None,
        delay: float | None = None,
        compiled: bool | None = None,
        road: RoadLoad | None = None,
    ) -> None:
        self.params = params or ACCParams()
        self.prius = prius or PriusParams()
        self.road = road or RoadLoad()
        self.delay = check_delay(DEFAULT_DELAY if delay is None else delay)
        self.dt = self.params.dt
        if not is_multiple(self.dt, MODEL_DT):
            raise UserInputError(
                f"ACCParams.dt ({self.dt} s) must be a multiple of the HFM model step {MODEL_DT} s"
            )
        n_sub = round(self.dt / MODEL_DT)
        d_sub = round(self.delay / MODEL_DT)
        self._n_sub = n_sub
        self._c = hfm_constants(self.prius, n_sub, d_sub)._replace(v_wind=float(self.road.headwind))
        self._tab = hfm_tables(self.prius)
        self.compiled = jit_enabled(compiled)
        self._k: Any
        if self.compiled:
            self._kernel = compiled_function("packed_step")
            self._k = constants_array(self._c, self._tab)
        else:
            self._kernel = kernel.packed_step
            self._k = pack_constants(self._c, self._tab)
            if not self.road.flat:  # the grade's force changes with position
                self._k = list(self._k)
        self.reset(EgoState(0.0, 0.0, 0.0))

    # --- protocol --------------------------------------------------------------------------
    def reset(self, ego: EgoState) -> EgoState:
        """Start from ``ego`` (speed >= 0) in steady state; returns the state actually used."""
        if not (math.isfinite(ego.v) and ego.v >= 0.0):
            raise UserInputError(f"HFM initial speed must be finite and >= 0 m/s, got {ego.v!r}")
        self._set_grade(float(ego.s))
        st = self._steady_state(float(ego.s), float(ego.v), float(ego.a))
        self._soc0 = st.soc
        self._ke0 = 0.5 * self._c.m_eff * st.v * st.v
        n = packed_size(self._c)
        x: Any = np.zeros(n) if self.compiled else [0.0] * n
        store_state(st, x)
        reset_history(x, float(ego.a))
        self._x = x
        return EgoState(st.s, st.v, st.a)

    def _steady_state(self, s: float, v: float, a0: float) -> State:
        """The state holding acceleration ``a0`` at speed ``v``: EMS settled, actuators held."""
        c, p = self._c, self.prius
        f_ff = road_load(v, c.c_aero, c.f_roll)
        f_road = drag(v, c.c_aero, c.v_wind) + c.f_roll + c.f_grade
        # the integrator holds what the feedforward misses on this road (0 on a flat one)
        z = (
            a0 / p.llc_ki + (f_road - f_ff) / (c.m_eff * p.llc_ki)
            if not self._flat
            else a0 / p.llc_ki
        )
        f_dem = llc_force(a0, a0, z, f_ff, c.m_eff, c.kp, c.ki)
        settle = instantaneous(c)
        soc = p.soc0
        cs = soc <= p.soc_cs
        act = Actuators(False, 1e9, 0.0, 0.0, 0.0, 0.0)
        for _ in range(3):  # instantaneous responses: a fixed point within three passes
            res = ems_step(f_dem, v, soc, cs, act, settle, self._tab)
            act = res.act
        act = act._replace(t_mode=1e9)
        a = acceleration(v, res.f_trac - act.fb, c.c_aero, c.f_roll + c.f_grade, c.m_eff, c.v_wind)
        energy = Energy(*([0.0] * len(Energy._fields)))
        return State(
            s, v, a, z, soc, cs, act, res.firing, res.f_trac, 0.0, 0.0, 0.0, 0.0, 0.0, energy
        )

    def step(self, u: float) -> EgoState:
        """Hold command ``u`` [m/s^2] for one control step (ten 10 ms model steps)."""
        if not math.isfinite(u):
            raise SimulationError(f"HFM command must be finite, got {u!r}")
        if not self.road.flat:
            self._set_grade(self._x[0])
        s, v, a = self._kernel(self._x, self._k, float(u))
        return EgoState(s, v, a)

    @property
    def _flat(self) -> bool:
        """Flat road in still air: the steady state and the step are the flat model's."""
        return self.road.flat and self.road.headwind == 0.0

    def _set_grade(self, s: float) -> None:
        """Put the grade's force at position ``s`` [m] into the step's constants."""
        if self.road.flat:
            return
        f = self.road.grade_force(s, self.prius)
        self._c = self._c._replace(f_grade=f)
        self._k[_I_GRADE] = f

    def _packed(self) -> list[float]:
        x = self._x
        return x.tolist() if isinstance(x, np.ndarray) else x

    def _state(self) -> State:
        return load_state(self._packed())

    def signals(self) -> dict[str, float]:
        """Powertrain signals at the end of the last step, SI units (speeds rad/s, powers W)."""
        c, x = self._c, self._packed()
        # the first 21 packed fields (kernel.PACKED_FIELDS), unpacked at once: called every step
        (_, v, _, _, soc, cs, on, _, w_e, t_e, t2, fb, firing, f_trac) = x[:14]
        (p_fuel, p_batt, p1m, p2m, _, e_fuel, e_batt) = x[14:21]
        w_r = v * c.k_ring
        return {
            "u_applied": x[I_APPLIED],
            "mode": float(HYBRID if on else EV),
            "cs_mode": cs,
            "engine_on": firing,
            "engine_speed": w_e,
            "engine_torque": t_e,
            "mg1_speed": sun_speed(w_e, w_r, c.kr, c.ks),
            "mg1_torque": -c.ks * t_e,
            "mg1_power": p1m,
            "mg2_speed": w_r * c.g2,
            "mg2_torque": t2,
            "mg2_power": p2m,
            "battery_power": p_batt,
            "soc": soc,
            "fuel_power": p_fuel,
            "fuel_energy": e_fuel,
            "battery_energy": e_batt,
            "wheel_force": f_trac,
            "brake_force": fb,
        }

    def energy_balance(self) -> dict[str, float]:
        """Energy terms since reset [J] and the relative residual of the balance [-].

        Sources (fuel + battery chemical energy drawn) = road load + friction braking + change of
        kinetic energy + engine, motor, converter, battery and driveline losses + auxiliaries
        (``docs/prius.md`` section 8).
        """
        x = self._packed()
        st = load_state(x)
        e = {k: getattr(st.energy, k) for k in _ENERGY_KEYS if k in Energy._fields}
        e["kinetic"] = 0.5 * self._c.m_eff * st.v * st.v - self._ke0
        e["aux"] = self._c.aux * (int(x[I_STEPS]) * self._n_sub) * self._c.h
        e = {k: e[k] for k in _ENERGY_KEYS}
        sources = e["fuel"] + e["battery"]
        sinks = sum(e[k] for k in _ENERGY_KEYS if k not in ("fuel", "battery"))
        scale = max(abs(e["fuel"]) + abs(e["battery"]), e["road_load"] + e["brake"], 1.0)
        e["residual"] = sources - sinks
        e["relative_error"] = (sources - sinks) / scale
        return e

    def summary(self) -> dict[str, float]:
        """Episode energy use since reset: fuel, battery, SOC, braking, engine starts."""
        eb = self.energy_balance()
        st = self._state()
        return {
            "fuel_energy_J": eb["fuel"],
            "fuel_mass_kg": eb["fuel"] / self.prius.fuel_lhv,
            "battery_energy_J": eb["battery"],
            "soc_initial": self._soc0,
            "soc_final": st.soc,
            "road_load_energy_J": eb["road_load"],
            "brake_energy_J": eb["brake"],
            "regen_energy_J": st.energy.regen,
            "engine_starts": int(st.starts),
            "energy_balance_error": eb["relative_error"],
            "hfm_delay_s": self.delay,
        }
