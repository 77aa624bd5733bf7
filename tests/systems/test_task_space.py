"""The task_space planner (ffsm.systems.task_space) against the path and the physics: forward
kinematics of the planned joints and base reproduce the path, the planned motion keeps the
momentum of its initial state, q̈_d is the derivative of q̇_d, and the reaction null space holds
the base still on the shipped path."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.math import RollPitchYaw, RotationMatrix

from ffsm.diagrams import load_scenario
from ffsm.models.robot import build_plant
from ffsm.systems.task_space import plan_task_space

SHIPPED = "task-space-proposed"


def _plan(overrides=None, horizon=2.0):
    scenario = load_scenario(SHIPPED, {"horizon": horizon, **(overrides or {})})
    plant, robot = build_plant(scenario.model.url)
    x0 = scenario.initial_state()
    return plan_task_space(scenario.trajectory, plant, robot, x0, 0.0, horizon), plant, x0


@pytest.fixture(scope="module")
def plans():
    """The shipped path planned with either null space (2 s; ~1.5 s of CPU each)."""
    return {ns: _plan({"trajectory.null_space": ns}) for ns in ("minimum_velocity", "base_attitude")}


def _planned_state(plan, plant, ctx, t):
    """Sets the planned positions at t in ``ctx`` and returns the planned v (from the splines'
    time derivatives through Drake's MapQDotToVelocity)."""
    qb = plan.base.value(t).ravel()
    qb[:4] /= np.linalg.norm(qb[:4])
    plant.SetPositions(ctx, np.concatenate([qb, plan.joints.value(t).ravel()]))
    qdot = np.concatenate([plan.base.EvalDerivative(t, 1).ravel(), plan.joints.EvalDerivative(t, 1).ravel()])
    return plant.MapQDotToVelocity(ctx, qdot)


def _momentum(plant, ctx, v):
    plant.SetVelocities(ctx, v)
    h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3))
    return np.concatenate([h.rotational(), h.translational()])


@pytest.mark.parametrize("null_space", ["minimum_velocity", "base_attitude"])
def test_the_plan_reproduces_the_path_and_keeps_zero_momentum(plans, null_space):
    """At 100 times off the knots: ‖FK(q_d, base) − path‖ <= 1e-6 m; the centre of mass stays
    put and the planned velocities have zero momentum (the base under the momentum constraint; to
    1e-4 of the joints' own momentum: the velocities are the splines' derivatives between knots
    10 ms apart, measured 2.5e-5)."""
    plan, plant, x0 = plans[null_space]
    assert plan.failure is None and plan.end_time == 2.0
    (task,) = plan.tasks
    ctx = plant.CreateDefaultContext()
    com0 = None
    for t in np.linspace(0.0, 2.0, 100) + 0.00137 * (np.arange(100) % 3):
        t = min(t, 2.0)
        v = _planned_state(plan, plant, ctx, t)
        p = plant.EvalBodyPoseInWorld(ctx, task.body).multiply(task.point)
        assert np.linalg.norm(p - task.position.value(t).ravel()) <= 1e-6
        com = plant.CalcCenterOfMassPositionInWorld(ctx)
        com0 = com if com0 is None else com0
        assert np.linalg.norm(com - com0) < 1e-8
        scale = np.abs(plant.CalcMassMatrix(ctx)[6:, 6:] @ v[6:]).max()  # the joints' own momentum
        assert np.abs(_momentum(plant, ctx, v)).max() <= 1e-4 * max(scale, 1e-3)


def test_qddot_d_is_the_derivative_of_qdot_d_and_qdot_d_the_planned_rates(plans):
    plan = plans["minimum_velocity"][0]
    d1, d2 = plan.joints.derivative(1), plan.joints.derivative(2)
    h = 1e-6
    for t in np.linspace(0.01, 1.99, 100):
        fd = (d1.value(t + h) - d1.value(t - h)).ravel() / (2 * h)
        assert_allclose(fd, d2.value(t).ravel(), rtol=0, atol=1e-6)
    # at the knots, q̇_d of the spline is the rate the RMRC law gave (the spline's own error, O(Δ³))
    qd_spline = np.array([d1.value(t).ravel() for t in plan.t])
    assert np.abs(qd_spline - plan.qdot).max() < 1e-6
    assert np.abs(plan.qdot).max() > 0.05  # the arm does move
    assert_allclose(plan.joints.value(2.0).ravel(), plan.q[-1, 7:], atol=1e-14)


def test_the_reaction_null_space_holds_the_base_still(plans):
    """Measured on the shipped path: the base turns 2.98e-3 rad under the pseudo-inverse and
    7.6e-6 rad in the reaction null space (390x less); the path is followed by both."""

    def turn(plan):
        q = plan.q[:, :4]
        return float(np.max(2 * np.arccos(np.clip(np.abs(q @ q[0]), 0.0, 1.0))))

    mv, ba = turn(plans["minimum_velocity"][0]), turn(plans["base_attitude"][0])
    assert 2e-3 < mv < 4e-3
    assert ba < mv / 300
    for plan, _, _ in plans.values():
        assert plan.path_error.max() < 1e-8


def test_an_orientation_path_and_a_nonzero_momentum():
    """The 7-DOF end effector's position and roll-pitch-yaw together (6 rows), from a state
    whose base drifts and spins: the path is reproduced (1e-6 m, 1e-6 rad) and the momentum of
    the initial state is kept (the drift term). The start is not the shipped one: there the six
    rows of J* are near singular (smallest singular value 5.4e-3, a wrist); here 8.6e-2, the best
    of 1,500 random configurations."""
    base_velocity = [0.01, -0.02, 0.015, 0.01, 0.0, -0.01]
    scenario = load_scenario(
        SHIPPED,
        {
            "horizon": 0.6,
            "initial.base_velocity": str(base_velocity),
            "initial.q": "[-0.99, 0.15, -0.87, -0.08, 0.62, -0.24, 1.29]",
        },
    )
    plant, robot = build_plant(scenario.model.url)
    x0 = scenario.initial_state()
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, x0)
    X0 = plant.EvalBodyPoseInWorld(ctx, plant.GetBodyByName("B7"))
    rpy0 = RollPitchYaw(X0.rotation()).vector()
    p0 = X0.multiply([0.0, 0.0, 0.6])
    path = scenario.trajectory.paths[0]
    path.times, path.positions = [0.0, 0.5], [(p0 + [0.02, -0.01, 0.01]).tolist()]
    path.orientations = [(rpy0 + [0.05, -0.03, 0.04]).tolist()]
    h0 = _momentum(plant, ctx, x0[robot.nq :])
    plan = plan_task_space(scenario.trajectory, plant, robot, x0, 0.0, 0.6)
    assert plan.failure is None
    (task,) = plan.tasks
    for t in np.linspace(0.0, 0.6, 25):
        v = _planned_state(plan, plant, ctx, t)
        X = plant.EvalBodyPoseInWorld(ctx, task.body)
        assert np.linalg.norm(X.multiply(task.point) - task.position.value(min(t, 0.5)).ravel()) <= 1e-6
        R_d = RotationMatrix(RollPitchYaw(task.rpy.value(min(t, 0.5)).ravel()))
        assert R_d.inverse().multiply(X.rotation()).ToAngleAxis().angle() <= 1e-6
        assert_allclose(_momentum(plant, ctx, v), h0, rtol=0, atol=1e-4 * np.abs(h0).max())
    assert np.abs(h0).max() > 1.0  # a momentum the drift term had to carry


def test_a_path_from_a_file_is_the_same_path(tmp_path):
    """A .csv (t, x, y, z, with a header) relative to the scenario file gives the path its
    waypoints give; the first point given within 1 mm is replaced by the point itself."""
    scenario = load_scenario(SHIPPED)
    (task,) = scenario.task_space_paths()
    p0 = task.position.value(0.0).ravel()
    rows = [[0.0, *(p0 + 4e-4)], [1.0, -0.779, -0.328, 2.334], [2.0, -0.879, -0.228, 2.434]]
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "path.csv").write_text(
        "t,x,y,z\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows)
    )
    (tmp_path / "s.yaml").write_text(
        "base: task-space-proposed\ntrajectory:\n  paths:\n"
        "    - {body: B7, point: [0.0, 0.0, 0.6], file: data/path.csv}\n"
    )
    (from_file,) = load_scenario(str(tmp_path / "s.yaml")).task_space_paths()
    for t in np.linspace(0.0, 2.5, 26):
        for k in range(3):
            assert_allclose(
                from_file.position.EvalDerivative(t, k), task.position.EvalDerivative(t, k), rtol=0, atol=1e-12
            )
