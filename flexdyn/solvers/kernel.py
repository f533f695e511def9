"""What a model gives the compiled time loop (:mod:`flexdyn.solvers.compiled`): a kernel of signature :data:`KERNEL`.

    kernel(t, q, v, a, cq, cv, ca, data, header, r, J)

writes the residual ``R(t, q, v, a)`` of Eq. (50) into ``r`` and the combined
tangent ``cq dR/dq + cv dR/dv + ca dR/da`` into ``J`` (dense, C order).  With
``cq = cv = ca = 0`` the loop wants the residual alone (an iteration on kept
factors) and does not read ``J``: a kernel may then leave it unwritten.
``data`` (float64) and ``header`` (int64) are the model's own arrays, packed
by the model (its operators and its base motion's rate law); the loop passes
them through untouched.  A model offers one with ``compiled_kernel()``, which
returns ``(kernel, data, header)``, or a sentence saying why it has none (see
:meth:`flexdyn.models.beam.BeamModel.compiled_kernel`).
"""

try:
    from numba import types
except ImportError:
    types = None

__all__ = ["KERNEL"]

if types is not None:
    _vector = types.float64[::1]
    #: The numba signature of a model's compiled kernel.
    KERNEL = types.void(types.float64, _vector, _vector, _vector, types.float64, types.float64, types.float64,
                        _vector, types.int64[::1], _vector, types.float64[:, ::1])
else:
    KERNEL = None
