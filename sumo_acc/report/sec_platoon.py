"""Beyond the paper: platoons, string stability per controller (docs/platoons.md section 6.3).

The batches are ``experiments/platoon_string.toml`` (COM, N = 5 and 10) and
``experiments/platoon_sumo.toml`` (the same dip in SUMO, SUMO's own ACC among the controllers).
Plain functions DataFrame -> rows; episodes and vehicles are selected by columns
(``controller_kind``, ``horizon``, ``platoon_vehicles``, ``route``, ``vehicle_index``), never by
labels. For the linear controllers sup |G_d(e^{jw dt})| of the sampled loop is computed from the
row's gains (:func:`sumo_acc.string_stability.discrete_acc_transfer`); for identical linear
followers every L2 spacing-error ratio of cars 3..N is at most that peak (docs/platoons.md
section 6.3), which the table checks.
"""

from __future__ import annotations

import json
import tomllib
from typing import Any

import numpy as np
import pandas as pd

from sumo_acc.batch.store import EPISODES, MANIFEST, TRAJECTORIES, load_episodes, load_vehicles
from sumo_acc.configs import from_mapping
from sumo_acc.params import ACCParams
from sumo_acc.report import figures
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import Method, with_methods

BATCHES = ("platoon_string", "platoon_sumo")  # experiments/<name>.toml
KEY = "platoon"  # reproduce --only key and report heading
TITLE = "Beyond the paper: platoons"
_TOL = 1e-9  # the sup|G_d| bound holds to rounding


def load(ctx: Context, batch: str) -> tuple[pd.DataFrame, pd.DataFrame, ACCParams]:
    """A batch's episodes that ran, its vehicle rows and its ``[params]`` (empty: not run)."""
    folder = ctx.res.root / batch
    if not (folder / EPISODES).is_file():
        return with_methods(pd.DataFrame()), pd.DataFrame(), ACCParams()
    eps = with_methods(load_episodes(folder))
    eps = eps[eps["status"] != "failed"] if len(eps) else eps
    cars = load_vehicles(folder)
    cars = cars[cars["episode_id"].isin(eps["episode_id"])] if len(cars) else cars
    text = json.loads((folder / MANIFEST).read_text()).get("source_text", "")
    raw = tomllib.loads(text).get("params", {}) if text else {}
    return eps, cars, from_mapping(ACCParams, raw, f"{batch}: [params]")


def linear_peak(row: Any, params: ACCParams) -> float | None:
    """sup_w |G_d| of a linear controller's sampled loop from the row's gains; None otherwise."""
    from sumo_acc.controllers.cacc_linear import LinearCACCConfig
    from sumo_acc.controllers.linear import LinearACCConfig
    from sumo_acc.sensor import SensorConfig
    from sumo_acc.string_stability import discrete_acc_transfer, frequency_grid, peak_gain

    w = frequency_grid(np.pi / params.dt)
    if row.controller_kind == "linear":
        cfg = LinearACCConfig(k_e=row.k_e, k_v=row.k_v, k_a=row.k_a)
        return peak_gain(w, discrete_acc_transfer(w, cfg, params))[0]
    if row.controller_kind == "linear-cacc":
        cacc = LinearCACCConfig(k_p=row.k_p, k_d=row.k_d, k_ff=row.k_ff, max_age=row.max_age)
        m = SensorConfig(v2v_delay=row.sensor_v2v_delay).v2v_steps(params.dt)
        g = discrete_acc_transfer(w, cacc.feedback(params.t_g), params, 0, cacc.k_ff, m)
        return peak_gain(w, g)[0]
    return None


def _ratios(cell: Any) -> list[float]:
    """A stored ratio list ("0.9,0.8"); empty for a one-car platoon."""
    return [float(x) for x in cell.split(",")] if isinstance(cell, str) and cell else []


def simulator(row: Any) -> str:
    """``SUMO`` for a route-file platoon, else ``COM``."""
    return "SUMO" if isinstance(row.route, str) and row.route else "COM"


def string_table(eps: pd.DataFrame, cars: pd.DataFrame, params: ACCParams) -> list[dict]:
    """One row per episode: cost per car, ratios, worst car, pass/fail, collisions, G_d."""
    rows = []
    for r in eps.sort_values(["platoon_vehicles", "index"]).itertuples():
        mine = cars[cars["episode_id"] == r.episode_id].sort_values("vehicle_index")
        r_e = _ratios(r.r_e)
        peak = linear_peak(r, params)
        rows.append(
            {
                "simulator": simulator(r),
                "N": int(r.platoon_vehicles),
                "controller": r.method.label,
                "cost per car": float(mine["cost"].mean()),
                "max r_e (L2)": r.r_e_max,
                "max r_v (Linf)": r.r_v_max,
                "worst car": r.string_worst_car,
                "string stable": "yes" if r.string_stable else "no",
                "sup abs G_d": peak,
                "r_e(3..N) <= sup abs G_d": None
                if peak is None
                else ("yes" if max(r_e[1:], default=0.0) <= peak + _TOL else "no"),
                "collisions": int(r.collisions),
                "saturated car-steps": int(r.saturated_steps),
                "peak e per car [m]": " ".join(f"{x:.3f}" for x in mine["e_max_abs"]),
            }
        )
    return rows


def _with_peaks(cars: pd.DataFrame) -> pd.DataFrame:
    """``cars`` with ``e_max_abs`` = max_t |e| [m] from the stored e_min / e_max."""
    if cars.empty:
        return cars.assign(e_max_abs=pd.Series(dtype=float))
    return cars.assign(e_max_abs=np.maximum(cars["e_max"].abs(), cars["e_min"].abs()))


def _trajectories(ctx: Context, batch: str, eps: pd.DataFrame) -> dict[Method, pd.DataFrame]:
    out: dict[Method, pd.DataFrame] = {}
    for r in eps.itertuples():
        path = ctx.res.root / batch / TRAJECTORIES / f"{r.episode_id}.parquet"
        if r.method not in out and path.is_file():
            out[r.method] = pd.read_parquet(path)
    return out


def _figures(ctx: Context, trajs: dict[Method, pd.DataFrame], tag: str) -> list[tuple[str, str]]:
    """Spacing error vs time per car, peak error vs car index, space-time diagram of speeds."""
    import matplotlib.pyplot as plt

    kinds = list(trajs)
    fig, axes = plt.subplots(len(kinds), 1, figsize=(8, 2.0 * len(kinds)), sharex=True)
    for ax, m in zip(np.atleast_1d(axes), kinds, strict=True):
        for i, car in trajs[m].groupby("vehicle_index"):
            ax.plot(car["t"], car["e"], lw=0.9, label=f"car {int(i) + 1}")
        ax.set_ylabel(f"{m.label}\ne [m]")
    np.atleast_1d(axes)[0].legend(ncol=5, fontsize=7)
    np.atleast_1d(axes)[0].set_title(ctx.title(f"Spacing error of every car ({tag})"))
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    out = [("spacing error vs time", figures.save(fig, ctx.out, f"platoon_{tag}_spacing"))]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for m in kinds:
        peaks = trajs[m].groupby("vehicle_index")["e"].apply(lambda e: e.abs().max())
        ax.plot(peaks.index + 1, peaks.to_numpy(), "o-", label=m.label)
    ax.set(xlabel="car index", ylabel="peak |e| [m]", title=ctx.title(f"Peak error ({tag})"))
    ax.legend(fontsize=8)
    out.append(("peak error vs car index", figures.save(fig, ctx.out, f"platoon_{tag}_peak")))
    out.append(("space-time diagram", _space_time(ctx, trajs, tag)))
    return out


def _space_time(ctx: Context, trajs: dict[Method, pd.DataFrame], tag: str) -> str:
    """Each car's position in a frame moving at its start speed, coloured by speed."""
    import matplotlib.pyplot as plt

    kinds = list(trajs)
    fig, axes = plt.subplots(1, len(kinds), figsize=(3.0 * len(kinds), 3.5), sharey=True)
    art = None
    for ax, m in zip(np.atleast_1d(axes), kinds, strict=True):
        t = trajs[m]
        v0 = t.groupby("vehicle_index")["v_ego"].transform("first")
        rel = t["s_ego"] - v0 * t["t"]
        art = ax.scatter(t["t"], rel, c=t["v_ego"], s=0.4)
        ax.set(title=m.label, xlabel="t [s]")
    np.atleast_1d(axes)[0].set_ylabel("position - v_0 t [m]")
    if art is not None:
        fig.colorbar(art, ax=np.atleast_1d(axes)[-1], label="speed [m/s]")
    fig.suptitle(ctx.title(f"Space-time diagram of speeds ({tag})"))
    return figures.save(fig, ctx.out, f"platoon_{tag}_space_time")


def _part(ctx: Context, batch: str) -> tuple[list[dict], list[tuple[str, str]]]:
    """The table rows and figures of one batch (every platoon size in it)."""
    eps, cars, params = load(ctx, batch)
    if eps.empty:
        return [], []
    rows = string_table(eps, _with_peaks(cars), params)
    figs: list[tuple[str, str]] = []
    for (n, sim), g in eps.groupby(
        [eps["platoon_vehicles"], [simulator(r) for r in eps.itertuples()]]
    ):
        trajs = _trajectories(ctx, batch, g)
        if trajs:
            figs += _figures(ctx, trajs, f"{sim.lower()}_n{int(n)}")
    return rows, figs


def section(ctx: Context) -> str:
    """Markdown of the section: the string-stability table and the classic figures."""
    rows: list[dict] = []
    figs: list[tuple[str, str]] = []
    for batch in BATCHES:
        r, f = _part(ctx, batch)
        rows, figs = rows + r, figs + f
    if not rows:
        return "_not run_ (`sumo-acc reproduce --only platoon`)\n\n"
    ctx.write_table(rows, "platoon_string")
    intro = (
        "Every car starts at equilibrium at 20 m/s; the lead's speed dips by 2 m/s over 6 s and "
        "recovers (peak deceleration 1.05 m/s^2). Ratios (docs/platoons.md section 1): r_e the "
        "L2 norm of a car's spacing error over its predecessor's (cars 2..N), r_v the "
        "L-infinity norm of its speed error over its predecessor's; string stable = no ratio "
        "above 1. sup abs G_d is the peak gain of the sampled linear loop, computed from the "
        "row's gains; saturated car-steps count commands at u_min or u_max (0: the run stayed "
        "unsaturated).\n\n"
    )
    if ctx.quick:
        intro = f"Smoke test (reduced run): numbers shown, not conclusions. {intro}"
    return intro + md_table(rows, nd=3) + links(figs)
