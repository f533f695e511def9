"""What a solid and a model read from its saved file share without scikit-fem: the frame's factors of
Eq. (44), the check of an element turned inside out, the body's size and the stress measure.

:class:`flexdyn.models.solid.SolidModel` takes them from :class:`FrameFactors`, and so does the saved solid
of a reduced model (:class:`flexdyn.models.reduced.store.SavedSolid`), which a run reads from its file
without building the mesh: this module imports neither scikit-fem nor the solid's assembly kernels, so
that such a run does not load them.
"""

import numpy as np

from ...kinematics.rotations import skew

__all__ = ["FrameFactors", "inverted_element", "STRESS_MEASURE"]

#: What :meth:`SolidModel.peak_stress` and the VTK stress fields are (written into a run's summary).
STRESS_MEASURE = "Cauchy stress sigma = F S F^T / det F (linear theory: S); nodal values by L2 projection"


def inverted_element(t, jacobian):
    """None while the smallest ``det F`` (``jacobian``, None for the linear theory) is positive, else the
    message of a run that fails at ``t`` (s) because an element turned inside out."""
    if jacobian is None or jacobian > 0.0:
        return None
    return (f"an element turned inside out at t = {t:.6g} s (smallest det F = {jacobian:.3g}): "
            "Saint Venant-Kirchhoff's stress falls past its compression limit (E/(3 sqrt 3) nominal), "
            "so the solution from here on is not physical; the history ends at the step before")


class FrameFactors:
    """The frame's factors of Eq. (44) from the active terms ``self._on`` and ``self.gravity`` (m/s^2,
    inertial), the check of the smallest ``det F`` (``self.smallest_jacobian``) and the size of the
    undeformed nodes ``self.X``."""

    #: What the peak stress and the VTK stress fields are (:data:`STRESS_MEASURE`).
    stress_measure = STRESS_MEASURE

    def frame_factors(self, omega, omega_dot, base):
        """``(2 [w~], [w~'] + [w~]^2 on d, [w~'] + [w~]^2 on r0, base)`` of Eq. (44), inactive terms left out;
        ``base`` (m/s^2, body components) is the frame origin's ``A r_G''`` less ``A g``."""
        on = self._on
        W = skew(omega)
        W2, Wd = W @ W, skew(omega_dot)
        zero = np.zeros((3, 3))
        coriolis = 2.0 * W if "coriolis" in on else zero
        on_d = (W2 if "centrifugal_d" in on else zero) + (Wd if "euler_d" in on else zero)
        on_r0 = (W2 if "centrifugal_r0" in on else zero) + (Wd if "euler_r0" in on else zero)
        return coriolis, on_d, on_r0, np.asarray(base, dtype=float)

    def _factors_of(self, omega, omega_dot, base_acceleration, attitude):
        base = base_acceleration if "base_translation" in self._on else np.zeros(3)
        if "gravity" in self._on:  # gravity acts as a base acceleration of -g
            base = base - attitude @ self.gravity
        return self.frame_factors(omega, omega_dot, base)

    def factors_in(self, frame):
        """:meth:`frame_factors` of a :class:`flexdyn.kinematics.motion.FrameState`, gravity included."""
        return self._factors_of(frame.omega, frame.omega_dot, frame.base_acceleration, frame.attitude)

    def check_state(self, t, q):
        """None, or the message that an element has turned inside out (``self.smallest_jacobian``)."""
        return inverted_element(t, self.smallest_jacobian(q))

    @property
    def size(self):
        """The largest extent of the undeformed body (m): the default displacement bound."""
        return float(np.ptp(self.X, axis=0).max())
