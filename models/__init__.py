"""The free-floating 7-DOF space manipulator: URDF, plant builders, reduced dynamics."""

from ffsm.models.plant import (  # noqa: F401
    BASE_POSE0, JOINT_NAMES, N_JOINTS, Q0_JOINTS, V0_JOINTS, MODEL_URL,
    add_manipulator, initial_state, make_plant, make_nominal_plant,
    package_map_dir, set_mass_scale, state_layout,
)
from ffsm.models.dynamics import (  # noqa: F401
    ReducedDynamics, reduced_dynamics, system_momentum,
)
