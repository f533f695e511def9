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

A model on the rotation group, whose ``accept`` moves its reference attitudes
after each step (:meth:`flexdyn.models.protocol.Model.accept`), returns
``(kernel, data, header, accept, moving)`` with a compiled accept of signature
:data:`ACCEPT`,

    accept(q, data, header)

which the loop calls on each accepted step's coordinates: it moves the
reference attitudes held in ``data`` and zeroes the increments in ``q``
(:meth:`flexdyn.models.beam3d.Beam3DModel.compiled_kernel`); ``moving`` is the
slice of ``data`` it moves, which the loop keeps after each step so that each
step's outputs read that step's attitudes (:mod:`flexdyn.solvers.blocks`).  For
the other models the loop calls :func:`keep`, which changes nothing.
"""

try:
    from numba import njit, types
except ImportError:
    types = None

__all__ = ["KERNEL", "ACCEPT", "keep"]


def _keep(q, data, header):
    """The accept of a model on a vector space: nothing moves."""


if types is not None:
    _vector = types.float64[::1]
    #: The numba signature of a model's compiled kernel.
    KERNEL = types.void(types.float64, _vector, _vector, _vector, types.float64, types.float64, types.float64,
                        _vector, types.int64[::1], _vector, types.float64[:, ::1])
    #: The numba signature of a model's compiled accept.
    ACCEPT = types.void(_vector, _vector, types.int64[::1])
    keep = njit(ACCEPT, cache=True, nogil=True)(_keep)
else:
    KERNEL = ACCEPT = keep = None
