"""The blocks of the paper's Fig. 3 (Drake LeafSystems, and Drake trajectory sources for q_d and ρ)
and their parameter types."""

from ffsm.systems.baselines import ANFTSMCController, ANFTSMCParams, FTSMCController, FTSMCParams  # noqa: F401
from ffsm.systems.bound import PerformanceBound  # noqa: F401
from ffsm.systems.controller_base import JointSpaceController  # noqa: F401
from ffsm.systems.disturbance import Disturbance, Disturbance_  # noqa: F401
from ffsm.systems.params import ActuatorParams, BoundParams, DisturbanceParams, ParameterError, PPCParams, SurfaceParams  # noqa: F401
from ffsm.systems.ppc_controller import FixedTimePPCController  # noqa: F401
from ffsm.systems.registry import kinds, register, resolve_kind  # noqa: F401
from ffsm.systems.saturation import ActuatorSaturation, ActuatorSaturation_  # noqa: F401
from ffsm.systems.trajectory import DesiredTrajectory, ExponentialTrajectory, TrajectoryConfig  # noqa: F401
