"""String-stability table of every controller in the COM platoon, and its figures.

For N = 5 and N = 10 COM cars at equilibrium at 20 m/s behind a lead speed dip (2 m/s over
6 s, docs/platoons.md section 6.1), each controller of ``sumo_acc.studies.platoon`` runs once;
the table gives the spacing-error L2 and speed-error L-infinity ratios (largest, and the car),
pass/fail, the peak error per car, saturated car-steps, V2V fallbacks and, for the linear
controllers, sup |G_d| of the sampled loop, with the check that every L2 ratio of cars 3..N
is at most sup |G_d| (docs/platoons.md section 6.3), and mpc-cacc following its predecessor's
whole plan (the first version) beside the default plan_trust (section 6.2, "Plan trust"),
measured in the same run. Then SUMO's own ACC, CACC and Plexe CC models in SUMO's dynamics
behind the same dip (section 6.4). Figures go to ``--out``.

``--why-drl`` (section 6.5) measures instead the closed-loop frequency response |G(jw)| from
predecessor to follower speed of one COM follower behind a sinusoidal lead (0.5 m/s, 20 m/s
mean) for linear, mpc and drl with each shipped agent, the linear one beside its computed
sup |G_d| curve (the check of the measurement), and each agent's largest ratio behind the dip.

Usage: ``nice python benchmarks/platoon_string.py [--sizes 5 10] [--out /tmp/platoon_string]
[--why-drl]``.
"""

from __future__ import annotations

import argparse
import functools
import os
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from sumo_acc.errors import UserInputError
from sumo_acc.paths import project_root
from sumo_acc.rl.agents import AGENTS
from sumo_acc.studies.platoon import (
    StringStudy,
    format_table,
    native_rows,
    platoon_figures,
    run_study,
)


def _plan_trust_baseline(study: StringStudy) -> None:
    """mpc-cacc following the predecessor's whole plan (the first version) vs the default."""
    import numpy as np

    from sumo_acc.controllers.cacc_mpc import CACCMPCConfig
    from sumo_acc.controllers.cacc_mpc_solver import CACCMPC
    from sumo_acc.params import ACCParams
    from sumo_acc.plants.com import COMPlant
    from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon

    p = replace(ACCParams(), episode_s=study.duration)
    lead = study.disturbance.accelerations(study.v0, p.dt, study.steps(p))
    for trust in (CACCMPCConfig().horizon, CACCMPCConfig().plan_trust):
        cfg = CACCMPCConfig(plan_trust=trust)
        ctrls = [CACCMPC(p, cfg) for _ in range(study.n)]
        plants = [COMPlant(p) for _ in range(study.n)]
        scene = ComPlatoonScene(study.n, lead)
        with PlatoonLoop(scene, ctrls, plants, p, study.sensor) as loop:
            res = run_platoon(loop, (0.0, 0.0, 0.0), study.v0)
        peaks = np.abs(res.columns["e"]).max(axis=1)
        print(
            f"mpc-cacc plan_trust {trust:g} s: largest ratio "
            f"{res.summary['string_ratio_max']:.3f}, peak e {np.round(peaks, 3).tolist()}"
        )


WHY_W = (0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.5)  # [rad/s]
WHY_AMPLITUDES = (0.5, 0.02)  # lead sinusoid [m/s]: a large signal and a small one


def _gain_row(name: str, gains: Any) -> str:
    return f"{name:34s} " + " ".join(f"{g:7.4f}" for g in gains)


def _case_name(kind: str, fields: dict[str, Any]) -> str:
    return kind + (f" {fields['agent'].stem}" if "agent" in fields else "")


def _why_drl(study: StringStudy, only: list[str]) -> None:
    """Measured |G(jw)| of every controller at two amplitudes; each static law's local one."""
    import numpy as np

    from sumo_acc.controllers import controller_config, make_controller
    from sumo_acc.params import ACCParams
    from sumo_acc.string_stability import (
        discrete_acc_transfer,
        frequency_grid,
        local_gains,
        measured_gain,
        peak_gain,
        simulate_platoon,
    )

    p = ACCParams()
    agents = project_root() / "agents"
    cases: list[tuple[str, dict[str, Any]]] = [("linear", {}), ("mpc", {"horizon": 5.0})] + [
        ("drl", {"agent": agents / f"{a.name}.zip"})
        for a in AGENTS  # every shipped agent
    ]
    cases.append(("drl-safe", {}))  # the shipped agent behind mpc-safe's constraint
    cases = [c for c in cases if not only or _case_name(*c) in only]
    speeds = study.disturbance.speeds(study.v0, p.dt, round(study.duration / p.dt))
    lead_s = np.concatenate([[0.0], np.cumsum(0.5 * (speeds[1:] + speeds[:-1]) * p.dt)])
    print(_gain_row("|G(jw)| at w [rad/s] =", WHY_W))
    for kind, fields in cases:
        t0 = time.perf_counter()
        name = _case_name(kind, fields)
        make = functools.partial(make_controller, controller_config(kind, **fields), p)
        sat, law = 0, None
        for amp in WHY_AMPLITUDES if kind != "mpc" else WHY_AMPLITUDES[:1]:  # MPC: linear
            rows = [measured_gain([make()], w, p, amplitude=amp) for w in WHY_W]
            sat += sum(s for _, s in rows)
            print(_gain_row(f"{name} measured, {amp:g} m/s", [float(g[0]) for g, _ in rows]))
        if kind in ("linear", "drl"):  # a static law of the state: its piece at equilibrium
            try:
                u0, law = local_gains(make())
            except UserInputError as exc:  # a piece that is no ACC law (k_e <= 0: a dead zone)
                print(f"{name} local law: {exc}")
                law = None
        if law is not None:
            g_d = np.abs(discrete_acc_transfer(np.array(WHY_W), law, p))
            peak, w_peak = peak_gain(
                frequency_grid(np.pi / p.dt),
                discrete_acc_transfer(frequency_grid(np.pi / p.dt), law, p),
            )
            print(
                _gain_row(f"{name} local law |G_d|", g_d)
                + (
                    f" | k_e {law.k_e:.4f} k_v {law.k_v:.4f} k_a {law.k_a:.4f} u0 {u0:.1e}, "
                    f"sup|G_d| {peak:.4f} at {w_peak:.3f} rad/s"
                )
            )
        dip = simulate_platoon(
            lead_s + 1000.0, speeds, study.n, p, controllers=[make() for _ in range(study.n)]
        )
        e_l2 = np.sqrt(np.trapezoid(dip.e[1:] ** 2, dip.t, axis=1))
        print(
            f"{name}: dip (N = {study.n}) L2 ratios {np.round(e_l2[1:] / e_l2[:-1], 3).tolist()}, "
            f"peak |e| {np.round(np.abs(dip.e[1:]).max(axis=1), 3).tolist()} m; saturated "
            f"car-steps {sat + dip.saturated}; {time.perf_counter() - t0:.0f} s"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[5, 10])
    ap.add_argument("--out", type=Path, default=Path("/tmp/platoon_string"))
    ap.add_argument("--why-drl", action="store_true", help="the frequency responses (6.5)")
    ap.add_argument("--only", nargs="+", default=[], help="--why-drl: these rows, e.g. drl-safe")
    args = ap.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    if args.why_drl:
        _why_drl(replace(StringStudy(), n=args.sizes[0]), args.only)
        print(f"load average at end: {os.getloadavg()}")
        return
    for n in args.sizes:
        study = replace(StringStudy(), n=n)
        t0 = time.perf_counter()
        rows, results = run_study(study)
        print(format_table(rows, study))
        for r in rows:
            if r["controller"] in ("linear", "linear-cacc"):
                worst = max(r["r_e"][1:], default=0.0)
                ok = worst <= r["sup_G_d"] + 1e-9
                print(
                    f"{r['controller']}: largest L2 ratio of cars 3..{n} {worst:.4f} "
                    f"<= sup|G_d| {r['sup_G_d']:.4f}: {ok}"
                )
        if "mpc-cacc" in study.controllers:
            _plan_trust_baseline(study)
        paths = platoon_figures(results, args.out, f"_n{n}")
        print(f"figures: {', '.join(str(p) for p in paths)}")
        print(f"wall {time.perf_counter() - t0:.1f} s\n")
    native = native_rows(project_root() / "routes")
    print("SUMO's own models in SUMO's dynamics (routes/platoon5_native_*.rou.xml, 20 s warm-up):")
    print(format_table(native, replace(StringStudy(), n=5)))
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
