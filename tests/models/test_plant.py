"""The parsed plant against Table 1 (numbers typed from the paper, not from the URDF)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.models import BASE_POSE0, PAPER_Q0, initial_state, make_nominal_plant, make_plant, state_layout

# Table 1 as reconstructed in models/README.md: mass, a_i (joint i -> CoM_i, link frame),
# principal inertias (Ixx, Iyy, Izz) about the CoM; all products of inertia are zero.
TABLE1 = {
    "B0": (100.0, (0, 0, 0), (2000, 2000, 2000)),
    "B1": (4.25, (0, 0, 0.3), (0.05, 1.28, 1.28)),
    "B2": (7.0, (0, 0.25, 0.25), (0.09, 1.46, 1.46)),
    "B3": (7.0, (0, 0.25, 0.25), (0.09, 1.46, 1.46)),
    "B4": (4.25, (0, 0, -0.25), (0.05, 0.89, 0.89)),
    "B5": (4.25, (0, 0, 0.25), (0.05, 0.89, 0.89)),
    "B6": (4.25, (0, 0, 0.25), (0.05, 0.89, 0.89)),
    "B7": (4.25, (0, 0, 0.3), (1.28, 1.28, 0.05)),
}
NOMINAL_MASSES = [90, 3.825, 6.3, 6.3, 3.825, 3.825, 3.825, 3.825]  # Section 4
# joint i+1 in link i's frame = a_i + b_i (b_0 = (0, 0, 0.6) from the base CoM)
JOINT_OFFSETS = [(0, 0, 0.6), (0, 0, 0.6), (0, 0.5, 0.5), (0, 0.5, 0.5), (0, 0, -0.5), (0, 0, 0.5), (0, 0, 0.5)]


def central(plant, context, name):
    body = plant.GetBodyByName(name)
    M = body.CalcSpatialInertiaInBodyFrame(context)
    com = M.get_com()
    I = M.Shift(com).CalcRotationalInertia().CopyToFullMatrix3()
    return M.get_mass(), com, I


@pytest.mark.parametrize("name", list(TABLE1))
def test_body_matches_table1(name):
    plant = make_plant()
    ctx = plant.CreateDefaultContext()
    mass, com, inertia = TABLE1[name]
    m, c, I = central(plant, ctx, name)
    assert m == pytest.approx(mass, rel=1e-12)
    assert_allclose(c, com, atol=1e-12)
    assert_allclose(I, np.diag(inertia), atol=1e-12)


def test_joint_offsets_and_floating_base():
    plant = make_plant()
    assert plant.GetBodyByName("B0").is_floating_base_body()
    assert plant.num_positions() == 14 and plant.num_velocities() == 13 and plant.num_actuators() == 7
    for i, offset in enumerate(JOINT_OFFSETS, start=1):
        joint = plant.GetJointByName(f"J{i}")
        assert_allclose(joint.frame_on_parent().GetFixedPoseInBodyFrame().translation(), offset, atol=1e-12)
        assert_allclose(joint.frame_on_child().GetFixedPoseInBodyFrame().translation(), 0, atol=1e-12)
    assert plant.gravity_field().gravity_vector().tolist() == [0.0, 0.0, 0.0]


def test_nominal_model_scales_masses_only():
    true = make_plant()
    tctx = true.CreateDefaultContext()
    nominal, nctx = make_nominal_plant(0.9)
    for name, expected in zip(TABLE1, NOMINAL_MASSES):
        m_n, c_n, I_n = central(nominal, nctx, name)
        m_t, c_t, I_t = central(true, tctx, name)
        assert m_n == pytest.approx(expected, rel=1e-12)
        assert m_n == pytest.approx(0.9 * m_t, rel=1e-12)
        assert_allclose(c_n, c_t, atol=1e-14)
        assert_allclose(I_n, I_t, atol=1e-12)


def test_effort_limits_removed_1000_Nm_applied():
    """A 1000 N·m command (URDF effort limit 1000 would not cut it; a smaller limit would)
    gives the same accelerations as 1000 N·m applied as a generalized force."""
    plant = make_plant()
    for i in range(plant.num_actuators()):
        assert not np.isfinite(plant.get_joint_actuator(plant.GetJointActuatorIndices()[i]).effort_limit())
    a = plant.CreateDefaultContext()
    b = plant.CreateDefaultContext()
    x = initial_state()
    for c in (a, b):
        plant.SetPositionsAndVelocities(c, x)
    u = np.array([1000.0, -1000, 1000, -1000, 1000, -1000, 1000]) * 1.5
    plant.get_actuation_input_port().FixValue(a, u)
    plant.get_actuation_input_port().FixValue(b, np.zeros(7))
    plant.get_applied_generalized_force_input_port().FixValue(b, np.concatenate([np.zeros(6), u]))
    da = plant.EvalTimeDerivatives(a).CopyToVector()
    db = plant.EvalTimeDerivatives(b).CopyToVector()
    assert np.abs(da[14 + 6 :]).max() > 100  # the command really acts
    assert_allclose(da, db, rtol=1e-12, atol=1e-9)


def test_initial_state_constants():
    x = initial_state()
    assert_allclose(x[:7], [1, 0, 0, 0, 0, 0, 0])
    assert_allclose(BASE_POSE0, [1, 0, 0, 0, 0, 0, 0])
    assert_allclose(x[7:14], [0, np.pi / 3, 0, np.pi / 4, np.pi / 4, 0, np.pi / 6])
    assert_allclose(PAPER_Q0, x[7:14])
    assert_allclose(x[14:], 0)
    assert len(state_layout()) == 27 and state_layout()[7] == "q_J1" and state_layout()[20] == "qdot_J1"


def test_model_loads_through_package_url():
    """MODEL_URL names the package that models/package.xml declares; Drake's package map,
    populated from that folder alone, resolves it; the plant loaded through the URL equals
    the URDF parsed by file path (same mass matrix at a random state); and a URL naming a
    missing file or an unknown package fails to load."""
    import xml.etree.ElementTree as ET

    from pydrake.multibody.parsing import PackageMap, Parser
    from pydrake.multibody.plant import MultibodyPlant

    from ffsm.models import MODEL_URL
    from ffsm.models.plant import package_map_dir

    folder = package_map_dir()
    name = ET.parse(folder / "package.xml").getroot().findtext("name")
    assert MODEL_URL == f"package://{name}/space_manipulator.urdf"
    packages = PackageMap.MakeEmpty()
    packages.PopulateFromFolder(str(folder))
    assert packages.GetPath(name).rstrip("/") == str(folder)
    by_url = make_plant(MODEL_URL)
    by_path = MultibodyPlant(time_step=0.0)
    Parser(by_path).AddModels(str(folder / "space_manipulator.urdf"))
    by_path.mutable_gravity_field().set_gravity_vector(np.zeros(3))
    by_path.Finalize()
    x = initial_state(np.array([0.3, -1.1, 0.7, 2.0, -0.4, 1.3, 0.9]), np.linspace(-1, 1, 7))
    contexts = []
    for plant in (by_url, by_path):
        ctx = plant.CreateDefaultContext()
        plant.SetPositionsAndVelocities(ctx, x)
        contexts.append(plant.CalcMassMatrix(ctx))
    assert_allclose(contexts[0], contexts[1], rtol=1e-14, atol=1e-12)
    assert np.abs(contexts[0]).max() > 100  # the base mass is in there
    for bad in ("package://ffsm_models/missing.urdf", "package://no_such_package/space_manipulator.urdf"):
        with pytest.raises(Exception):
            make_plant(bad)
