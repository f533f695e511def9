"""The projected residual of Eq. (50) on reduced coordinates, for any rows of the projection.

With the constant inertia operators of :func:`flexdyn.models.reduced.tensors.operators` taken on rows
``Y`` and columns ``Phi`` (``G_cd = Y_c^T M_s X_d``, ``h_cd = Y_c^T m1[:, d]``, ``b_c = Y_c^T m0``), the
frame's factors (:meth:`flexdyn.models.solid.SolidModel.frame_factors`: ``coriolis``, ``on_d``, ``on_r0``,
``base``) give the operators of a frame,

    C = sum_cd coriolis_cd G_cd,   D = sum_cd on_d_cd G_cd,
    constant = sum_cd on_r0_cd h_cd + sum_c base_c b_c - applied,

and the residual at the reduced state ``(q, v, a)`` is

    r = C v + D q + constant [+ M a] [+ f(q)],    J = cq (D [+ df/dq]) + cv C [+ ca M],

``M = sum_c G_cc`` and ``f`` the projected elastic force.  The reduced model
(:class:`flexdyn.models.reduced.ReducedModel`, rows = columns = the basis) and the error estimate's probe
rows (:class:`flexdyn.models.reduced.probe_rows.ProbeRows`, rows ``Y = K^-T P^T``) both evaluate it here.
"""

__all__ = ["frame_operators", "residual"]


def frame_operators(factors, G9, h9, b, applied, shape):
    """``(C, D, constant)`` of the module docstring.

    Parameters
    ----------
    factors : tuple
        ``(coriolis, on_d, on_r0, base)``: three 3x3 factors and a 3-vector of the frame.
    G9 : (9, rows * columns) array
        ``G`` with its two frame indices ``cd`` flattened and its rows and columns flattened.
    h9 : (9, rows) array
        ``h`` likewise.
    b : (3, rows) array
    applied : (rows,) array
        The projected applied forces.
    shape : tuple
        ``(rows, columns)``.
    """
    coriolis, on_d, on_r0, base = factors
    constant = on_r0.ravel() @ h9 + base @ b - applied
    return (coriolis.ravel() @ G9).reshape(shape), (on_d.ravel() @ G9).reshape(shape), constant


def residual(operators, q, v, a, mass=None, force=None, cq=0.0, cv=0.0, ca=0.0, tangent=False):
    """``(r, J)`` of the module docstring (``J`` None without ``tangent``).

    Parameters
    ----------
    operators : tuple
        ``(C, D, constant)`` of :func:`frame_operators`.
    q, v, a : (columns,) arrays
        The reduced state.
    mass : (rows, columns) array, optional
        ``M``; None when the relative inertia is off.
    force : callable, optional
        ``force(q, tangent) -> (f, df/dq or None)``; None when the elastic term is off.
    cq, cv, ca : float
        The tangent's coefficients.
    tangent : bool
        Whether ``J`` is wanted.
    """
    C, D, constant = operators
    r = C @ v + D @ q + constant
    if mass is not None:
        r += mass @ a
    K = None
    if force is not None:
        f, K = force(q, tangent)
        r += f
    if not tangent:
        return r, None
    J = cq * D + cv * C + (ca * mass if mass is not None else 0.0)
    if force is not None:
        J += cq * K
    return r, J
