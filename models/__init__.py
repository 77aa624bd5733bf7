"""Free-floating manipulators: any model file checked and described (``robot``), plant
builders and the paper's 7-DOF arm (``plant``), the pre-pass over a model file (``parse``), a
bus with stock arms (``compose``), reduced dynamics H*, c* (``dynamics``), the generalized
Jacobian J* (``jacobian``), the model check of ``ffsm check-model`` (``check``)."""

from ffsm.models.compose import ArmSpec, BusSpec  # noqa: F401
from ffsm.models.dynamics import (  # noqa: F401
    ReducedDynamics,
    reduced_dynamics,
    system_momentum,
)
from ffsm.models.jacobian import (  # noqa: F401
    base_drift,
    base_response,
    drift_velocity,
    generalized_jacobian,
)
from ffsm.models.plant import (  # noqa: F401
    BASE_POSE0,
    MODEL_URL,
    PAPER_END_EFFECTOR,
    PAPER_N_JOINTS,
    PAPER_Q0,
    add_manipulator,
    initial_state,
    make_nominal_plant,
    make_plant,
    package_map_dir,
    set_mass_scale,
    state_layout,
)
from ffsm.models.robot import ModelSource, RobotModel, add_robot, build_plant, load_robot, model_source  # noqa: F401
