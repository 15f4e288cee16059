"""DRL with a safety filter: the agent's command, minimally corrected (docs/safety.md section 7).

Each step the filter solves

    min_U (u_0 - u_drl)^2   s.t.   H U + c >= 0,   u_min <= U <= u_max

with the hard constraint of ``mpc-safe`` (:class:`sumo_acc.controllers.safe_mpc.GapConstraint`:
the margins m = H U + c along the prediction, c under the chosen lead model, any delay buffer
in it) and applies u_0. Every entry of H is <= 0, so for any first input the all-brake
continuation u_1 = ... = u_min meets the margins whenever any continuation does; the feasible
first inputs are therefore the interval {u_0 : a_k u_0 <= b_k for all k} with a = -H[:, 0] >= 0
and b = c + H[:, 1:] u_min, and the solution is the projection of u_drl onto it,
u_0 = max(u_min, min(u_drl, u_bar)), u_bar = min over a_k > 0 of b_k / a_k: exact, no iterative
solver. With the constraint inactive (u_drl <= u_bar) the DRL command is returned unchanged.
When no admissible plan meets the margins (the rows no input reaches, a_k = 0, are violated, or
u_bar < u_min) the filter brakes at u_min, which maximises every margin, and counts the step.

The config is light (no CasADi); :func:`build` imports the constraint's module.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from sumo_acc.controllers.mpc_config import (
    MODEL_DELAY_META,
    MODEL_TAU_META,
    Delay,
    check_delay,
    check_horizon,
    check_tau,
    resolved_delay,
)
from sumo_acc.controllers.safe_config import LeadModel
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.safety import SafetyParams

if TYPE_CHECKING:
    from sumo_acc.controllers.drl import DRLController
    from sumo_acc.controllers.safe_mpc import GapConstraint

# A row with -H[k, 0] below this [m per m/s^2] is one the first input does not reach (a delay).
REACH_TOL = 1e-12


@dataclass(frozen=True)
class DRLSafeConfig:
    """A trained agent behind mpc-safe's hard constraint (docs/safety.md section 7)."""

    agent: Path | None = field(
        default=None, metadata={"help": "trained agent (zip); none = the shipped one"}
    )
    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon of the constraint", "unit": "s"}
    )
    lead_model: LeadModel = field(
        default="braking",
        metadata={"help": "lead the constraint holds against: constant, braking or measured"},
    )
    b_lead: float = field(
        default=6.0, metadata={"help": "the braking lead model's deceleration", "unit": "m/s^2"}
    )
    d_min: float = field(default=2.0, metadata={"help": "safety gap at standstill", "unit": "m"})
    t_min: float = field(default=0.5, metadata={"help": "safety gap's time part", "unit": "s"})
    model_delay: Delay = field(default=None, metadata=MODEL_DELAY_META)
    model_tau: float | None = field(default=None, metadata=MODEL_TAU_META)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise UserInputError(
                f"horizon must be a positive number of seconds, got {self.horizon!r}"
            )
        if not (math.isfinite(self.b_lead) and self.b_lead > 0):
            raise UserInputError(f"b_lead must be a positive number of m/s^2, got {self.b_lead!r}")
        SafetyParams(d_min=self.d_min, t_min=self.t_min)
        if self.model_delay != "auto":
            check_delay(self.model_delay, "model_delay")
        check_tau(self.model_tau)

    def check(self, params: ACCParams) -> None:
        """The agent file exists; the horizon is a multiple of ``dt`` and at most the episode."""
        if self.agent is not None and not Path(self.agent).is_file():
            raise UserInputError(f"agent file {self.agent} not found")
        check_horizon(self.horizon, params)


class Projection(NamedTuple):
    """One filter step: the command applied and how it came about."""

    u: float  # applied first input [m/s^2]
    bound: float  # u_bar, the largest first input the constraint admits [m/s^2] (inf: none)
    feasible: bool  # some admissible plan meets every margin


class FirstInputBound:
    """The feasible first inputs of m = H U + c >= 0 as the interval (-inf, u_bar] (module doc)."""

    def __init__(self, gap: GapConstraint, u_min: float, u_max: float) -> None:
        self.a = -gap.H[:, 0]  # >= 0 on the COM (gap.monotone)
        self.rest = gap.H[:, 1:] @ gap.lb[1:]  # the all-brake continuation's part [m]
        self.reach = self.a > REACH_TOL
        self.u_min, self.u_max = u_min, u_max

    def project(self, u_drl: float, c: np.ndarray, tol: float) -> Projection:
        """The projection of ``u_drl`` onto the feasible first inputs (module docstring)."""
        b = c + self.rest
        bound = float(np.min(b[self.reach] / self.a[self.reach])) if self.reach.any() else math.inf
        unreached_ok = bool((b[~self.reach] >= -tol).all())
        if not (unreached_ok and bound >= self.u_min):
            return Projection(self.u_min, bound, False)
        return Projection(max(self.u_min, min(u_drl, self.u_max, bound)), bound, True)


class FilterCounters:
    """Per-episode intervention figures (docs/safety.md section 7)."""

    def __init__(self) -> None:
        self.steps = 0
        self.interventions = 0  # steps where the applied command differs from the agent's
        self.infeasible_steps = 0  # no admissible plan met the margins: braked at u_min
        self.correction_sum = 0.0  # sum of |u - u_drl| [m/s^2]
        self.correction_max = 0.0  # largest |u - u_drl| [m/s^2]
        self.filter_s = 0.0  # wall time of the filter (prediction and projection) [s]

    def add(self, u_drl: float, p: Projection, wall: float) -> None:
        """Count one step."""
        self.steps += 1
        self.filter_s += wall
        delta = abs(p.u - u_drl)
        if p.u != u_drl:
            self.interventions += 1
            self.correction_sum += delta
            self.correction_max = max(self.correction_max, delta)
        if not p.feasible:
            self.infeasible_steps += 1

    def as_dict(self) -> dict[str, Any]:
        n = max(self.steps, 1)
        return {
            "filter_interventions": self.interventions,
            "filter_intervention_rate": self.interventions / n,
            "filter_correction_mean": self.correction_sum / max(self.interventions, 1),
            "filter_correction_max": self.correction_max,
            "infeasible_steps": self.infeasible_steps,
            "filter_s_per_step": self.filter_s / n,
        }


class DRLSafe:
    """The DRL controller's command through the safety filter; ``act`` returns u [m/s^2]."""

    name = "drl-safe"

    def __init__(self, drl: DRLController, params: ACCParams, config: DRLSafeConfig) -> None:
        from sumo_acc.controllers._condensed import buffer_length
        from sumo_acc.controllers.safe_mpc import MARGIN_TOL, GapConstraint

        self.drl, self.params, self.config = drl, params, config
        self.delay = resolved_delay(config.model_delay) or 0.0
        tau = config.model_tau
        self.model = params if tau is None else dataclasses.replace(params, tau=tau)
        self.n = int(round(config.horizon / params.dt))
        sp = SafetyParams(d_min=config.d_min, t_min=config.t_min)
        self.gap = GapConstraint(self.n, self.model, self.delay, sp)
        self.bound = FirstInputBound(self.gap, params.u_min, params.u_max)
        self._buffer = buffer_length(self.delay, params.dt)
        self._tol = MARGIN_TOL
        self.reset()

    @property
    def observation_commands(self) -> int:
        """How many commands the agent observes (docs/rl.md, "The robust agent"): those sent."""
        return int(self.drl.observation_commands)

    def reset(self) -> None:
        """Forget the commands in flight and the counters."""
        self.drl.reset()
        self.counters = FilterCounters()
        self._sent: list[float] = []
        self._a0 = 0.0

    def margin_offset(self, obs: Observation) -> np.ndarray:
        """The offset c of the margins m = H U + c [m] (mpc-safe's prediction, docs/safety.md 4)."""
        from sumo_acc.controllers._condensed import buffered_state
        from sumo_acc.safety import lead_model_accel, lead_offsets

        if not (math.isfinite(obs.v_ego) and math.isfinite(obs.v_lead)):
            raise ValueError("drl-safe needs the observation's v_ego and v_lead")
        xi0 = np.asarray(obs.state, dtype=float)
        if self._buffer:
            if not self._sent:
                self._a0 = float(xi0[2])
            sent = np.array(self._sent[-self._buffer :])
            xi0 = buffered_state(xi0, sent, self._a0, self._buffer)
        c = self.config
        dt = self.params.dt
        accel = lead_model_accel(c.lead_model, obs.v_lead, obs.a_lead, c.b_lead, dt, self.n)
        ds, _ = lead_offsets(obs.v_lead, accel, dt)
        return self.gap.offset(xi0, obs.v_ego, ds)

    def act(self, obs: Observation) -> float:
        """The agent's command projected onto the first inputs that keep the constraint."""
        u_drl = self.drl.act(obs)
        if not math.isfinite(u_drl):  # the loop reports it; nothing to filter
            return u_drl
        t0 = time.perf_counter()
        proj = self.bound.project(u_drl, self.margin_offset(obs), self._tol)
        self.counters.add(u_drl, proj, time.perf_counter() - t0)
        if self._buffer:
            self._sent.append(proj.u)
        return proj.u

    def diagnostics(self) -> dict[str, Any]:
        """The agent's, the lead model and the filter's counters."""
        out = self.drl.diagnostics()
        out.update(lead_model=self.config.lead_model, b_lead=self.config.b_lead)
        out.update(self.counters.as_dict())
        return out


def build(params: ACCParams, config: DRLSafeConfig) -> DRLSafe:
    """The filtered DRL controller of ``config`` (loads the agent, builds the constraint)."""
    from sumo_acc.controllers.drl import DRLController

    return DRLSafe(DRLController(config.agent, params), params, config)


__all__ = ["DRLSafe", "DRLSafeConfig", "FirstInputBound", "Projection", "build"]
