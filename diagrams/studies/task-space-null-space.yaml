# End-effector paths (docs/guides/end-effector-paths.md): the shipped path of task-space-proposed
# planned with either null space, then tracked by the proposed controller (healthy, the Section-4
# disturbance) over its 2 s path and 1 s at rest. What the reaction null space (base_attitude) saves
# in base rotation, planned and actual, and what it costs in joint motion (the planned
# sum over joints of the integral of |qdot_d|, its peak) and in torque (EC, peak |u|); the
# end-effector error shows that both are tracked. ~1 min on 2 workers.
description: "task_space null space: minimum_velocity vs base_attitude on the shipped path, 3 s"
scenario: task-space-proposed
variants:
  minimum_velocity: {trajectory.null_space: minimum_velocity}
  base_attitude: {trajectory.null_space: base_attitude}
metrics: [task_space.planned_base_attitude_change_max_rad, task_space.base_attitude_change_max_rad,
          task_space.joint_motion_rad, task_space.peak_abs_qdot_d, EC, peak_abs_u,
          task_space.planned_torque_peak, task_space.planned_torque_integral,
          task_space.ee_position_error_max_after_0_5s_m, task_space.jstar_min_singular_value, wall_time_s]
analysis: grid
