"""One builder from a scenario to the closed-loop Diagram of the paper's Fig. 3.

    trajectory ─┐                         disturbance ─┐
    bound ──────┼─> controller ─u_c─> saturation ─u─> (+) ─> plant ─x─┐
    plant x ────┘      ^ delta_c ─────────┘                            │
                       └───────────────────────────────────────────────┘
"""

import dataclasses as dc

import numpy as np

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, LogVectorOutput

from ffsm.models.plant import make_nominal_plant, make_plant
from ffsm.systems.bound import PerformanceBound
from ffsm.systems.controller_base import JointSpaceController
from ffsm.systems.disturbance import Disturbance
from ffsm.systems.params import ParameterError
from ffsm.systems.registry import construct, resolve_kind
from ffsm.systems.saturation import ActuatorSaturation
from ffsm.systems.trajectory import DesiredTrajectory


@dc.dataclass
class Handles:
    """Named systems of a built diagram; ``loggers`` maps a log name to its VectorLogSink."""
    plant: object
    controller: JointSpaceController
    trajectory: object
    bound: object
    saturation: object
    disturbance: object
    loggers: dict


def _load_model(url: str, mass_scale: float):
    try:
        plant = make_plant(url)
        nominal = make_nominal_plant(mass_scale, url)
    except ParameterError:  # already names its field (e.g. a model without 7 joints)
        raise
    except Exception as err:  # missing file, malformed URDF, unknown package
        raise ParameterError("model.url", f"cannot load the URDF: {str(err).strip().splitlines()[0]}", url) from None
    return plant, nominal


def build_diagram(scenario) -> tuple[Diagram, Handles]:
    """Builds the closed loop; returns the diagram and its named handles."""
    builder = DiagramBuilder()
    plant, nominal = _load_model(scenario.model.url, scenario.model.nominal_mass_scale)
    builder.AddNamedSystem("plant", plant)
    kind = resolve_kind(scenario.controller.kind)   # a shipped kind, an entry point or an import path
    controller = builder.AddSystem(construct(kind, scenario.controller_params(kind), nominal=nominal,
                                             sample_period=scenario.controller.sample_period,
                                             compute_delay=scenario.controller.compute_delay))
    traj = builder.AddNamedSystem("trajectory", DesiredTrajectory(scenario.trajectory))
    bound = builder.AddNamedSystem("bound", PerformanceBound(scenario.bound))
    sat = builder.AddNamedSystem("saturation", ActuatorSaturation(scenario.actuators.u_max))
    dist = builder.AddNamedSystem("disturbance", Disturbance(scenario.disturbance))
    adder = builder.AddNamedSystem("u_plus_d", Adder(2, 7))

    builder.Connect(plant.get_state_output_port(), controller.GetInputPort("x"))
    for name in ("q_d", "qdot_d", "qddot_d"):
        builder.Connect(traj.GetOutputPort(name), controller.GetInputPort(name))
    builder.Connect(bound.GetOutputPort("rho"), controller.GetInputPort("rho"))
    builder.Connect(controller.GetOutputPort("u_c"), sat.GetInputPort("u_c"))
    builder.Connect(sat.GetOutputPort("delta_c"), controller.GetInputPort("delta_c"))
    builder.Connect(sat.GetOutputPort("u"), adder.get_input_port(0))
    builder.Connect(dist.GetOutputPort("d"), adder.get_input_port(1))
    builder.Connect(adder.get_output_port(), plant.get_actuation_input_port())

    period = scenario.log_period
    ports = {"x": plant.get_state_output_port(), "qd": traj.GetOutputPort("q_d"),
             "dqd": traj.GetOutputPort("qdot_d"), "ddqd": traj.GetOutputPort("qddot_d"),
             "rho": bound.GetOutputPort("rho"), "u": sat.GetOutputPort("u"),
             "delta_c": sat.GetOutputPort("delta_c"), "d": dist.GetOutputPort("d")}
    loggers = {}
    for name, port in ports.items():
        logger = LogVectorOutput(port, builder, period)
        logger.set_name(f"log_{name}")
        loggers[name] = logger
    # the controller's outputs (all but bound_crossed, derivable from z and checked by the
    # monitor every step) through one stacked port and one logger: one Python call per
    # sample instead of one per output
    logger = LogVectorOutput(controller.GetOutputPort("log"), builder, period)
    logger.set_name("log_controller")
    loggers["controller"] = logger
    diagram = builder.Build()
    diagram.set_name(scenario.name)
    return diagram, Handles(plant, controller, traj, bound, sat, dist, loggers)


def collect_logs(handles: Handles, root) -> dict:
    """The logged signals of a run by name (``t`` and each log; the controller's stacked log
    split into its outputs), cut to the shortest log."""
    logs = {}
    for name, logger in handles.loggers.items():
        log = logger.FindLog(root)
        if "t" not in logs:
            logs["t"] = np.array(log.sample_times())
        data = np.array(log.data()).T
        if name == "controller":
            for key, sl in handles.controller.log_layout.items():   # no name taken twice: RESERVED_OUTPUTS
                logs[key] = data[:, sl]
        else:
            logs[name] = data
    n = min(len(v) for v in logs.values())
    return {k: v[:n] for k, v in logs.items()}
