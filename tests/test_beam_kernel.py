"""The compiled beam kernel against the readable numpy form of Eq. (67)."""

import numpy as np
import pytest

from flexdyn.models.beam import BeamModel, FiniteElementSpan, ModalSpan, Section, kernels, support_constraints
from flexdyn.kinematics.motion import SpinUp

pytestmark = pytest.mark.skipif(not kernels.available, reason="numba is not installed")

SECTION = Section(3000.0, 7e10, 2.5e10, 4e-4, 2e-7, 5 / 6)


def model(span_kind, strain="green", drop=(), root_offset=0.0, supports=("clamped", "free")):
    L = 10.0
    fields = ("u", "vb") if "shear" in drop else ("u", "vb", "vs")
    c = support_constraints(*supports, L)
    span = FiniteElementSpan(L, 5, c, fields) if span_kind == "fe" else ModalSpan(L, 7, c, fields)
    return BeamModel(span, SECTION, SpinUp(6.0, 15.0), root_offset, strain, drop, {"tip": L},
                     tip_force=(3.0, -2.0), line_load=(0.5, 1.0))


@pytest.mark.parametrize("case", [
    dict(span_kind="fe"),
    dict(span_kind="modes"),
    dict(span_kind="modes", strain="linear"),
    dict(span_kind="fe", drop=("shear", "coriolis")),
    dict(span_kind="modes", root_offset=-10.0, drop=("rotary_inertia",)),
    dict(span_kind="fe", supports=("pinned", "pinned")),
])
def test_compiled_equals_reference(case):
    m = model(**case)
    rng = np.random.default_rng(7)
    for t in (0.0, 4.2, 20.0):
        q, v, a = rng.normal(size=(3, m.ndof)) * 0.05
        r1, J1 = m.evaluate(t, q, v, a, 0.3, 0.2, 1.0)
        r2, J2 = m.evaluate_reference(t, q, v, a, 0.3, 0.2, 1.0)
        assert np.abs(r1 - r2).max() <= 1e-12 * np.abs(r2).max()
        assert np.abs(J1 - J2).max() <= 1e-12 * np.abs(J2).max()
