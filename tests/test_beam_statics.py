"""Beam statics against hand solutions (closed forms of elementary beam theory)."""

import numpy as np
import pytest

from studytool import ContinuousBeam, ModelError

P = 1.0


def test_simple_span_influence_matches_closed_forms():
    length = 1.0
    model = ContinuousBeam.simple_span(length, panels=4).model()
    a = np.array([0.3, 0.5, 0.9])
    e = model.static_influence(a)
    names = [s.name for s in model.effects]
    b = length - a
    # Deflection at mid-span for a load at a (a <= L/2 or mirrored): P·a·(3L² − 4a²)/48EI for a ≤ L/2.
    a_near = np.minimum(a, b)
    assert e[:, names.index("Dc")] == pytest.approx(P * a_near * (3 * length**2 - 4 * a_near**2) / 48)
    # Mid-span moment: P·min(a, b)/2.
    assert e[:, names.index("Mc")] == pytest.approx(P * a_near / 2)
    # Reactions by the lever rule.
    assert e[:, names.index("R1")] == pytest.approx(P * b / length)
    assert e[:, names.index("R2")] == pytest.approx(P * a / length)


def test_two_span_pier_reaction_and_moment():
    """Two equal spans, load at mid-span of span 1: R_mid = 11P/16, M_pier = −3PL/32."""
    beam = ContinuousBeam((1.0, 1.0), (4, 4))
    model = beam.model()
    names = [s.name for s in model.effects]
    e = model.static_influence(np.array([0.5]))[0]
    assert e[names.index("R2")] == pytest.approx(11 / 16)
    assert e[names.index("Ms2")] == pytest.approx(-3 / 32)
    assert e[names.index("R1")] == pytest.approx(13 / 32)
    assert e[names.index("R3")] == pytest.approx(-3 / 32)


def test_cantilever_tip_deflection():
    """Propped span with a free overhang: tip of an overhang c under P: δ = P c² (L + c)/(3EI)."""
    span, over = 1.0, 0.4
    beam = ContinuousBeam((span, over), (4, 2), free_right=True)
    model = beam.model()
    assert model.dof_positions[-1] == pytest.approx(span + over)
    g = model.nodal_deflections(np.array([span + over]))[0, -1]
    assert g == pytest.approx(P * over**2 * (span + over) / 3)


def test_flexibility_is_symmetric_and_stiffness_positive_definite():
    model = ContinuousBeam.three_span(0.8, 3, 4).model()
    assert model.flexibility == pytest.approx(model.flexibility.T)
    assert np.all(np.linalg.eigvalsh(model.stiffness) > 0)


def test_equivalent_loads_reproduce_the_load_at_nodes():
    """Q(x) of a load exactly at a mass node is a unit force at that node; H vanishes there."""
    model = ContinuousBeam.three_span(0.8, 3, 4).model()
    x = model.dof_positions[:, None]
    q, h = model.contact_operators(x)
    assert q[:, 0, :] == pytest.approx(np.eye(x.shape[0]), abs=1e-9)
    assert h[:, 0, 0] == pytest.approx(0.0, abs=1e-12)


def test_errors_name_the_value_and_what_was_expected():
    with pytest.raises(ModelError, match=r"span 2 length: found -1.0; expected a positive length"):
        ContinuousBeam((1.0, -1.0), (2, 2))
    with pytest.raises(ModelError, match=r"mechanism"):
        ContinuousBeam((1.0, 1.0), (2, 2), free_left=True, free_right=True)
