"""String stability per controller in the COM platoon (docs/platoons.md section 6.3).

Every controller drives N COM cars (one instance each; the DRL actor shared, batched) that
start at equilibrium behind a lead at v_0 with a stated speed dip
(:class:`~sumo_acc.platoon.disturbance.LeadDisturbance`). Per controller the study reports the
ratios of section 1 (spacing error L2, speed error L-infinity), the peak error per car,
pass/fail (no ratio above 1), how many car-steps had the input at a bound (the runs are meant
to be unsaturated: a row says when they were not), the V2V fallback steps of the CACC
controllers, and, for the linear controllers, sup |G_d| of the sampled loop
(:func:`~sumo_acc.string_stability.discrete_acc_transfer`): for identical linear followers
e_i / e_{i-1} has the transfer function G_d, so by Parseval every simulated L2 ratio of cars
3..N is at most sup |G_d| (car 2's leader sees the lead's continuous motion, section 2.2).
:func:`platoon_figures` draws the classic figures. Run it: ``benchmarks/platoon_string.py``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.controllers import CONTROLLERS, make_controller
from sumo_acc.controllers.base import Controller
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, PlatoonResult, run_platoon
from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.platoon.sumo_native import NativeRun
from sumo_acc.sensor import SensorConfig
from sumo_acc.string_stability import (
    discrete_acc_transfer,
    frequency_grid,
    peak_gain,
    spacing_error_ratios,
    speed_error_ratios,
)

# every controller that runs on the COM platoon (sumo-acc needs SUMO: the SUMO baselines)
STUDY_CONTROLLERS = ("linear", "linear-cacc", "mpc", "mpc-cacc", "drl")
_BOUND_TOL = 1e-9  # [m/s^2]: a command this close to u_min or u_max is at the bound


@dataclass(frozen=True)
class StringStudy:
    """One string-stability run per controller (docs/platoons.md section 6.3)."""

    n: int = field(default=5, metadata={"help": "controlled cars", "unit": "-"})
    v0: float = field(default=20.0, metadata={"help": "initial speed", "unit": "m/s"})
    duration: float = field(default=60.0, metadata={"help": "episode length", "unit": "s"})
    disturbance: LeadDisturbance = LeadDisturbance("dip", depth=2.0, start=5.0, length=6.0)
    sensor: SensorConfig = SensorConfig()  # V2V latency 0.1 s, no loss
    controllers: tuple[str, ...] = STUDY_CONTROLLERS

    def steps(self, params: ACCParams) -> int:
        """Control steps of one run."""
        return round(self.duration / params.dt)


def _controllers(kind: str, n: int, params: ACCParams) -> list[Controller]:
    config = CONTROLLERS.config_class(kind)()
    if kind == "drl":  # one stateless actor, called once for all cars (act_batch)
        return [make_controller(config, params)] * n
    return [make_controller(config, params) for _ in range(n)]


def run_case(study: StringStudy, kind: str, params: ACCParams, seed: int = 0) -> PlatoonResult:
    """The COM platoon of ``study`` under controller ``kind``."""
    p = replace(params, episode_s=study.duration)
    steps = study.steps(p)
    lead = study.disturbance.accelerations(study.v0, p.dt, steps)
    ctrls = _controllers(kind, study.n, p)
    plants = [COMPlant(p) for _ in range(study.n)]
    with PlatoonLoop(ComPlatoonScene(study.n, lead), ctrls, plants, p, study.sensor) as loop:
        res = run_platoon(loop, (0.0, 0.0, 0.0), study.v0, n_steps=steps, seed=seed)
    res.diagnostics["controllers"] = {"fallback_steps": _fallbacks(ctrls)}
    return res


def _fallbacks(ctrls: Sequence[Controller]) -> int:
    seen = {id(c): c for c in ctrls}
    return int(sum(c.diagnostics().get("fallback_steps", 0) for c in seen.values()))


def lead_series(res: PlatoonResult) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time [s], spacing errors [m] and speeds [m/s] with the lead as row 0 (shape (N+1, T))."""
    c = res.columns
    e = np.vstack([np.full(c["e"].shape[1], np.nan), c["e"]])
    v = np.vstack([c["v_lead"][0], c["v_ego"]])
    return c["t"][0], e, v


def linear_peak_gain(kind: str, params: ACCParams, sensor: SensorConfig) -> float:
    """sup_w |G_d(e^{jw dt})| of a linear controller's sampled loop; NaN for the others."""
    from sumo_acc.controllers.cacc_linear import LinearCACCConfig
    from sumo_acc.controllers.linear import LinearACCConfig

    w = frequency_grid(np.pi / params.dt)
    if kind == "linear":
        g = discrete_acc_transfer(w, LinearACCConfig(), params)
    elif kind == "linear-cacc":
        cfg = LinearCACCConfig()
        m = sensor.v2v_steps(params.dt)
        g = discrete_acc_transfer(w, cfg.feedback(params.t_g), params, 0, cfg.k_ff, m)
    else:
        return float("nan")
    return peak_gain(w, g)[0]


def string_row(kind: str, res: PlatoonResult, params: ACCParams, study: StringStudy) -> dict:
    """The table row of one run: ratios, worst car, pass, peaks, saturation, fallbacks, G_d."""
    t, e, v = lead_series(res)
    r_e = spacing_error_ratios(t, e)  # cars 2..N
    r_v = speed_error_ratios(v)  # cars 2..N
    u = res.columns["u"]
    at_bound = (u >= params.u_max - _BOUND_TOL) | (u <= params.u_min + _BOUND_TOL)
    ratios = np.concatenate([r_e, r_v])
    return {
        "controller": kind,
        "n": study.n,
        "r_e_max": float(r_e.max()),
        "r_v_max": float(r_v.max()),
        "worst_car": int(np.argmax(np.maximum(r_e, r_v))) + 2,
        "stable": bool(ratios.max() <= 1.0),
        "r_e": r_e.tolist(),
        "r_v": r_v.tolist(),
        "peak_e": np.nanmax(np.abs(e[1:]), axis=1).tolist(),
        "saturated_steps": int(at_bound.sum()),
        "fallback_steps": res.diagnostics["controllers"]["fallback_steps"],
        "sup_G_d": linear_peak_gain(kind, replace(params, episode_s=study.duration), study.sensor),
        "cost_per_car": float(res.summary["cost"]) / study.n,
        "status": res.summary["status"],
    }


NATIVE_ROUTES = ("acc", "cacc", "plexe_acc", "plexe_cacc", "plexe_ploeg")


def native_row(run: NativeRun) -> dict:
    """The table row of a SUMO-native platoon (:mod:`sumo_acc.platoon.sumo_native`)."""
    r_e, r_v = spacing_error_ratios(run.t, run.e), speed_error_ratios(run.v)
    return {
        "controller": run.label,
        "n": run.v.shape[0] - 1,
        "r_e_max": float(r_e.max()),
        "r_v_max": float(r_v.max()),
        "worst_car": int(np.argmax(np.maximum(r_e, r_v))) + 2,
        "stable": bool(max(r_e.max(), r_v.max()) <= 1.0),
        "r_e": r_e.tolist(),
        "r_v": r_v.tolist(),
        "peak_e": np.nanmax(np.abs(run.e[1:]), axis=1).tolist(),
        "saturated_steps": -1,  # SUMO's models bound themselves (accel, decel): not counted
        "fallback_steps": 0,
        "sup_G_d": float("nan"),
        "cost_per_car": float("nan"),
        "status": "collision" if run.collisions else "ok",
    }


def native_rows(routes: Path, seed: int = 0) -> list[dict]:
    """Rows of the shipped native platoons ``routes/platoon5_native_*.rou.xml``."""
    from sumo_acc.platoon.sumo_native import native_platoon

    return [
        native_row(native_platoon(routes / f"platoon5_native_{name}.rou.xml", seed))
        for name in NATIVE_ROUTES
    ]


def run_study(
    study: StringStudy, params: ACCParams | None = None
) -> tuple[list[dict], dict[str, PlatoonResult]]:
    """Every controller's row and result (docs/platoons.md section 6.3)."""
    p = params or ACCParams()
    rows, results = [], {}
    for kind in study.controllers:
        res = results[kind] = run_case(study, kind, p)
        rows.append(string_row(kind, res, p, study))
    return rows, results


def format_table(rows: Sequence[dict], study: StringStudy) -> str:
    """The string-stability table as Markdown, with the disturbance stated."""
    head = (
        f"N = {study.n} COM cars at equilibrium at {study.v0:g} m/s; lead "
        f"{study.disturbance.describe()}; V2V latency {study.sensor.v2v_delay:g} s, "
        f"loss {study.sensor.v2v_loss:g}\n\n"
        "| controller | max r_e (L2) | max r_v (Linf) | worst car | stable | sup abs G_d "
        "| peak e per car [m] | saturated car-steps | V2V fallbacks | cost/car |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = [
        f"| {r['controller']} | {r['r_e_max']:.3f} | {r['r_v_max']:.3f} | {r['worst_car']} | "
        f"{'yes' if r['stable'] else 'no'} | "
        f"{'-' if np.isnan(r['sup_G_d']) else format(r['sup_G_d'], '.4f')} | "
        f"{' '.join(f'{x:.3f}' for x in r['peak_e'])} | "
        f"{'-' if r['saturated_steps'] < 0 else r['saturated_steps']} | "
        f"{r['fallback_steps']} | {r['cost_per_car']:.2f} |"
        for r in rows
    ]
    return head + "\n".join(lines) + "\n"


def platoon_figures(results: dict[str, PlatoonResult], out: Path, tag: str = "") -> list[Path]:
    """Spacing error vs time per car, peak error vs car index, space-time diagram of speeds.

    One PNG per figure in ``out`` (created); returns the paths. The space-time diagram plots
    each car's position in a frame moving at the initial speed against time, coloured by its
    speed (one panel per controller).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    kinds = list(results)
    paths = []
    fig, axes = plt.subplots(len(kinds), 1, figsize=(7, 2.2 * len(kinds)), sharex=True)
    for ax, kind in zip(np.atleast_1d(axes), kinds, strict=True):
        c = results[kind].columns
        for i, row in enumerate(c["e"]):
            ax.plot(c["t"][i], row, lw=0.9, label=f"car {i + 1}")
        ax.set_ylabel(f"{kind}\ne [m]")
    np.atleast_1d(axes)[0].legend(ncol=5, fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    paths.append(_save(fig, out / f"spacing_error{tag}.png"))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for kind in kinds:
        peaks = np.abs(results[kind].columns["e"]).max(axis=1)
        ax.plot(np.arange(1, len(peaks) + 1), peaks, "o-", label=kind)
    ax.set(xlabel="car index", ylabel="peak |e| [m]")
    ax.legend(fontsize=8)
    paths.append(_save(fig, out / f"peak_error{tag}.png"))
    fig, axes = plt.subplots(1, len(kinds), figsize=(3.2 * len(kinds), 3.5), sharey=True)
    for ax, kind in zip(np.atleast_1d(axes), kinds, strict=True):
        c = results[kind].columns
        rel = c["s_ego"] - c["v_ego"][:, :1] * c["t"]  # in a frame moving at the start speed
        art = ax.scatter(c["t"].ravel(), rel.ravel(), c=c["v_ego"].ravel(), s=0.5)
        ax.set(title=kind, xlabel="t [s]")
    np.atleast_1d(axes)[0].set_ylabel("position - v_0 t [m]")
    fig.colorbar(art, ax=axes, label="speed [m/s]")
    paths.append(_save(fig, out / f"space_time{tag}.png"))
    return paths


def _save(fig: Any, path: Path) -> Path:
    fig.savefig(path, dpi=110, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
