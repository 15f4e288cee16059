"""The ``[quick]`` reduction of a batch: fewer initial states and speeds, shorter episodes.

``[quick]`` keys (docs/batch.md, "The file"): ``max_states`` (per scenario, route and speed),
``max_speeds`` (per scenario: first and last kept), ``episode_s`` [s] and ``duration_s`` [s] (a
cap on the cases of kinds that take a ``duration_s``, i.e. drive cycles).
"""

from __future__ import annotations

import dataclasses

from sumo_acc.batch.case import ScenarioCase
from sumo_acc.batch.model import BatchSpec, Scenario
from sumo_acc.batch.scenarios import SCENARIO_KINDS


def _spread(n: int, m: int) -> list[int]:
    """At most ``m`` indices of ``range(n)``, evenly spaced, first and last included."""
    if n <= m:
        return list(range(n))
    return sorted({round(i * (n - 1) / max(m - 1, 1)) for i in range(m)})


def _fewer_speeds(cases: tuple[ScenarioCase, ...], m: int) -> tuple[ScenarioCase, ...]:
    speeds = sorted({c.v0 for c in cases})
    keep = {speeds[i] for i in _spread(len(speeds), m)}
    return tuple(c for c in cases if c.v0 in keep)


def _subsample(cases: tuple[ScenarioCase, ...], m: int) -> tuple[ScenarioCase, ...]:
    """At most ``m`` cases per (route, v0) group, evenly spaced over its states."""
    groups: dict[tuple[str, float], list[ScenarioCase]] = {}
    for c in cases:
        groups.setdefault((c.route, c.v0), []).append(c)
    out: list[ScenarioCase] = []
    for group in groups.values():
        out += [group[i] for i in _spread(len(group), m)]
    return tuple(out)


def _capped(scenario: Scenario, cap: float) -> Scenario:
    """The scenario's cases cut to ``cap`` seconds, if its kind takes a ``duration_s``."""
    name, kind, cases = scenario
    if "duration_s" not in SCENARIO_KINDS[kind].keys:
        return scenario
    cut = tuple(dataclasses.replace(c, duration_s=min(c.duration_s or cap, cap)) for c in cases)
    return name, kind, cut


def reduced(spec: BatchSpec) -> BatchSpec:
    """``spec`` reduced as its ``[quick]`` table says, marked as the quick version."""
    quick = spec.quick
    out = dataclasses.replace(spec, is_quick=True)
    if "episode_s" in quick:
        out = dataclasses.replace(
            out, params=dataclasses.replace(spec.params, episode_s=quick["episode_s"])
        )
    scenarios = list(out.scenarios)
    if "max_states" in quick:
        scenarios = [(n, k, _subsample(c, quick["max_states"])) for n, k, c in scenarios]
    if "max_speeds" in quick:
        scenarios = [(n, k, _fewer_speeds(c, quick["max_speeds"])) for n, k, c in scenarios]
    if "duration_s" in quick:
        scenarios = [_capped(s, float(quick["duration_s"])) for s in scenarios]
    return dataclasses.replace(out, scenarios=tuple(scenarios))
