# Teaching phase of scenarios/cell-assembly.yaml (docs/cell-assembly.md): the operator guides
# the UR5 by the gripper (no handle: the hand holds the tool at its centre of mass) over a short
# path in front of it, two strokes 0.30 m long; the path is recorded, the F/T sensor re-zeroed,
# and the path played back with nobody touching. As walkthrough-painting.yaml, scaled down to a
# collaborative arm's speeds (peak 1.875 x 0.30 / 1.5 = 0.375 m/s).
name: cell-assembly-teaching
description: "UR5 + gripper: teach a short path by walk-through, then play it back."
type: walkthrough
robot: ur5
tool: gripper
controller_rate: 1000
cell:
  seed: 1
  servo: {bandwidth_hz: 15, delay_cycles: 2}
  ft_sensor: {force_noise: 0.05, torque_noise: 0.002, force_drift: 0.3}
operator:
  arm_stiffness: 600
  arm_damping: 40
painting:
  panel_offset: [0.0, 0.0, 0.05]
  width: 0.30
  height: 0.10
  strokes: 2
  stroke_time: 1.5
  step_time: 0.5
  approach_time: 1.0
controller:
  sensing:
    estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
    ft_latency: 0.00082
  admittance:
    inertia: [1, 1, 1, 0.1, 0.1, 0.1]
    damping: [4, 4, 4, 0.4, 0.4, 0.4]
    axes_enabled: [1, 1, 1, 0, 0, 0]
playback: {speed_scale: 1.0}
pause_time: 1.0
