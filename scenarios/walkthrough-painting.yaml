# Walk-through programming with the real tool (thesis ch. 2): the simulated painter grasps the
# handle of the 2 kg spray gun on the GA-2000-class painting robot and guides it over a panel in
# four horizontal strokes (spray on) at painting speed (about 2 m/s peak), then lets go. The cell
# rests, the F/T sensor is re-zeroed with the tool attached (eq. 2.7), and the robot plays the
# taught path back with nobody touching it. Metrics: how well the robot followed the hand, how
# well playback reproduces the taught path, and the contact-force residual of the dynamic tool
# compensation (eq. 2.3-2.8) against the static-only one.
name: walkthrough-painting
description: "GA-2000-class robot + spray gun: teach a painting path by hand at up to 2 m/s, then play it back."
type: walkthrough
robot: ga2000
tool: spray_gun
controller_rate: 1000   # Hz
cell:
  seed: 1
  servo: {bandwidth_hz: 15, delay_cycles: 2}
  ft_sensor: {force_noise: 0.05, torque_noise: 0.002, force_drift: 0.3}
operator:
  arm_stiffness: 600    # N/m: a painter's relaxed, guiding arm
  arm_damping: 40       # N·s/m
painting:
  panel_offset: [0.0, 0.0, 0.1]  # m from the start TCP (world): the panel is in front of the gun
  width: 1.2             # m per stroke
  height: 0.45           # m from the first stroke to the last
  strokes: 4
  stroke_time: 1.1       # s per stroke: peak speed 1.875 * 1.2 / 1.1 = 2.05 m/s
  step_time: 0.5
  approach_time: 1.5
controller:
  sensing:
    # The cell's encoders are exact, so the pose filter can run at a high bandwidth; on a real
    # robot, set position/orientation_noise to the encoders' and lower the densities (docs/estimation.md).
    estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
    ft_latency: 0.00082   # s: one physics step + the sensor's 500 Hz low-pass
  admittance:
    inertia: [1, 1, 1, 0.1, 0.1, 0.1]   # kg, kg·m² (thesis sec. 3.5)
    damping: [4, 4, 4, 0.4, 0.4, 0.4]   # N·s/m, N·m·s/rad
    axes_enabled: [1, 1, 1, 0, 0, 0]    # translation only: the gun stays square to the panel
playback: {speed_scale: 1.0}
pause_time: 1.0          # s: rest, re-zero, then play back
checks:
  # Path error RMS of the playback from the taught path: the painter's tolerance (the spray fan
  # is ~0.1 m wide, a painting robot's path repeatability ~0.5-1 mm), not a measured bound.
  # Measured 0.030 mm in-process and 0.05 mm through RSI (docs/rsi.md, whose test bounds the
  # difference to 0.1 mm); the timed error has its own limit from the drive delay
  # (playback_timed_error_limit_mm in the summary).
  max_playback_error_mm: 1.0
  max_residual_force_rms: 1.0
  max_residual_force_peak: 3.0
