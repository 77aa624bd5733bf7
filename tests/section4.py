"""Section 4 of the paper typed by hand, for tests that check runs against independent
values: desired trajectory, performance bound and disturbance as closed-form numpy (not
the Drake systems of ``ffsm.systems``), and a Pinocchio model of the plant."""

import math

import numpy as np

# q_d,i(t) = offset_i + Σ_k A_ik e^(−λ_k t), λ = (1, 2, 3); "s0.17" read as 0.17.
QD_OFFSET = np.array([0.15, 1.05, 0.17, 0.48, 0.8, -0.2, 0.7])
QD_RATE = np.array([1.0, 2.0, 3.0])
QD_A = np.array(
    [
        [-0.14, 0.07, 0.0],
        [0.1, -0.05, 0.0],
        [-0.2, 0.1, 0.0],
        [0.3, 0.0, -0.1],
        [0.1, -0.05, 0.0],
        [0.2, -0.1, 0.0],
        [-0.5, 0.25, 0.0],
    ]
)
# d_i(t) = a_i1 sin(ω_i1 t) + a_i2 sin(200π t)
D_AMP = np.array(
    [[0.03, 0.005], [0.03, 0.005], [0.01, 0.002], [0.01, 0.001], [0.02, 0.002], [0.01, 0.001], [0.02, 0.003]]
)
D_FREQ = np.array(
    [
        [1.0, 200 * math.pi],
        [2.0, 200 * math.pi],
        [1.0, 200 * math.pi],
        [2.0, 200 * math.pi],
        [1.0, 200 * math.pi],
        [3.0, 200 * math.pi],
        [3.0, 200 * math.pi],
    ]
)
RHO0, RHO_INF, L0 = 0.15, 5e-6, 2.5
Q0 = np.array([0.0, math.pi / 3, 0.0, math.pi / 4, math.pi / 4, 0.0, math.pi / 6])
U_MAX = np.array([60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0])


def reference(t):
    """(q_d, q̇_d, q̈_d) at scalar t, or arrays (N×7) for an array of times."""
    t = np.asarray(t, float)
    e = np.exp(-np.multiply.outer(t, QD_RATE))  # (..., 3)
    return (QD_OFFSET + e @ QD_A.T, (e * -QD_RATE) @ QD_A.T, (e * QD_RATE**2) @ QD_A.T)


def rho(t):
    """ρ(t) for every joint (eq. 22 with ρ0 = 0.15, ρ∞ = 5e-6, l0 = 2.5)."""
    t = np.asarray(t, float)
    return np.multiply.outer((RHO0 - RHO_INF) * np.exp(-L0 * t) + RHO_INF, np.ones(7))


def disturbance(t):
    return np.sum(D_AMP * np.sin(D_FREQ * t), axis=1)


def pinocchio_model(mass_scale=1.0, inertia_scale=None):
    """The URDF in Pinocchio (free-flyer root, no gravity) with every body mass × mass_scale
    about the same centre of mass and with the same central rotational inertia (× inertia_scale
    if given: the wrong reading that scales the inertia with the mass)."""
    import pinocchio as pin

    from ffsm.models.plant import package_map_dir

    model = pin.buildModelFromUrdf(str(package_map_dir() / "space_manipulator.urdf"), pin.JointModelFreeFlyer())
    model.gravity.linear = np.zeros(3)
    for j in range(1, model.njoints):
        I = model.inertias[j]
        model.inertias[j] = pin.Inertia(
            mass_scale * I.mass, I.lever.copy(), I.inertia.copy() * (1.0 if inertia_scale is None else inertia_scale)
        )
    return model


def pinocchio_state(x):
    """Drake [qw qx qy qz x y z q; w_W v_W dq] -> Pinocchio [x y z qx qy qz qw q; v_B w_B dq]."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RotationMatrix

    R = RotationMatrix(Quaternion(x[:4] / np.linalg.norm(x[:4]))).matrix()
    q = np.concatenate([x[4:7], x[1:4], x[:1], x[7:14]])
    v = np.concatenate([R.T @ x[17:20], R.T @ x[14:17], x[20:27]])
    return q, v


def pinocchio_reduced(model, x):
    """(H, c) of eq. (3) from Pinocchio: CRBA for M, RNEA at zero acceleration for C v."""
    import pinocchio as pin

    data = model.createData()
    q, v = pinocchio_state(x)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    b = pin.rnea(model, data, q, v, np.zeros(model.nv))
    X = np.linalg.solve(M[:6, :6], np.column_stack([M[:6, 6:], b[:6]]))
    return M[6:, 6:] - M[:6, 6:].T @ X[:, :7], b[6:] - M[:6, 6:].T @ X[:, 7]
