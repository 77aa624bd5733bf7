"""One builder from a scenario to the closed-loop Diagram of the paper's Fig. 3.

    trajectory ─┐                         disturbance ─┐
    bound ──────┼─> controller ─u_c─> saturation ─u─> (+) ─> plant ─x─┐
    plant x ────┘      ^ delta_c ─────────┘                            │
                       └───────────────────────────────────────────────┘

Every signal between the blocks is in joint order (Drake's velocity order, n entries). A model
whose actuators are declared in another order gets a ``MatrixGain`` from joint torques to its
actuation input (``RobotModel.actuation_from_joints``) between the sum and the plant.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, LogVectorOutput, MatrixGain, Multiplexer

from ffsm.models.plant import set_mass_scale
from ffsm.models.robot import build_plant
from ffsm.systems.bound import PerformanceBound
from ffsm.systems.controller_base import JointSpaceController
from ffsm.systems.disturbance import Disturbance
from ffsm.systems.registry import construct, resolve_kind
from ffsm.systems.saturation import ActuatorSaturation
from ffsm.systems.task_space import plan_task_space
from ffsm.systems.trajectory import DesiredTrajectory


@dc.dataclass
class Handles:
    """Named systems of a built diagram; ``logger`` is the one VectorLogSink, its rows by log
    name in ``log_rows`` (see ``build_diagram``)."""

    plant: object
    controller: JointSpaceController
    trajectory: object
    bound: object
    saturation: object
    disturbance: object
    logger: object
    log_rows: dict
    robot: object = None  # the model's RobotModel (joints, bodies, actuators)
    plan: object = None  # a task_space trajectory's Plan (ffsm.systems.task_space), else None


def _load_model(source, mass_scale: float):
    """(plant, its RobotModel, (nominal plant, its context with the masses scaled)) of a
    ``ModelSource``."""
    plant, robot = build_plant(source=source)
    nominal_plant, _ = build_plant(source=source)
    context = nominal_plant.CreateDefaultContext()
    set_mass_scale(nominal_plant, context, mass_scale, robot)
    return plant, robot, (nominal_plant, context)


def build_diagram(scenario) -> tuple[Diagram, Handles]:
    """Builds the closed loop of the paper's Fig. 3 for ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        A validated scenario (``load_scenario``).

    Returns
    -------
    diagram : pydrake.systems.framework.Diagram
        The plant, trajectory, bound, disturbance, saturation and controller, with the logger.
    handles : Handles
        The named systems (``plant``, ``controller``, ``logger``, ``robot``, a task_space
        trajectory's ``plan``, …), to read
        ports and contexts; ``collect_logs(handles, root_context)`` gives the logs after a run.
    """
    builder = DiagramBuilder()
    plant, robot, nominal = _load_model(scenario.model.source(), scenario.model.nominal_mass_scale)
    n = robot.n
    builder.AddNamedSystem("plant", plant)
    kind = resolve_kind(scenario.controller.kind)  # a shipped kind, an entry point or an import path
    controller = builder.AddSystem(
        construct(
            kind,
            scenario.controller_params(kind),
            nominal=nominal,
            sample_period=scenario.controller.sample_period,
            compute_delay=scenario.controller.compute_delay,
            **({"adaptation": scenario.controller.adaptation} if scenario.controller.adaptation is not None else {}),
            # only where the robot's names are not the plant's (a kind of ffsm 0.2 takes no such argument)
            **(
                {"joint_names": list(robot.joint_names)}
                if any(j.local and j.local != j.name for j in robot.joints)
                else {}
            ),
        )
    )
    plan = None
    if scenario.trajectory.kind == "task_space":  # planned before the run; its q_d feeds the same ports
        plan = plan_task_space(
            scenario.trajectory,
            plant,
            robot,
            scenario.initial_state(),
            float(scenario.simulator_config.start_time),
            scenario.horizon,
        )
        traj = builder.AddNamedSystem("trajectory", DesiredTrajectory(trajectory=plan.joints, n=n))
    else:
        traj = builder.AddNamedSystem("trajectory", DesiredTrajectory(scenario.trajectory, n=n))
    bound = builder.AddNamedSystem("bound", PerformanceBound(scenario.bound, n))
    sat = builder.AddNamedSystem("saturation", ActuatorSaturation(scenario.actuators.u_max, n=n))
    dist = builder.AddNamedSystem("disturbance", Disturbance(scenario.disturbance, n=n))
    adder = builder.AddNamedSystem("u_plus_d", Adder(2, n))

    builder.Connect(plant.get_state_output_port(), controller.GetInputPort("x"))
    for name in ("q_d", "qdot_d", "qddot_d"):
        builder.Connect(traj.GetOutputPort(name), controller.GetInputPort(name))
    builder.Connect(bound.GetOutputPort("rho"), controller.GetInputPort("rho"))
    builder.Connect(controller.GetOutputPort("u_c"), sat.GetInputPort("u_c"))
    builder.Connect(sat.GetOutputPort("delta_c"), controller.GetInputPort("delta_c"))
    builder.Connect(sat.GetOutputPort("u"), adder.get_input_port(0))
    builder.Connect(dist.GetOutputPort("d"), adder.get_input_port(1))
    if robot.identity_actuation:
        builder.Connect(adder.get_output_port(), plant.get_actuation_input_port())
    else:  # joint order -> the model's actuator order
        to_actuators = builder.AddNamedSystem("joints_to_actuators", MatrixGain(robot.actuation_from_joints()))
        builder.Connect(adder.get_output_port(), to_actuators.get_input_port())
        builder.Connect(to_actuators.get_output_port(), plant.get_actuation_input_port())

    # One logger: the logged signals stacked by a Multiplexer (one publish per log sample, in
    # C++). delta_c and d are not logged but rebuilt after the run by the blocks' own rules
    # (collect_logs): by eq. (10) from the logged u_c, and d(t) at the logged times, the same
    # numbers as the ports (no Python call per log sample). The controller's outputs (all but
    # bound_crossed, derivable from z and checked by the monitor) come through its one stacked
    # ``log`` port.
    ports = {
        "x": plant.get_state_output_port(),
        "qd": traj.GetOutputPort("q_d"),
        "dqd": traj.GetOutputPort("qdot_d"),
        "ddqd": traj.GetOutputPort("qddot_d"),
        "rho": bound.GetOutputPort("rho"),
        "u": sat.GetOutputPort("u"),
        "controller": controller.GetOutputPort("log"),
    }
    mux = builder.AddNamedSystem("logged_signals", Multiplexer([port.size() for port in ports.values()]))
    rows, start = {}, 0
    for i, (name, port) in enumerate(ports.items()):
        builder.Connect(port, mux.get_input_port(i))
        rows[name] = slice(start, start + port.size())
        start += port.size()
    logger = LogVectorOutput(mux.get_output_port(), builder, scenario.log_period)
    logger.set_name("log")
    diagram = builder.Build()
    diagram.set_name(scenario.name)
    return diagram, Handles(plant, controller, traj, bound, sat, dist, logger, rows, robot, plan)


def collect_logs(handles: Handles, root) -> dict:
    """The logged signals of a run by name: ``t``, the plant's and the sources' signals, ``u``,
    ``delta_c`` and ``d`` (rebuilt: ``build_diagram``), then the controller's outputs (its
    stacked log split; sampled, e1 and z rebuilt from the logged x, q_d and ρ). Each is
    time-major."""
    log = handles.logger.FindLog(root)
    data = log.data()  # (rows, samples)
    rows = handles.log_rows

    def signal(name):  # time-major and C-contiguous, as a logger of its own gives it
        return np.array(data[rows[name]].T, order="C")

    logs = {"t": np.array(log.sample_times())}
    for name in ("x", "qd", "dqd", "ddqd", "rho", "u"):
        logs[name] = signal(name)
    ctrl = handles.controller
    outputs = signal("controller")
    logs["delta_c"] = handles.saturation.delta_c(outputs[:, ctrl.log_layout["u_c"]])
    logs["d"] = handles.disturbance.values(logs["t"])
    live = {} if ctrl.sampled is None else ctrl.sampled.live_log(logs["x"], logs["qd"], logs["rho"])
    for key in ctrl.OUTPUTS:  # no name taken twice: RESERVED_OUTPUTS
        if key in ctrl.log_layout:
            logs[key] = outputs[:, ctrl.log_layout[key]]
        elif key in live:
            logs[key] = live[key]
    return logs
