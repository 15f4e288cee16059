"""The paper's conclusions (docs/experiments.md section 4.6), re-tested from our numbers.

Each claim reads typed facts the sections found (:class:`~sumo_acc.report.context.Facts`),
keyed by methods, never by labels; a claim whose facts are missing says "not tested" and why.
Reduced (``--quick``) results give no verdicts: their numbers are shown as a smoke test.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from sumo_acc.report.context import Facts
from sumo_acc.report.results import DRL, MPC5, Method

STATEMENTS = {
    "c1": "DRL ~ MPC with a long enough horizon when there is no modelling error",
    "c2": "DRL generalises worse outside its training range",
    "c3": "DRL tolerates modelling errors (delay, HFM, drive cycles) better than MPC",
    "c4": "MPC handles hard constraints, DRL does not",
    "c5": "DRL is far cheaper online",
}
C1_CLOSE_PP = 10.0  # "close": within 10 percentage points of each other against IPO


class Verdict(NamedTuple):
    """One claim's verdict and the numbers behind it."""

    claim: str
    statement: str
    verdict: str
    evidence: str


def _c1(f: Facts) -> tuple[str, str]:
    d, m = f.grid_vs_ipo.get(("normal", DRL)), f.grid_vs_ipo.get(("normal", MPC5))
    if d is None or m is None:
        return "not tested", "needs DRL and MPC h=5 s on the normal grid (section 4.2)"
    state = "supported" if abs(d - m) < C1_CLOSE_PP else "not supported"
    return state, f"normal grid vs IPO: DRL {d:+.1f} %, MPC h=5 {m:+.2f} %"


def _c2(f: Facts) -> tuple[str, str]:
    n, c = f.grid_vs_ipo.get(("normal", DRL)), f.grid_vs_ipo.get(("cutin", DRL))
    if n is None or c is None:
        return "not tested", "needs DRL on both grids (section 4.2)"
    return (
        "supported" if c > n else "not supported"
    ), f"DRL vs IPO: normal {n:+.1f} %, cut-in {c:+.1f} %"


def c3(f: Facts, drl: Method = DRL) -> tuple[str, str]:
    """Claim c3's verdict and evidence for one DRL agent ``drl`` (the default: the claim's).

    Its delay facts are read by that agent's method; ``hfm_mpc_vs_drl`` and
    ``cycle_mpc_vs_drl`` must hold MPC against that agent (the report's agents section builds
    them per agent); the safety section's delays are the default agent's, read only for it.
    """
    tests: list[tuple[str, bool]] = []
    d, m = f.delay_vs_none.get((drl, 0.4)), f.delay_vs_none.get((MPC5, 0.4))
    if d is not None and m is not None:
        tests.append((f"delay 0.4 s vs none: DRL {d:+.1f} %, MPC {m:+.1f} %", d < m))
    d, m = f.delay_vs_delayed_ipo.get((drl, 0.4)), f.delay_vs_delayed_ipo.get((MPC5, 0.4))
    if d is not None and m is not None:  # what the controller loses, not what the delay costs
        tests.append((f"delay 0.4 s vs delayed IPO: DRL {d:+.1f} %, MPC {m:+.1f} %", d < m))
    if drl == DRL:
        tests += _c3_safety_delays(f)
    v = f.hfm_mpc_vs_drl.get(25.0)
    if v is not None and math.isfinite(v):
        tests.append((f"HFM 25 m/s: MPC {v:+.1f} % vs DRL", v > 0))
    for cycle, v in f.cycle_mpc_vs_drl.items():
        tests.append((f"{cycle}: MPC {v:+.1f} % vs DRL", v > 0))
    if not tests:
        return "not tested", "needs DRL and MPC under delay, on the HFM or on drive cycles"
    votes = [ok for _, ok in tests]
    if all(votes):
        state = "supported"
    elif not any(votes):
        state = "not supported"
    else:
        state = f"partly supported ({sum(votes)} of {len(votes)} tests)"
    return state, "; ".join(text for text, _ in tests)


def _c3_safety_delays(f: Facts) -> list[tuple[str, bool]]:
    """The safety section's delays that section 4.3 lacks: DRL vs the paper's MPC.

    Both against the delayed IPO: what the controller loses, not what the delay costs.
    """
    done = {d for (_m, d) in f.delay_vs_delayed_ipo}
    out = []
    for (method, delay), d in sorted(f.safety_delay.items()):
        m = f.safety_delay.get(("paper MPC", delay))
        if method != "DRL" or m is None or delay in done:
            continue
        out.append((f"delay {delay:g} s vs delayed IPO: DRL {d:+.1f} %, MPC {m:+.1f} %", d < m))
    return out


def _c4(f: Facts) -> tuple[str, str]:
    if f.c4 is not None:  # the safety section's hard-constraint table (docs/safety.md 5)
        return f.c4
    return "not tested", (
        "needs the safety section (sumo-acc reproduce --only safety): the paper's cost has no "
        "hard state constraints; mpc-safe, ipo-safe and DRL in the binding scenarios test it"
    )


def _c5(f: Facts) -> tuple[str, str]:
    d, m = f.step_s_median.get(DRL), f.step_s_median.get(MPC5)
    if d is None or m is None:
        return "not tested", "needs DRL and MPC h=5 s in section 4.1"
    state = "supported" if d < m else "not supported"
    return state, f"median compute per step: DRL {d * 1e3:.3f} ms, MPC h=5 {m * 1e3:.3f} ms"


TESTS = {"c1": _c1, "c2": _c2, "c3": c3, "c4": _c4, "c5": _c5}


def claims(facts: Facts, quick: bool = False) -> list[Verdict]:
    """Every claim's verdict; for quick results, none (the numbers only)."""
    out = []
    for cid, test in TESTS.items():
        state, evidence = test(facts)
        out.append(Verdict(cid, STATEMENTS[cid], shown(state, quick), evidence))
    return out


def shown(state: str, quick: bool) -> str:
    """A verdict as the report shows it: none for quick results (the numbers only)."""
    if quick and state != "not tested":
        return "not tested (quick smoke test: reduced runs)"
    return state
