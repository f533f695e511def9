"""Torque laws of a hub whose angle is a coordinate (:mod:`flexdyn.models.hub`).

A constant, a table ``t, torque`` (linear interpolation, ends held), or a PD law
tracking a reference rotation (the scene's ``[motion]``: the spin-up of Eq. 68, a
table or a constant rate),
``tau = J_ff w_ref' + k_d (w_ref - w) + k_p (theta_ref - theta)``, with the
feed-forward inertia ``J_ff = J_hub + J_0`` of the undeformed assembly.
"""

import numpy as np

from ..errors import SceneError

__all__ = ["TorqueLaw"]


class TorqueLaw:
    """Hub torque ``tau(t, theta, w)`` (N m) and its derivatives in ``theta`` and ``w``.

    Parameters
    ----------
    kind : {"constant", "table", "pd"}
    value : float
        The constant torque (N m).
    times, torques : array_like
        The table (s, N m).
    reference : flexdyn.kinematics.motion.AxisSpin
        The rotation a PD law tracks.
    kp, kd : float
        PD gains (N m/rad, N m s/rad).
    feedforward : float
        ``J_ff`` (kg m^2) multiplying the reference acceleration.
    """

    def __init__(self, kind, value=0.0, times=None, torques=None, reference=None, kp=0.0, kd=0.0,
                 feedforward=0.0):
        if kind not in ("constant", "table", "pd"):
            raise ValueError(f"unknown torque law {kind!r}")
        self.kind, self.value = kind, float(value)
        self.times = None if times is None else np.asarray(times, dtype=float)
        self.torques = None if torques is None else np.asarray(torques, dtype=float)
        self.reference, self.kp, self.kd, self.feedforward = reference, float(kp), float(kd), float(feedforward)

    def __call__(self, t, theta, w):
        """``(tau, dtau/dtheta, dtau/dw)``."""
        if self.kind == "constant":
            return self.value, 0.0, 0.0
        if self.kind == "table":
            return float(np.interp(t, self.times, self.torques)), 0.0, 0.0
        ref = self.reference
        tau = (self.feedforward * ref.acceleration(t) + self.kd * (ref.rate(t) - w)
               + self.kp * (ref.angle(t) - theta))
        return tau, -self.kp, -self.kd

    def describe(self):
        out = {"kind": self.kind}
        if self.kind == "constant":
            out["value"] = self.value
        elif self.kind == "pd":
            out.update(kp=self.kp, kd=self.kd, feedforward=self.feedforward, reference=self.reference.describe())
        return out

    @classmethod
    def from_scene(cls, scene, reference, assembly_inertia):
        """The law of a scene's ``[hub]`` (``hub.torque`` other than ``"prescribed"``); ``reference``
        is the PD target (the scene's motion), ``assembly_inertia`` ``J_hub + J_0`` (kg m^2) its
        feed-forward inertia."""
        hub = scene.hub
        if hub.torque == "constant":
            return cls("constant", hub.torque_value)
        if hub.torque == "table":
            try:
                data = np.genfromtxt(hub.torque_table, delimiter=",", names=True)
                return cls("table", times=np.atleast_1d(data["t"]), torques=np.atleast_1d(data["torque"]))
            except (OSError, ValueError, TypeError) as exc:
                raise SceneError(f"cannot read the torque table (columns t,torque): {exc}",
                                 source=scene.source, key="hub.torque_table") from None
        return cls("pd", reference=reference, kp=hub.kp, kd=hub.kd,
                   feedforward=assembly_inertia if hub.feedforward else 0.0)
