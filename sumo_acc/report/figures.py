"""Figures of the report (matplotlib, written as PNG)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from sumo_acc.report.results import Method  # noqa: E402

# zlib level of the PNGs: the same pixels as Pillow's default 6 in half the encoding time, in
# files about 10 % larger (docs/experiments.md "Building the report")
PNG_COMPRESS_LEVEL = 1


def save(fig: Any, out: Path, name: str) -> str:
    """Write ``fig`` to ``out/figures/<name>.png``; return the path relative to ``out``.

    Laid out once by ``tight_layout``, then drawn once: the layout leaves a place-holder
    engine behind, for which ``savefig`` would first draw the whole figure without rendering
    (a second layout pass over every text and tick) before the real draw; the figure is laid
    out already, so the engine is removed and the pixels are the same (docs/experiments.md
    "Building the report").
    """
    path = out / "figures" / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.set_layout_engine(None)
    fig.savefig(path, dpi=110, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    plt.close(fig)
    return f"figures/{name}.png"


# Above this many points per line a legend goes to a fixed corner: matplotlib's "best" search
# counts every point under every candidate box, most of a drive cycle's figure time.
BEST_LEGEND_POINTS = 2000


def _legend_loc(axes: Any) -> str:
    longest = max((len(line.get_xdata()) for ax in axes for line in ax.get_lines()), default=0)
    return "best" if longest <= BEST_LEGEND_POINTS else "upper right"


def _finish(fig: Any, axes: Any, title: str, out: Path, name: str) -> str:
    """Grid and legend on every panel, the title on the first; saved as :func:`save` does."""
    loc = _legend_loc(axes)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2, loc=loc)
    axes[0].set_title(title)
    return save(fig, out, name)


def timeseries(
    trajs: dict[Method, pd.DataFrame], title: str, out: Path, name: str, speeds: bool = False
) -> str:
    """Gap error, relative speed (or speeds), command and acceleration against time."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for method, t in trajs.items():
        label = method.label
        axes[0].plot(t["t"], t["e"], label=label)
        if speeds:
            axes[1].plot(t["t"], t["v_ego"], label=f"{label} ego")
        else:
            axes[1].plot(t["t"], t["e_v"], label=label)
        line = axes[2].plot(t["t"], t["u"], label=f"{label} u")[0]
        axes[2].plot(t["t"], t["a"], "--", color=line.get_color(), label=f"{label} a")
    if speeds and trajs:
        first = next(iter(trajs.values()))
        axes[1].plot(first["t"], first["v_lead"], "k:", label="lead")
    axes[0].set_ylabel("gap error e [m]")
    axes[1].set_ylabel("speed [m/s]" if speeds else "relative speed e_v [m/s]")
    axes[2].set_ylabel("u (solid), a (dashed) [m/s$^2$]")
    axes[2].set_xlabel("time t [s]")
    return _finish(fig, axes, title, out, name)


def line_plot(
    series: dict[str, tuple[list[float], list[float]]],
    labels: tuple[str, str, str],
    out: Path,
    name: str,
) -> str:
    """One marked line per series (x, y); ``labels`` = (x label, y label, title)."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, (x, y) in series.items():
        ax.plot(x, y, "o-", label=label)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(labels[2])
    ax.grid(alpha=0.3)
    ax.legend()
    return save(fig, out, name)


HFM_COLUMNS = ("t", "e", "v_ego", "v_lead", "u", "a", "u_applied", "engine_on")


def hfm_episode(traj: pd.DataFrame, title: str) -> Any:
    """The figure of one HFM episode (docs/experiments.md section 4.4).

    Gap error; ego and lead speeds; the command against the applied (delayed) command and the
    acceleration, with the engine's running time shaded. The one figure of a section 4.4
    episode: the report and ``analysis/hfm_speeds_figure.py`` both draw it. Returns the figure
    (the caller saves it).
    """
    missing = [c for c in HFM_COLUMNS if c not in traj.columns]
    if missing:
        raise ValueError(f"trajectory lacks columns {missing}: is it an HFM run?")
    t = traj["t"]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.5), sharex=True)
    axes[0].plot(t, traj["e"], color="C0")
    axes[0].axhline(0.0, color="0.6", lw=0.8)
    axes[0].set_ylabel("gap error e [m]")
    axes[1].plot(t, traj["v_lead"], color="0.3", ls="--", label="lead")
    axes[1].plot(t, traj["v_ego"], color="C0", label="ego (HFM)")
    axes[1].set_ylabel("speed [m/s]")
    axes[1].legend(loc="lower right")
    ax = axes[2]
    ax.step(t, traj["u"], where="post", color="C1", label="command u")
    ax.step(t, traj["u_applied"], where="post", color="C1", alpha=0.4, ls=":", label="applied u")
    ax.plot(t, traj["a"], color="C0", label="acceleration a")
    on = traj["engine_on"].to_numpy() > 0.5
    lo, hi = ax.get_ylim()
    ax.fill_between(t, lo, hi, where=on, color="C2", alpha=0.12, step="post", label="engine on")
    ax.set_ylim(lo, hi)
    ax.set_ylabel("[m/s$^2$]")
    ax.set_xlabel("time t [s]")
    ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    return fig


def grouped_bars(
    values: dict[str, dict[str, float]], labels: tuple[str, str], out: Path, name: str
) -> str:
    """Horizontal bars: one group per key of ``values``, one bar per inner key (same colours).

    ``labels`` = (value label, title); a missing inner value is no bar. Symmetric-log axis, so
    zero stays visible beside counts in the hundreds.
    """
    groups = list(values)
    series = sorted({k for v in values.values() for k in v})
    width = 0.8 / max(1, len(series))
    fig, ax = plt.subplots(figsize=(8, 0.25 * len(groups) * max(1, len(series)) ** 0.5 + 2))
    for j, key in enumerate(series):
        ys = [i + j * width for i, g in enumerate(groups) if key in values[g]]
        xs = [values[g][key] for g in groups if key in values[g]]
        ax.barh(ys, xs, height=width, label=key)
    ax.set_yticks([i + 0.4 - width / 2 for i in range(len(groups))], groups)
    ax.invert_yaxis()
    ax.set_xscale("symlog")
    ax.set_xlabel(labels[0])
    ax.set_title(labels[1])
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=7)
    return save(fig, out, name)


def gap_ttc(
    trajs: dict[str, pd.DataFrame],
    bound: dict[str, pd.Series],
    ttc: dict[str, pd.Series],
    title: str,
    out: Path,
    name: str,
) -> str:
    """Gap per controller with its safety gap drawn (dotted), and TTC (docs/safety.md 1-2).

    ``bound``: each controller's constraint d_min + t_min v_ego over time [m] (it moves with
    the ego's speed); ``ttc``: each one's time-to-collision [s] (inf while the gap opens).
    """
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for label, t in trajs.items():
        line = axes[0].plot(t["t"], t["gap"], label=label)[0]
        color = line.get_color()
        axes[0].plot(t["t"], bound[label].to_numpy(), ":", color=color, lw=1.0)
        axes[1].plot(t["t"], ttc[label].clip(upper=20.0).to_numpy(), color=color, label=label)
    axes[0].plot([], [], "k:", lw=1.0, label="safety gap (each ego's)")
    axes[0].axhline(0.0, color="0.6", lw=0.8)
    axes[0].set_ylabel("gap g [m]")
    axes[1].set_ylabel("TTC [s] (clipped at 20)")
    axes[1].set_xlabel("time t [s]")
    return _finish(fig, axes, title, out, name)
