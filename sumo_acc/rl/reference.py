"""IPO reference costs: DRL against the optimum (docs/formulation.md section 3).

IPO solves each episode's convex NLP once, so a grid of 75 costs takes minutes; they are computed
once and cached in a JSON file keyed by the initial state, with the provenance of the run that
made them. The DRL figures are ``100 * (mean DRL cost / mean IPO cost - 1)`` [%] over a set of
initial states, as in section 4.2 (the ratio of the averages, not the average of the ratios).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from sumo_acc.controllers import make_controller
from sumo_acc.controllers.ipo_config import IPOConfig
from sumo_acc.experiment import com_episode
from sumo_acc.params import ACCParams
from sumo_acc.provenance import provenance


def _key(x0: Iterable[float]) -> str:
    return ",".join(f"{float(v):.6g}" for v in x0)


def ipo_costs(
    states: np.ndarray, cache: Path | None = None, params: ACCParams | None = None
) -> np.ndarray:
    """IPO episode cost from each initial state, read from / added to the JSON ``cache``."""
    params = params or ACCParams()
    data: dict = {"costs": {}, "status": {}}
    if cache is not None and Path(cache).is_file():
        data = json.loads(Path(cache).read_text())
    ipo = None
    out = []
    for x0 in np.atleast_2d(states):
        key = _key(x0)
        if key not in data["costs"]:
            ipo = ipo or make_controller(IPOConfig(), params)
            summary = com_episode(ipo, x0, params=params).summary
            data["costs"][key] = float(summary["cost"])
            data["status"][key] = summary["status"]
            if cache is not None:
                data.update(provenance())
                Path(cache).parent.mkdir(parents=True, exist_ok=True)
                Path(cache).write_text(json.dumps(data, indent=1))
        out.append(data["costs"][key])
    return np.array(out)


def increase_pct(costs: np.ndarray, reference: np.ndarray) -> float:
    """Average-cost increase over the reference [%]."""
    return 100.0 * (float(np.mean(costs)) / float(np.mean(reference)) - 1.0)
