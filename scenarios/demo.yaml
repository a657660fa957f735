# tandem demo: the UR5 with the spray gun follows a Cartesian path (a Lissajous figure around
# its home pose) for 20 s, while the simulated operator grasps the handle, pushes and stiffens
# the arm. The robot is position controlled and stiff here (no admittance yet): the metrics show
# how well the cell's industrial-style servo tracks, what the F/T sensor sees, and how fast
# the simulation runs.
name: demo
description: "UR5 + spray gun: Cartesian tracking for 20 s while the simulated hand grasps and pushes."
type: cartesian_tracking
duration: 20          # s
robot: ur5
tool: spray_gun
controller_rate: 1000 # Hz: IK and set-points every 1 ms
record_rate: 500      # Hz: rows of signals.csv
cell:
  physics_dt: 0.0005  # s
  seed: 1
  servo: {bandwidth_hz: 15, motor_time_constant: 0.002, delay_cycles: 2}
  ft_sensor: {force_noise: 0.05, torque_noise: 0.002, force_drift: 0.3, drift_time_constant: 300}
  hand: {mass: 0.5, grip_stiffness: 20000, grip_damping: 150}   # the hand; the arm acts through arm_stiffness
trajectory:
  amplitude: [0.12, 0.08, 0.04]  # m, world x, y, z
  period: 8                      # s (x; y at twice the frequency)
  ramp_time: 2                   # s
operator:
  grasps: [[3, 17]]              # s: grasp at 3 s, release at 17 s
  # Arm stiffness (N/m): relaxed, co-contracting to stiff, relaxing again.
  arm_stiffness: [[0, 400], [6, 400], [9, 3000], [12, 3000], [15, 600]]
  arm_damping: [[0, 25], [9, 60], [15, 30]]   # N·s/m
  # Hand-intent offset from the handle's reference point (world frame, m): the push.
  push: [[3, 0, 0, 0], [5, 0, 0.02, 0], [8, 0.02, 0.0, -0.01], [12, -0.01, 0.0, 0.01], [16, 0, 0, 0]]
checks:
  # The application's tolerance, not a measured bound: a spray path (fan ~0.1 m wide) tolerates
  # 5 mm. Measured 0.60 mm max, 0.30 mm RMS, the same for every seed (the seed moves only the F/T
  # noise, which a position-controlled robot does not use): the drive's 2.5 ms delay at the
  # path's 0.16 m/s peak is 0.4 mm, the rest is the push against the servo. A change of that is
  # caught by the golden summaries (tests/golden), not by this check.
  max_tcp_error_mm: 5.0
