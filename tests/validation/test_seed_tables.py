"""The seed's own tables (Huang & Veletsos 1960): Tables 1, 2, 5, 6, 7, Table 3's note, Appendix B.

The references and tolerances live in ``studytool.verify`` (the same list that
``studytool verify`` prints and ``docs/verification.md`` reports); each group
must pass in full.
"""

import pytest

from studytool import verify


@pytest.mark.parametrize(("title", "group"), verify.GROUPS, ids=[t for t, _ in verify.GROUPS])
def test_group_passes(title, group):
    checks = list(group())
    assert checks, f"{title}: no checks"
    failed = [c.line() for c in checks if not c.passed]
    assert not failed, "\n".join(failed)


def test_table_6_counts_every_effect_of_both_models():
    checks = list(verify.check_mass_count())
    assert len(checks) == 2 * 2 * len(verify.SEED_ORDER)


def test_appendix_b_needs_the_seeds_friction_rule():
    """The return mapping engages the suspension within the step; the seed's rule at its end.

    At step 30 of Appendix B the two differ by far more than the 0.1 % the seed's
    own numbers allow, which is why the seed study runs with the seed's rule.
    """
    from studytool import SeedLoading, simulate

    loading = SeedLoading.single_axle(1.0, series_frequency_ratio=0.6, friction_coefficient=0.15, initial_force_ratio=0.7)
    kw = dict(speed_parameter=0.15, weight_ratio=0.175, steps=600, newmark_beta=1 / 6)
    seed = simulate(verify._seed_bridge(), loading, friction_rule="seed", **kw)
    exact = simulate(verify._seed_bridge(), loading, friction_rule="exact", **kw)
    rel = abs(exact.nodal_deflection[30, 0] / seed.nodal_deflection[30, 0] - 1)
    assert rel > 5e-3
