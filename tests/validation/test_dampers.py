"""Tire and suspension dampers (seed Fig. 2) against closed forms, on the rigid approach.

- A tire dashpot c_t: free vibration of m on k_t ∥ c_t decays with the logarithmic decrement
  δ = 2πζ/√(1 − ζ²), ζ = c_t/(2√(k_t m)) (any vibration text, e.g. Chopra, Dynamics of Structures §2.2).
- A suspension dashpot c_s (μ = 0): as c_s → ∞ it locks the suspension and the axle rides on its
  tires (f_t); as c_s → 0 it rides on tires and suspension in series (f_ts).
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from studytool import AxleStart, ContinuousBeam, HighwayVehicle, ModelError, Suspension, simulate
from studytool.solver.simulate import Settings, simulate_crossing

BRIDGE = ContinuousBeam.three_span(0.8, 3, 4)
G, W = 1.0, 1.0  # the axle's mass is W/g = 1
K_T, K_TS = 40.0, 15.0
APPROACH = 200.0  # the axle stays this far behind the bridge: a rigid road


def on_approach(suspension, steps=20000):
    unit = HighwayVehicle.single_axle(W, suspension, AxleStart(0.7))
    system = unit.system(G)
    trailing = replace(system, offsets=system.offsets + APPROACH)
    res = simulate_crossing(BRIDGE.model(), trailing, 4.0, Settings(steps=steps, newmark_beta=0.25))
    keep = res.front_position < APPROACH
    return res.time[keep], res.spring_force[keep, 0]


def peaks(t, s):
    i = np.nonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]))[0] + 1
    return t[i], s[i]


def dominant_frequency(t, s):
    s = s - s.mean()
    crossings = t[1:][np.diff(np.sign(s)) != 0]
    return 1 / (2 * np.mean(np.diff(crossings)))


def test_tire_dashpot_gives_the_logarithmic_decrement_of_a_damped_oscillator():
    zeta = 0.05
    ct = 2 * zeta * math.sqrt(K_T * W / G)
    t, s = on_approach(Suspension(K_T, tire_damping=ct))
    _, amp = peaks(t, s)
    assert amp.size > 5
    delta = np.mean(np.log(amp[1:5] / amp[2:6]))
    assert delta == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=0.02)


@pytest.mark.parametrize(("cs", "stiffness"), [(1e4, K_T), (1e-4, K_TS)])
def test_suspension_dashpot_limits(cs, stiffness):
    t, s = on_approach(Suspension(K_T, K_TS, friction_coefficient=0.0, suspension_damping=cs))
    assert dominant_frequency(t, s) == pytest.approx(math.sqrt(stiffness * G / W) / (2 * math.pi), rel=0.01)


def test_a_suspension_dashpot_dissipates_energy():
    t, s = on_approach(Suspension(K_T, K_TS, friction_coefficient=0.0, suspension_damping=3.0))
    _, amp = peaks(t, s - 0.0)
    assert amp[-1] < 0.5 * amp[0]


def test_dampers_need_the_exact_friction_rule_and_a_suspension():
    unit = HighwayVehicle.single_axle(W, Suspension(K_T, tire_damping=1.0))
    with pytest.raises(ModelError, match=r"friction_rule: found seed with tire or suspension dampers"):
        simulate(BRIDGE, unit, speed=1.0, gravity=G, friction_rule="seed")
    with pytest.raises(ModelError, match=r"suspension_damping c_s: found a damper without a suspension spring"):
        Suspension(K_T, suspension_damping=1.0)
