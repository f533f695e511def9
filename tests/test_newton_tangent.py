"""Newton's kept tangent: when a step's coefficients call for a new iteration matrix."""

from flexdyn.solvers.newton import Tangent


def test_keys_equal_to_round_off_keep_the_factorization():
    """The steps of a fixed grid, t0 + k h - t, differ in their last bits (0.03 - 0.02 =
    0.009999999999999998): the same iteration matrix to 1e-16, so no refactorization."""
    h, g = 0.01, 0.03 - 0.02
    assert g != h
    tangent = Tangent(reuse=True)
    tangent.kept, tangent.key = True, (h * h / 4, h / 2)
    assert not tangent.needs_refresh((g * g / 4, g / 2))
    assert tangent.needs_refresh((h * h / 16, h / 4))  # a halved step
    tangent.key = ("avf", h)  # the energy scheme's key
    assert not tangent.needs_refresh(("avf", g)) and tangent.needs_refresh(("avf", h / 2))
    assert Tangent(reuse=False).needs_refresh(("avf", h))
