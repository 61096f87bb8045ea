"""The benchmark's solve_ivp baseline integrates the same equations: it must agree with the solver."""

import sys
from pathlib import Path

import numpy as np
import pytest

import studytool
from studytool.parametric import STANDARD_GRAVITY, _built, reference_values

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from baseline import amplification_factors, baseline_crossing  # noqa: E402

AGREEMENT = 1e-3  # the bound for the baseline against studytool


def test_baseline_agrees_with_a_converged_studytool_run():
    bridge = studytool.ContinuousBeam.three_span(0.8, 3, 4)
    loading = studytool.SeedLoading.single_axle(1.0)
    model = _built(bridge)
    span, w_b, t_b = reference_values(model, STANDARD_GRAVITY)
    system = loading.resolve(0.175 * w_b, span, 1 / t_b, STANDARD_GRAVITY).system(STANDARD_GRAVITY)
    converged = studytool.simulate(bridge, loading, speed_parameter=0.15, weight_ratio=0.175, steps=9600)
    _, dyn, stat, p = baseline_crossing(model, system, 2 * 0.15 * span / t_b, 1200, rtol=1e-6, atol_scale=1e-8)
    idx = np.arange(0, converged.time.size, 8)
    ours = amplification_factors(converged.dynamic[idx], converged.static[idx], converged.effects)
    theirs = amplification_factors(dyn, stat, model.effects)
    assert theirs == pytest.approx(ours, abs=AGREEMENT)
    assert p[:, 0] == pytest.approx(converged.interaction[idx, 0], rel=2e-3)
