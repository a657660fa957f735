# Correction phase of scenarios/cell-assembly.yaml (docs/cell-assembly.md): the UR5 tracks the
# path taught in the teaching phase (its demonstration, encoded as one pose DMP; `path` below
# gives only the lead and tail times here) stiffly; the operator grasps the gripper once, lifts
# the path by up to 5 cm and lets go; the joined path (eq. 4.30) takes the robot back while the
# stiffness comes back through the energy tank (eq. 4.27). Controller as coaching-single.yaml
# (thesis sec. 4.6 values).
name: cell-assembly-correction
description: "UR5 + gripper: one manual correction of the taught path, rejoin, stiffness back through the energy tank."
type: coaching
robot: ur5
tool: gripper
controller_rate: 1000
record_rate: 500
cell:
  seed: 1
operator:
  arm_stiffness: 600
  arm_damping: 40
coaching:
  path: {lead_time: 0.3, tail_time: 2.0}
  intent_wander: 0.003
  corrections:
    - {start: 2.6, end: 4.0, offset: [0.0, 0.0, 0.05], rise_fraction: 0.3, release_fraction: 0.3}
  controller:
    sensing:
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
    coaching:
      admittance:
        inertia: [1, 1, 1, 0.5, 0.5, 0.5]
        damping: [7, 7, 7, 0.7, 0.7, 0.7]
        axes_enabled: [1, 1, 1, 0, 0, 0]
      stiffness:
        nominal: [200, 200, 200, 20, 20, 20]
        compliant: [0, 0, 0, 0, 0, 0]
        max_error: 0.1
        interval: 1.0
      braking: {damping: [10, 10, 10, 0.1, 0.1, 0.1], speed_threshold: 0.2}
  join: {epsilon: 2.0}
  join_period_ref: 0.3
  join_period: 0.01
  join_tolerance: 0.002
