"""The generalized Jacobian of a free-floating robot (Umetani and Yoshida, 1989).

With the base free and no external wrench, the system's spatial momentum is conserved. In
Drake's floating-base velocities v = [v_b; q̇] (v_b = [ω_b, v_Bo], the base's angular velocity
and its origin's velocity, in World) the first six rows of the mass matrix give the momentum
about the base origin Bo, expressed in World:

    h_Bo = H_b v_b + H_bm q̇        (H_b = M[:6, :6], H_bm = M[:6, 6:]),

so the base answers the joint rates with

    v_b = −H_b⁻¹ H_bm q̇ + H_b⁻¹ h_Bo                      (base_response, base_drift).

A point P fixed on a body moves with J_b v_b + J_m q̇ (J = [J_b J_m] its 6 × (6 + n) spatial
Jacobian, angular rows first, in World), hence

    V_P = J* q̇ + J_b H_b⁻¹ h_Bo,      J* = J_m − J_b H_b⁻¹ H_bm,

J* the generalized Jacobian (zero momentum: h = 0) and J_b H_b⁻¹ h_Bo the drift term of a
nonzero momentum. The conserved quantity is the momentum about a point fixed in World; about
the moving base origin it is h_Bo = [L_O − p_Bo × P; P] for L_O, P about the World origin.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable


def _frame(plant, body):
    """The body frame of ``body`` (a name or a Body)."""
    return (plant.GetBodyByName(body) if isinstance(body, str) else body).body_frame()


def point_jacobian(plant, context, body, point=(0.0, 0.0, 0.0)) -> np.ndarray:
    """J = [J_b J_m] (6 × (6 + n)): the spatial velocity of the point ``point`` (m, body frame)
    of ``body`` in World, angular rows first, with respect to v (Drake's
    ``CalcJacobianSpatialVelocity``)."""
    return plant.CalcJacobianSpatialVelocity(
        context,
        JacobianWrtVariable.kV,
        _frame(plant, body),
        np.asarray(point, float),
        plant.world_frame(),
        plant.world_frame(),
    )


def base_response(plant, context) -> np.ndarray:
    """−H_b⁻¹ H_bm (6 × n): the base's spatial velocity [ω_b; v_Bo] (World) per unit joint rate
    at zero momentum (Umetani and Yoshida, 1989), H the mass matrix at the positions in
    ``context`` (the module docstring)."""
    M = plant.CalcMassMatrix(context)
    return -np.linalg.solve(M[:6, :6], M[:6, 6:])


def momentum_about_base(plant, context, momentum=None) -> np.ndarray:
    """h_Bo = [L_O − p_Bo × P; P] (World): the spatial momentum about the base origin of a
    momentum ``momentum`` = [L_O; P] about the World origin (default: the state's own)."""
    if momentum is None:
        h = plant.CalcSpatialMomentumInWorldAboutPoint(context, np.zeros(3))
        momentum = np.concatenate([h.rotational(), h.translational()])
    momentum = np.asarray(momentum, float)
    p_Bo = plant.GetFreeBodyPose(context, _base(plant)).translation()
    return np.concatenate([momentum[:3] - np.cross(p_Bo, momentum[3:]), momentum[3:]])


def base_drift(plant, context, momentum=None) -> np.ndarray:
    """H_b⁻¹ h_Bo (6): the base's spatial velocity that a momentum [L_O; P] about the World
    origin (default: the state's own) adds to −H_b⁻¹ H_bm q̇."""
    M = plant.CalcMassMatrix(context)
    return np.linalg.solve(M[:6, :6], momentum_about_base(plant, context, momentum))


def generalized_jacobian(plant, context, body, point=(0.0, 0.0, 0.0)) -> np.ndarray:
    """J* = J_m − J_b H_b⁻¹ H_bm (6 × n), the generalized Jacobian of Umetani and Yoshida
    (1989) of the point ``point`` (m, body frame) of ``body`` (a name or a Body): its spatial
    velocity [ω; v] in World, angular rows first as Drake's spatial Jacobians, per unit joint
    rate, the base free at zero momentum. Chains, trees and prismatic joints alike (the
    columns in Drake's velocity order). With a nonzero momentum add :func:`drift_velocity`.

    Parameters
    ----------
    plant : MultibodyPlant
        A finalized free-floating plant (the base's 6 velocities first).
    context : Context
        Its context; only the positions matter.
    body : str or Body
    point : 3 floats
        m, in the body's frame.
    """
    J = point_jacobian(plant, context, body, point)
    return J[:, 6:] + J[:, :6] @ base_response(plant, context)


def drift_velocity(plant, context, body, point=(0.0, 0.0, 0.0), momentum=None) -> np.ndarray:
    """J_b H_b⁻¹ h_Bo (6): the spatial velocity [ω; v] (World) of the point that a nonzero
    momentum [L_O; P] about the World origin (default: the state's own) adds to J* q̇."""
    J = point_jacobian(plant, context, body, point)
    return J[:, :6] @ base_drift(plant, context, momentum)


def _base(plant):
    """The floating base body (the one free body of an ffsm model)."""
    (index,) = plant.GetFloatingBaseBodies()
    return plant.get_body(index)
