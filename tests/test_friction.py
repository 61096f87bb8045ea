"""Interleaf friction (seed Art. 6.2, 9.2, 22): limits, the slider's branches, energy dissipation."""

import math

import numpy as np
import pytest

from studytool import ContinuousBeam, SeedLoading, simulate

BRIDGE = ContinuousBeam.three_span(0.8, 3, 4)
COMMON = dict(speed_parameter=0.15, weight_ratio=0.175, steps=600)


def oscillating(mu, ft=1.0, fts=0.6, rule="exact"):
    loading = SeedLoading.single_axle(ft, series_frequency_ratio=fts, friction_coefficient=mu, initial_force_ratio=0.7)
    return simulate(BRIDGE, loading, friction_rule=rule, **COMMON)


@pytest.mark.parametrize("rule", ["exact", "seed"])
def test_infinite_friction_rides_on_the_tires(rule):
    tires_only = simulate(BRIDGE, SeedLoading.single_axle(1.0, initial_force_ratio=0.7), **COMMON)
    locked = oscillating(math.inf, rule=rule)
    assert locked.interaction == pytest.approx(tires_only.interaction, rel=1e-12)
    assert not np.any(locked.slip)


@pytest.mark.parametrize("rule", ["exact", "seed"])
def test_zero_friction_is_tires_and_suspension_in_series(rule):
    series = simulate(BRIDGE, SeedLoading.single_axle(0.6, initial_force_ratio=0.7), **COMMON)
    free = oscillating(0.0, rule=rule)
    assert free.interaction == pytest.approx(series.interaction, rel=1e-9)


@pytest.mark.parametrize("rule", ["exact", "seed"])
def test_each_step_follows_the_branch_of_its_state(rule):
    """ΔS = k_t Δu while the slider sticks and k_ts Δu while it slips (both rules)."""
    res = oscillating(0.15, rule=rule)
    p_st = res.static_loads[0]
    g = 9.80665
    f_b = 1 / res.periods[0]
    kt = p_st * (2 * np.pi * f_b) ** 2 / g
    kts = p_st * (2 * np.pi * 0.6 * f_b) ** 2 / g
    ds = np.diff(res.spring_force[:, 0])
    du = np.diff(res.shortening[:, 0])
    slip = res.slip[1:, 0] != 0
    prev_slip = res.slip[:-1, 0] != 0
    assert slip.any() and (~slip).any()
    if rule == "seed":
        k = np.where(slip, kts, kt)
        assert ds == pytest.approx(k * du, rel=1e-8, abs=1e-12 * p_st)
    else:
        steady = slip == prev_slip  # a step wholly on one branch
        k = np.where(slip, kts, kt)
        assert ds[steady] == pytest.approx(k[steady] * du[steady], rel=1e-8, abs=1e-12 * p_st)


def test_friction_force_never_exceeds_its_limit():
    """Reconstruct F = S − k_s u_s along the run (return mapping): |F| ≤ F' = μ P_st."""
    res = oscillating(0.15)
    p_st = res.static_loads[0]
    f_b = 1 / res.periods[0]
    kt = p_st * (2 * np.pi * f_b) ** 2 / 9.80665
    kts = p_st * (2 * np.pi * 0.6 * f_b) ** 2 / 9.80665
    ks = kt * kts / (kt - kts)
    s, u = res.spring_force[:, 0], res.shortening[:, 0]
    us = u - s / kt  # tire deflection is S/k_t
    friction = s - ks * us
    assert np.max(np.abs(friction)) <= 0.15 * p_st * (1 + 1e-9)
    assert np.max(np.abs(friction)) == pytest.approx(0.15 * p_st, rel=1e-9)


def test_friction_dissipates_the_initial_oscillation():
    """Art. 22: the amplitude of P near mid-span is about 0.26 P_st for μ = 0 and ∞, 0.15 for μ = 0.15."""
    amp = {}
    for mu in (0.0, 0.15, math.inf):
        res = oscillating(mu, rule="seed")
        near_mid = (res.xi > 0.35) & (res.xi < 0.65)
        p = res.interaction[near_mid, 0] / res.static_loads[0]
        amp[mu] = 0.5 * np.ptp(p)
    assert amp[0.15] < 0.75 * min(amp[0.0], amp[math.inf])
    assert amp[0.0] == pytest.approx(0.26, abs=0.04)
    assert amp[math.inf] == pytest.approx(0.26, abs=0.04)
    assert amp[0.15] == pytest.approx(0.15, abs=0.04)
