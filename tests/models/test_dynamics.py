"""Reduced dynamics (eq. 3) against Drake's own forward dynamics and against Pinocchio."""

import numpy as np
from numpy.testing import assert_allclose
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix

from ffsm.models import ReducedDynamics, initial_state, make_plant, reduced_dynamics, system_momentum
from ffsm.models.plant import package_map_dir


def random_state(rng):
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    x = np.zeros(27)
    x[:4] = quat
    x[4:7] = rng.normal(size=3)
    x[7:14] = rng.uniform(-np.pi, np.pi, 7)
    x[14:17] = 0.3 * rng.normal(size=3)
    x[17:20] = 0.5 * rng.normal(size=3)
    x[20:27] = rng.normal(size=7)
    return x


def test_H_star_symmetric_positive_definite(rng):
    plant = make_plant()
    rd = ReducedDynamics(plant)
    for _ in range(20):
        H, _ = rd(random_state(rng))
        assert_allclose(H, H.T, atol=1e-12)
        assert np.linalg.eigvalsh(H).min() > 1e-3


def test_joint_accelerations_match_full_forward_dynamics(rng):
    plant = make_plant()
    ctx = plant.CreateDefaultContext()
    for _ in range(20):
        x = random_state(rng)
        tau = rng.normal(scale=5.0, size=7)
        plant.SetPositionsAndVelocities(ctx, x)
        plant.get_actuation_input_port().FixValue(ctx, tau)
        H, c = reduced_dynamics(plant, ctx)
        qdd = np.linalg.solve(H, tau - c)
        vdot = plant.EvalTimeDerivatives(ctx).CopyToVector()[14:]
        assert_allclose(qdd, vdot[6:], atol=1e-10, rtol=1e-10)


def pinocchio_state(x):
    """Drake [qw qx qy qz x y z q; w_W v_W dq] -> Pinocchio [x y z qx qy qz qw q; v_B w_B dq]."""
    R = RotationMatrix(Quaternion(x[:4] / np.linalg.norm(x[:4]))).matrix()
    q = np.concatenate([x[4:7], x[1:4], x[:1], x[7:14]])
    v = np.concatenate([R.T @ x[17:20], R.T @ x[14:17], x[20:27]])
    return q, v


def test_cross_check_with_pinocchio(rng):
    import pinocchio  # `pip install pin`; required by the test extra, a missing one fails

    model = pinocchio.buildModelFromUrdf(
        str(package_map_dir() / "space_manipulator.urdf"), pinocchio.JointModelFreeFlyer()
    )
    model.gravity.linear = np.zeros(3)
    data = model.createData()
    assert model.nq == 14 and model.nv == 13
    plant = make_plant()
    rd = ReducedDynamics(plant)
    ctx = plant.CreateDefaultContext()
    for _ in range(10):
        x = random_state(rng)
        tau = rng.normal(scale=5.0, size=7)
        H, c = rd(x)
        qp, vp = pinocchio_state(x)
        M = pinocchio.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        Hp = M[6:, 6:] - M[:6, 6:].T @ np.linalg.solve(M[:6, :6], M[:6, 6:])
        assert_allclose(H, Hp, atol=1e-9, rtol=1e-9)
        a = pinocchio.aba(model, data, qp, vp, np.concatenate([np.zeros(6), tau]))
        assert_allclose(np.linalg.solve(H, tau - c), a[6:], atol=1e-9, rtol=1e-9)
        # and Drake's own forward dynamics agrees too
        plant.SetPositionsAndVelocities(ctx, x)
        plant.get_actuation_input_port().FixValue(ctx, tau)
        assert_allclose(plant.EvalTimeDerivatives(ctx).CopyToVector()[20:], a[6:], atol=1e-9)


def _momentum_drift(accuracy):
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

    plant = make_plant()
    sim = Simulator(plant)
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta3", accuracy=accuracy, max_step_size=0.01), sim)
    ctx = sim.get_mutable_context()
    plant.SetPositionsAndVelocities(ctx, initial_state())
    plant.get_actuation_input_port().FixValue(ctx, np.array([0.3, -0.2, 0.15, 0.1, -0.1, 0.05, 0.02]))
    L0, P0, c0 = system_momentum(plant, ctx)
    sim.AdvanceTo(2.0)
    L, P, c = system_momentum(plant, ctx)
    moved = np.abs(plant.GetPositions(ctx)[7:] - initial_state()[7:14]).max()
    return np.linalg.norm(L - L0), np.linalg.norm(P - P0), np.linalg.norm(c - c0), moved


def test_momentum_and_centre_of_mass_conserved():
    """Joint torques are internal: from rest, total momentum stays 0 and the CoM stays put.
    runge_kutta3 at accuracy 1e-6 (max step 10 ms): both momenta < 1e-8 (SI), CoM < 1e-10 m;
    the drift shrinks at accuracy 1e-9."""
    dL, dP, dc, moved = _momentum_drift(1e-6)
    assert moved > 0.5  # the arm really moved (rad)
    assert dL < 1e-8 and dP < 1e-8 and dc < 1e-10
    dL2, dP2, dc2, _ = _momentum_drift(1e-9)
    assert dL2 + dP2 < dL + dP


def test_non_finite_state_gives_nan_not_abort():
    """Drake aborts the process on a non-finite state in SetPositionsAndVelocities; the
    controller's model returns NaN instead so the integrator can reject the trial stage."""
    rd = ReducedDynamics(make_plant())
    x = initial_state()
    x[20] = np.inf
    H, c = rd(x)
    assert np.all(np.isnan(H)) and np.all(np.isnan(c))


def test_nominal_model_is_the_plant_at_90_percent_masses(rng):
    """The controller's H0, c0 (ReducedDynamics on the nominal plant it holds, as built for a
    shipped scenario) equal Pinocchio's reduced dynamics of the URDF with every mass × 0.9
    about the same centre of mass and with the same central inertia, and differ from the
    true plant's H*, c* (and from the wrong reading that scales the inertia with the mass)."""
    from section4 import pinocchio_model, pinocchio_reduced

    from ffsm.diagrams import build_diagram, load_scenario

    _, handles = build_diagram(load_scenario("healthy-proposed"))
    controller = handles.controller
    true = ReducedDynamics(make_plant())
    at_90, at_100 = pinocchio_model(0.9), pinocchio_model(1.0)
    scaled_inertia = pinocchio_model(0.9, inertia_scale=0.9)
    for _ in range(5):
        x = random_state(rng)
        H0, c0 = controller.nominal_dynamics(x)
        Hp, cp = pinocchio_reduced(at_90, x)
        assert_allclose(H0, Hp, rtol=1e-9, atol=1e-9)
        assert_allclose(c0, cp, rtol=1e-9, atol=1e-9)
        H, c = true(x)
        assert_allclose(H, pinocchio_reduced(at_100, x)[0], rtol=1e-9, atol=1e-9)
        assert np.abs(H0 - H).max() > 1e-3 * np.abs(H).max()  # the controller's model is not the plant
        assert np.abs(c0 - c).max() > 1e-3 * np.abs(c).max()
        H_wrong = pinocchio_reduced(scaled_inertia, x)[0]
        assert np.abs(H_wrong - H0).max() > 1e-3 * np.abs(H0).max()
    # and the scenario's nominal_mass_scale reaches the controller
    _, h2 = build_diagram(load_scenario("healthy-proposed", {"model.nominal_mass_scale": 1.0}))
    x = random_state(rng)
    assert_allclose(h2.controller.nominal_dynamics(x)[0], true(x)[0], rtol=1e-12)
