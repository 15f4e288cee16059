"""Longitudinal vehicle dynamics: aerodynamic drag, rolling resistance, grade and headwind.

Equations in ``docs/prius.md`` section 3 (road grade and headwind: section 3.1). The vehicle
is a point mass with the rotating inertia of the wheels and MG2 lumped into an effective mass
(:attr:`PriusParams.mass_eff`).
Forces are held over one model step (10 ms) and the speed is integrated with RK4, together with
the road-load work so that the energy balance is an independent check of the integration.
"""

from __future__ import annotations

from typing import NamedTuple

from sumo_acc.plants.prius.jit import kernel_function
from sumo_acc.plants.prius.params import PriusParams


def aero_coefficient(p: PriusParams) -> float:
    """Drag force per squared speed, 0.5 rho cd A [N s^2/m^2]."""
    return 0.5 * p.air_density * p.cd * p.frontal_area


def rolling_force(p: PriusParams) -> float:
    """Rolling resistance force crr m g (flat road) [N]."""
    return p.crr * p.mass * p.gravity


@kernel_function
def road_load(v: float, c_aero: float, f_roll: float) -> float:
    """Aerodynamic drag ``c_aero`` v^2 plus rolling resistance ``f_roll`` at speed v >= 0 [N]."""
    return c_aero * v * v + f_roll


@kernel_function
def drag(v: float, c_aero: float, w: float) -> float:
    """Aerodynamic drag [N] at speed ``v`` into a headwind ``w`` [m/s]: c_aero (v + w)|v + w|.

    In still air (w = 0) it is c_aero v^2 for every v, the flat-road model's expression (an RK4
    stage may be slightly below zero while the car stops; results stay bit-identical).
    """
    vw = v + w
    d = c_aero * vw * vw
    return d if vw >= 0.0 or w == 0.0 else -d


@kernel_function
def acceleration(
    v: float, f_net: float, c_aero: float, f_roll: float, m_eff: float, w: float = 0.0
) -> float:
    """Acceleration [m/s^2] under net wheel force ``f_net`` [N] (propulsion minus brakes).

    ``f_roll`` [N] is the speed-independent road load (rolling resistance, plus the grade's
    force on a slope), ``w`` the headwind [m/s]: drag acts on the air speed v + w. At rest, a
    force the road load holds (static friction) leaves the car at rest.
    """
    if v <= 0.0 and f_net <= f_roll:
        return 0.0
    # the RK4 right-hand side, term by term (the same rounding as the integration)
    return (f_net - drag(v, c_aero, w) - f_roll) / m_eff


@kernel_function
def rk4_motion(
    v: float, f_net: float, c_aero: float, f_roll: float, m_eff: float, h: float, w: float = 0.0
) -> tuple[float, float, float]:
    """Advance speed over ``h`` [s] with a constant propulsive force minus braking ``f_net`` [N].

    dv/dt = (f_net - D(v) - f_roll) / m_eff, ds/dt = v, dW/dt = (D(v) + f_roll) v, with the drag
    D(v) = c_aero (v + w)|v + w| into headwind ``w`` [m/s] (c_aero v^2 in still air).

    Returns:
        (speed at the end [m/s], distance travelled [m], road-load work [J]), all by RK4.
    """
    k = 1.0 / m_eff
    v1 = v
    a1 = (f_net - drag(v1, c_aero, w) - f_roll) * k
    v2 = v + 0.5 * h * a1
    a2 = (f_net - drag(v2, c_aero, w) - f_roll) * k
    v3 = v + 0.5 * h * a2
    a3 = (f_net - drag(v3, c_aero, w) - f_roll) * k
    v4 = v + h * a3
    a4 = (f_net - drag(v4, c_aero, w) - f_roll) * k
    h6 = h / 6.0
    w1 = (drag(v1, c_aero, w) + f_roll) * v1
    w2 = (drag(v2, c_aero, w) + f_roll) * v2
    w3 = (drag(v3, c_aero, w) + f_roll) * v3
    w4 = (drag(v4, c_aero, w) + f_roll) * v4
    return (
        v + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        h6 * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
        h6 * (w1 + 2.0 * w2 + 2.0 * w3 + w4),
    )


class Motion(NamedTuple):
    """One model step of the vehicle's motion."""

    v: float  # speed at the end of the step [m/s]
    ds: float  # distance travelled [m]
    w_road: float  # road-load work [J]
    w_brake: float  # work of the friction brakes [J]


@kernel_function
def motion_step(
    v: float,
    f_trac: float,
    fb: float,
    c_aero: float,
    f_roll: float,
    m_eff: float,
    h: float,
    w: float = 0.0,
) -> Motion:
    """Move for ``h`` [s] under powertrain force ``f_trac`` and brake force ``fb`` [N].

    ``f_roll`` is the speed-independent road load [N] (with the grade's force on a slope) and
    ``w`` the headwind [m/s]. The car does not reverse: held at rest when the net force does not
    overcome that road load, and stopped (static friction takes over) if RK4 would end the step
    below zero; the brakes' work then closes the energy balance of that step.
    """
    f_net = f_trac - fb
    if v <= 0.0 and f_net <= f_roll:
        return Motion(0.0, 0.0, 0.0, 0.0)
    v1, ds, w_road = rk4_motion(v, f_net, c_aero, f_roll, m_eff, h, w)
    if v1 < 0.0:
        ds = 0.5 * v * h
        w_road = (drag(v, c_aero, w) / 3.0 + f_roll) * ds
        return Motion(0.0, ds, w_road, f_trac * ds + 0.5 * m_eff * v * v - w_road)
    return Motion(v1, ds, w_road, fb * ds)
