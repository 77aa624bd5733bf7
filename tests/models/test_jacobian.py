"""The generalized Jacobian J* (ffsm.models.jacobian) on the 7-DOF arm and the dual-arm tree,
against Drake's own kinematics at states built without the mass matrix: the base velocity
solved from the momentum (``CalcSpatialMomentumInWorldAboutPoint``, linear in v), the point's
velocity from the body's spatial velocity (``EvalBodySpatialVelocityInWorld`` shifted to it);
and on the 7-DOF arm against Pinocchio's centroidal momentum and frame velocity. The planar
arm's hand derivation is in test_robot_models.py."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.models.check import random_state
from ffsm.models.jacobian import base_drift, base_response, drift_velocity, generalized_jacobian
from ffsm.models.plant import MODEL_URL
from ffsm.models.robot import build_plant

CASES = [
    (MODEL_URL, [("B7", (0.0, 0.0, 0.6))]),
    ("package://ffsm_models/dual_arm.urdf", [("left_tool", (0.05, 0.0, 0.0)), ("right_tool", (0.0, 0.0, 0.0))]),
]


def _momentum(plant, ctx, v):
    plant.SetVelocities(ctx, v)
    h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3))
    return np.concatenate([h.rotational(), h.translational()])


def base_velocity_for(plant, ctx, qdot, target=np.zeros(6)):
    """The base velocity whose state has the momentum ``target`` about the World origin, from
    the momentum's linearity in v (six unit base velocities), not from the mass matrix."""
    n = len(qdot)
    h_joints = _momentum(plant, ctx, np.concatenate([np.zeros(6), qdot]))
    A = np.column_stack([_momentum(plant, ctx, np.concatenate([np.eye(6)[k], np.zeros(n)])) for k in range(6)])
    return np.linalg.solve(A, target - h_joints)


def point_velocity(plant, ctx, body, point):
    """[ω; v] of the point in World, from the body's spatial velocity shifted to the point."""
    b = plant.GetBodyByName(body)
    V = plant.EvalBodySpatialVelocityInWorld(ctx, b)
    R = plant.EvalBodyPoseInWorld(ctx, b).rotation()
    V = V.Shift(R.multiply(np.asarray(point, float)))
    return np.concatenate([V.rotational(), V.translational()])


@pytest.mark.parametrize("url, points", CASES)
def test_jstar_qdot_is_the_point_velocity_at_zero_momentum(url, points, rng):
    plant, robot = build_plant(url)
    ctx = plant.CreateDefaultContext()
    for _ in range(5):
        x = random_state(robot, rng)
        plant.SetPositions(ctx, x[: robot.nq])
        qdot = rng.uniform(-1.0, 1.0, robot.n)
        vb = base_velocity_for(plant, ctx, qdot)
        assert_allclose(base_response(plant, ctx) @ qdot, vb, rtol=0, atol=1e-10)
        plant.SetVelocities(ctx, np.concatenate([vb, qdot]))
        assert np.abs(_momentum(plant, ctx, np.concatenate([vb, qdot]))).max() < 1e-9  # zero momentum indeed
        for body, point in points:
            Js = generalized_jacobian(plant, ctx, body, point)
            assert Js.shape == (6, robot.n)
            assert_allclose(Js @ qdot, point_velocity(plant, ctx, body, point), rtol=0, atol=1e-10)


@pytest.mark.parametrize("url, points", CASES)
def test_a_nonzero_momentum_needs_the_drift_term(url, points, rng):
    plant, robot = build_plant(url)
    ctx = plant.CreateDefaultContext()
    for _ in range(3):
        x = random_state(robot, rng)
        plant.SetPositions(ctx, x[: robot.nq])
        qdot = rng.uniform(-1.0, 1.0, robot.n)
        h = rng.uniform(-20.0, 20.0, 6)  # [L about the World origin (N m s); P (N s)]
        vb = base_velocity_for(plant, ctx, qdot, h)
        plant.SetVelocities(ctx, np.concatenate([vb, qdot]))
        assert_allclose(base_response(plant, ctx) @ qdot + base_drift(plant, ctx, h), vb, rtol=0, atol=1e-10)
        assert_allclose(base_drift(plant, ctx), base_drift(plant, ctx, h), rtol=0, atol=1e-10)  # the state's own
        for body, point in points:
            actual = point_velocity(plant, ctx, body, point)
            zero_momentum = generalized_jacobian(plant, ctx, body, point) @ qdot
            drift = drift_velocity(plant, ctx, body, point, h)
            assert np.linalg.norm(actual - zero_momentum) > 1e-3  # J* q̇ alone misses it
            assert_allclose(zero_momentum + drift, actual, rtol=0, atol=1e-10)


def test_jstar_against_pinocchio_on_the_7dof_arm(rng):
    """Pinocchio's own way: the base velocity that zeroes its centroidal momentum (ccrba, the
    free flyer's velocity in the base frame), then B7's frame velocity (LOCAL_WORLD_ALIGNED)
    shifted to the point: equal to J* q̇ (1e-10)."""
    import pinocchio as pin

    from ffsm.models.plant import package_map_dir

    model = pin.buildModelFromUrdf(str(package_map_dir() / "space_manipulator.urdf"), pin.JointModelFreeFlyer())
    data = model.createData()
    frame = model.getFrameId("B7")
    plant, robot = build_plant(MODEL_URL)
    ctx = plant.CreateDefaultContext()
    point = np.array([0.0, 0.0, 0.6])
    for _ in range(4):
        x = random_state(robot, rng)
        plant.SetPositions(ctx, x[: robot.nq])
        qdot = rng.uniform(-1.0, 1.0, robot.n)
        q = np.concatenate([x[4:7], x[1:4], x[:1], x[7:14]])  # [p, qx qy qz qw, joints]
        Ag = pin.ccrba(model, data, q, np.zeros(model.nv))
        v = np.concatenate([-np.linalg.solve(Ag[:, :6], Ag[:, 6:] @ qdot), qdot])
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        V = pin.getFrameVelocity(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        R = data.oMf[frame].rotation
        expected = np.concatenate([V.angular, V.linear + np.cross(V.angular, R @ point)])
        assert_allclose(generalized_jacobian(plant, ctx, "B7", point) @ qdot, expected, rtol=0, atol=1e-10)
