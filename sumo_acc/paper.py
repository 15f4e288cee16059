"""The paper's reported numbers (PAPER.md section 4), kept as labelled reference values.

These are the figures Lin, McPhee & Azad (arXiv:1910.12047) report, for printing beside ours in
tables and the report. They are never used as results: every number of ours is computed from a
run. Percentages are episode-cost differences [%]; times are wall time per episode [s].
"""

from __future__ import annotations

from types import MappingProxyType

SOURCE = "Lin, McPhee, Azad, arXiv:1910.12047 (PAPER.md section 4)"

# Section 4.1: COM, x0 = [5, 5, 0].
# controller label -> (cost vs IPO [%], episode time in Python [s])
SEC41 = MappingProxyType({
    "drl": (2.6, 0.7),
    "mpc h=2.5": (1413.1, 99.0),
    "mpc h=2.7": (1370.3, 70.1),
    "mpc h=2.8": (2.2, 65.8),
    "mpc h=3": (1.4, 76.0),
    "mpc h=5": (-0.02, 181.7),
    "ipo": (0.0, 50.9),
})

# Section 4.2: mean episode cost over the 75 states vs IPO [%]. scenario -> controller -> value
SEC42 = MappingProxyType({
    "normal": MappingProxyType({"drl": 5.8, "mpc h=5": -0.1}),
    "cutin": MappingProxyType({"drl": 17.2, "mpc h=5": 0.0}),
})

# Section 4.3: qualitative only (no table in the paper).
SEC43_DELAYS = (0.1, 0.2, 0.4)  # [s]
SEC43_CLAIM = (
    "similar costs for delays <= 0.2 s; at 0.4 s MPC oscillates in steady state and costs much "
    "more; DRL settles with zero steady-state error"
)

# Section 4.4: qualitative only.
SEC44_SPEEDS = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)  # ego initial speeds [m/s]
SEC44_CLAIM = (
    "for v0 <= 15 m/s DRL and MPC are similar; at 25 m/s the power limit binds, MPC's input jumps "
    "at about 10 s and its cost is much larger than DRL's"
)

# Section 4.5: cycle -> controller -> (e min, mean, max [m], jerk min, mean, max [m/s^3]);
# and MPC cost vs DRL [%] per cycle.
SEC45_STATS = MappingProxyType({
    "hwfet": MappingProxyType({
        "drl": (-0.9, 0.0, 0.7, -2.8, 0.0, 2.2),
        "mpc h=5": (-0.6, 0.0, 0.6, -13.7, 0.0, 9.9),
    }),
    "ftp75": MappingProxyType({
        "drl": (-1.3, 0.0, 7.4, -6.8, 0.0, 13.7),
        "mpc h=5": (-0.8, 0.0, 1.4, -24.0, 0.0, 20.8),
    }),
    "us06": MappingProxyType({
        "drl": (-2.2, 1.0, 27.2, -22.6, 0.0, 11.1),
        "mpc h=5": (-1.2, 0.7, 21.8, -31.3, 0.0, 19.3),
    }),
})
SEC45_MPC_VS_DRL = MappingProxyType({"hwfet": 52.2, "ftp75": 7.5, "us06": 22.2})

# Section 4.6: the conclusions, to be re-tested from our numbers.
CLAIMS = (
    ("c1", "DRL ~ MPC with a long enough horizon when there is no modelling error"),
    ("c2", "DRL generalises worse outside its training range"),
    ("c3", "DRL tolerates modelling errors (delay, HFM, drive cycles) better than MPC"),
    ("c4", "MPC handles hard constraints, DRL does not"),
    ("c5", "DRL is far cheaper online"),
)
