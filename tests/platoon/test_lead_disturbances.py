"""Scripted lead disturbances: profiles, the COM lead integrating them, parsing."""

import numpy as np
import pytest

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
from sumo_acc.platoon.disturbance import LeadDisturbance, parse_disturbance

DT, N = 0.1, 300


@pytest.mark.parametrize("kind", ["dip", "brake", "sinusoid"])
def test_profile_shape(kind):
    d = LeadDisturbance(kind, depth=3.0, start=5.0, length=4.0)
    v = d.speeds(20.0, DT, N)
    t = np.arange(N + 1) * DT
    assert np.all(v[t < 5.0] == 20.0)  # untouched before the start
    if kind == "dip":
        assert v.min() == pytest.approx(17.0) and t[v.argmin()] == pytest.approx(7.0)
        assert np.all(v[t > 9.0] == 20.0)  # back to v0
    elif kind == "brake":
        assert np.all(v[t >= 9.0] == pytest.approx(17.0))
        # constant deceleration depth / length while braking
        np.testing.assert_allclose(np.diff(v)[(t[:-1] >= 5.0) & (t[1:] <= 9.0)] / DT, -0.75)
    else:
        assert v.max() == pytest.approx(23.0, abs=1e-9) and v.min() == pytest.approx(17.0)


@pytest.mark.parametrize("kind", ["dip", "brake", "sinusoid"])
def test_com_lead_drives_the_profile(kind):
    """The point lead holding ``accelerations`` per step has exactly the profile's speeds."""
    d = LeadDisturbance(kind, depth=2.0, start=1.0, length=6.0)
    p = ACCParams()
    scene = ComPlatoonScene(1, d.accelerations(15.0, p.dt, N))
    with PlatoonLoop(scene, [LinearACC(p)], [COMPlant(p)], p) as loop:
        res = run_platoon(loop, (0.0, 0.0, 0.0), 15.0, n_steps=N)
    np.testing.assert_allclose(res.columns["v_lead"][0], d.speeds(15.0, p.dt, N)[:N], atol=1e-9)


def test_parse_and_errors():
    d = parse_disturbance("sinusoid depth=1.5 length=10", "f.xml:3")
    assert d == LeadDisturbance("sinusoid", depth=1.5, length=10.0)
    with pytest.raises(UserInputError, match=r"f.xml:3: .*kind must be one of dip, brake"):
        parse_disturbance("wobble depth=1", "f.xml:3")
    with pytest.raises(UserInputError, match="f.xml:3: disturbance entry 'amp=1'"):
        parse_disturbance("dip amp=1", "f.xml:3")
    with pytest.raises(UserInputError, match="drives the lead backwards"):
        LeadDisturbance("brake", depth=30.0).speeds(20.0, DT, N)
