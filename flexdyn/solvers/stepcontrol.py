"""Adaptive time steps from a local error estimate (``time.adaptive = true``).

The estimate is Zienkiewicz & Xie's (1991) for the Newmark family: the local
displacement error of a step ``h`` is

    e = h^2 |beta - 1/6| max|a_{n+1} - a_n|    (m),

the difference between the scheme's displacement update and a third-order
Taylor update (``a_{n+1} - a_n ~ h a'``, so ``e ~ h^3``).  A step with ``e``
above the tolerance is rejected and retried shorter; an accepted one sets the
next step to ``h (tol/e)^(1/3)`` times a safety factor, the change bounded to
``[SHRINK, GROW]``.  For the energy scheme (trapezoidal constants, ``beta =
1/4``) the accelerations are its step means; the estimate has the same order.
"""

import math

import numpy as np

from ..errors import SolverError

__all__ = ["StepController"]


class StepController:
    """Accept or reject steps by the local error estimate and choose the next step.

    Parameters
    ----------
    tolerance : float
        Bound on the local error estimate per step (m).
    beta : float
        The scheme's Newmark beta.
    """

    SAFETY = 0.9  #: factor on the step the estimate predicts
    GROW = 2.0  #: largest growth of the step from one step to the next
    SHRINK = 0.2  #: largest reduction on a rejection
    SMALLEST = 1e-6  #: smallest step, relative to the first one: below it the run fails

    def __init__(self, tolerance, beta):
        self.tolerance = float(tolerance)
        self.constant = abs(beta - 1.0 / 6.0)

    def estimate(self, h, old, new):
        """Local error estimate ``e`` (m) of a step ``h`` from ``old`` to ``new`` (States)."""
        return h * h * self.constant * float(np.abs(new.a - old.a).max())

    def factor(self, error):
        """Ratio of the next step to this one."""
        if error == 0.0:
            return self.GROW
        return min(self.GROW, max(self.SHRINK, self.SAFETY * (self.tolerance / error) ** (1.0 / 3.0)))

    def run(self, advance, state, t_end, h, stats):
        """Yield accepted states from ``state`` to ``t_end``; ``advance(state, step)`` takes one step."""
        smallest = self.SMALLEST * h
        step = h
        while t_end - state.t > 1e-9 * h:
            step = min(step, t_end - state.t)
            new = advance(state, step)
            error = self.estimate(step, state, new)
            if not math.isfinite(error) or error > self.tolerance:
                if step <= smallest:
                    raise SolverError(
                        f"the local error estimate {error:.3g} m stays above time.tolerance {self.tolerance:g} m "
                        f"at t = {state.t:.6g} s with the smallest step {step:.3g} s")
                stats.step_reductions += 1
                step = max(smallest, step * (self.SHRINK if not math.isfinite(error) else self.factor(error)))
                continue
            if t_end - new.t <= 1e-9 * h:
                new.t = t_end
            state = new
            stats.steps += 1
            yield state
            step *= self.factor(error)
