"""Reduced free-floating joint-space dynamics, paper eq. (3).

With zero base wrench, the (6 + n)-DOF equations M(q) v̇ + C(q, v) v = [0; u + d] of a model
with n joints eliminate the base acceleration exactly: with M = [[Mb, Mbm], [Mbmᵀ, Mm]]
(Mb 6×6) and bias C v = [cb; cm],

    H* = Mm − Mbmᵀ Mb⁻¹ Mbm,     c* = cm − Mbmᵀ Mb⁻¹ cb,     H* q̈ + c* = u + d.

This holds for any base state (the base velocity enters c*). A joint's viscous damping (a
model file's ``damping``) is a force D q̇ against the motion that Drake's bias term leaves out:
c* here includes it (``bias = C v + D v``), and the armature (reflected rotor inertia) is
in Drake's mass matrix already.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from ffsm.models.jit import augment, kernel, matvec, msub, mtm, solve_spd


def all_finite(x: np.ndarray) -> bool:
    """No NaN or inf in the float vector ``x`` (x·x first: one cheap call when it is finite)."""
    return math.isfinite(x @ x) or bool(np.isfinite(x).all())


@kernel
def schur_complement(M, bias):
    """(H*, c*) from the full mass matrix M (6 + n) and bias C v: the base's accelerations
    eliminated, H* = Mm − Mbmᵀ Mb⁻¹ Mbm and c* = cm − Mbmᵀ Mb⁻¹ cb (a kernel:
    ``ffsm.models.jit``)."""
    n = M.shape[0] - 6
    Mbm = M[:6, 6:]
    X = solve_spd(M[:6, :6], augment(Mbm, bias[:6]))
    H = msub(M[6:, 6:], mtm(Mbm, X[:, :n]))
    c = bias[6:] - matvec(Mbm.T, X[:, n])
    return H, c


def damping_vector(plant: MultibodyPlant) -> np.ndarray | None:
    """Each velocity's viscous damping (zeros for the base), or None when no joint has any."""
    d = np.zeros(plant.num_velocities())
    for i in plant.GetJointIndices():
        j = plant.get_joint(i)
        if j.num_velocities():
            d[j.velocity_start() : j.velocity_start() + j.num_velocities()] = j.default_damping_vector()
    return d if d.any() else None


def reduced_dynamics(plant: MultibodyPlant, context) -> tuple[np.ndarray, np.ndarray]:
    """H* and c* of eq. (3) at the state stored in ``context``.

    Parameters
    ----------
    plant : MultibodyPlant
        A free-floating plant (its first 6 velocities the base's).
    context : Context
        The plant's context holding the state.

    Returns
    -------
    H : ndarray (n, n)
        H* = Mm − Mbmᵀ Mb⁻¹ Mbm.
    c : ndarray (n,)
        c* = cm − Mbmᵀ Mb⁻¹ cb, the joints' damping included in cm.
    """
    bias = plant.CalcBiasTerm(context)
    d = damping_vector(plant)
    if d is not None:
        bias = bias + d * plant.GetVelocities(context)
    return schur_complement(plant.CalcMassMatrix(context), bias)


class ReducedDynamics:
    """(H*, c*) of a plant at a given full state, reusing one context (no per-call plant or
    context construction). ``plant`` may be the nominal plant with its scaled context."""

    def __init__(self, plant: MultibodyPlant, context=None):
        self.plant = plant
        self.context = plant.CreateDefaultContext() if context is None else context
        self.n = plant.num_velocities() - 6
        self._damping = damping_vector(plant)

    def __call__(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, float)
        if not all_finite(x):  # an integrator's wild trial stage: Drake would abort
            return np.full((self.n, self.n), np.nan), np.full(self.n, np.nan)
        self.plant.SetPositionsAndVelocities(self.context, x)
        bias = self.plant.CalcBiasTerm(self.context)
        if self._damping is not None:
            bias = bias + self._damping * x[self.plant.num_positions() :]
        return schur_complement(self.plant.CalcMassMatrix(self.context), bias)


def system_momentum(plant: MultibodyPlant, context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Total (angular about the system CoM, linear) momentum in World, and the CoM position."""
    p_com = plant.CalcCenterOfMassPositionInWorld(context)
    L = plant.CalcSpatialMomentumInWorldAboutPoint(context, p_com)
    return L.rotational(), L.translational(), p_com
