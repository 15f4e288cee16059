"""Longitudinal vehicle dynamics on a flat road (PAPER.md 4.4: aero drag, rolling resistance).

The vehicle is a point mass with the rotating inertia of the wheels and MG2 lumped into an
effective mass (:attr:`PriusParams.mass_eff`). Forces are held over one model step (10 ms) and the
speed is integrated with RK4, together with the road-load work so that the energy balance is an
independent check of the integration.
"""

from __future__ import annotations

from sumo_acc.plants.prius.params import PriusParams


def aero_coefficient(p: PriusParams) -> float:
    """Drag force per squared speed, 0.5 rho cd A [N s^2/m^2]."""
    return 0.5 * p.air_density * p.cd * p.frontal_area


def rolling_force(p: PriusParams) -> float:
    """Rolling resistance force crr m g (flat road) [N]."""
    return p.crr * p.mass * p.gravity


def road_load(v: float, p: PriusParams) -> float:
    """Aerodynamic drag plus rolling resistance at speed ``v`` >= 0 [N]; static roll at rest."""
    return aero_coefficient(p) * v * v + rolling_force(p)


def rk4_motion(
    v: float, f_net: float, c_aero: float, f_roll: float, m_eff: float, h: float
) -> tuple[float, float, float]:
    """Advance speed over ``h`` [s] with a constant propulsive force minus braking ``f_net`` [N].

    dv/dt = (f_net - c_aero v^2 - f_roll) / m_eff, ds/dt = v, dW/dt = (c_aero v^2 + f_roll) v.

    Returns:
        (speed at the end [m/s], distance travelled [m], road-load work [J]), all by RK4.
    """
    k = 1.0 / m_eff
    v1 = v
    a1 = (f_net - c_aero * v1 * v1 - f_roll) * k
    v2 = v + 0.5 * h * a1
    a2 = (f_net - c_aero * v2 * v2 - f_roll) * k
    v3 = v + 0.5 * h * a2
    a3 = (f_net - c_aero * v3 * v3 - f_roll) * k
    v4 = v + h * a3
    a4 = (f_net - c_aero * v4 * v4 - f_roll) * k
    h6 = h / 6.0
    w1 = (c_aero * v1 * v1 + f_roll) * v1
    w2 = (c_aero * v2 * v2 + f_roll) * v2
    w3 = (c_aero * v3 * v3 + f_roll) * v3
    w4 = (c_aero * v4 * v4 + f_roll) * v4
    return (
        v + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        h6 * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
        h6 * (w1 + 2.0 * w2 + 2.0 * w3 + w4),
    )
