"""Controllers built once per process and reused (solver construction is the costly part)."""

from __future__ import annotations

import collections
import time
from typing import Any

from sumo_acc.controllers import Controller, make_controller
from sumo_acc.params import ACCParams

CACHE_SIZE = 16  # controllers kept per process (one solver each)
_cache: collections.OrderedDict[tuple[Any, ACCParams], Controller] = collections.OrderedDict()


def cached_controller(config: Any, params: ACCParams) -> tuple[Controller, float]:
    """This process's controller for a config (built on first use) and its build time [s]."""
    key = (config, params)
    ctrl = _cache.get(key)
    if ctrl is not None:
        _cache.move_to_end(key)
        return ctrl, 0.0
    t0 = time.perf_counter()
    ctrl = make_controller(key[0], params)
    build = time.perf_counter() - t0
    _cache[key] = ctrl
    while len(_cache) > CACHE_SIZE:
        _cache.popitem(last=False)
    return ctrl, build
