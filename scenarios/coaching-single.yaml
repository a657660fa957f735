# Robot coaching, single correction (thesis ch. 4, sec. 4.6.1, figs. 4.4-4.6): the KUKA LWR 4+
# with the laser-pointer handle tracks a taught path (encoded as a pose DMP) stiffly,
# K_d = 200 N/m. The simulated operator grasps the handle and lifts the path by up to 8 cm,
# faster than X = 0.2 m/s (braking damper on), and lets go 30 % of the way back. The state
# machine on the F/T signal drops the stiffness to zero at the grasp; at the release the
# corresponding point on the old path is found, the joined path (eq. 4.30, eps = 2 at the
# thesis's 0.3 s spacing) takes the robot from the release point back to it while the
# stiffness comes back through the energy tank (eq. 4.27). The executed path is then segmented
# into DMPs and replanned with start and goal moved 10 cm: the correction stays where it was
# made (fig. 4.8), unlike a single-DMP re-encoding.
name: coaching-single
description: "KUKA LWR 4+: one manual correction of a taught path (lift 8 cm), rejoin, stiffness back through the energy tank; start/goal moved 10 cm."
type: coaching
robot: kuka_lwr4
tool: laser_pointer
controller_rate: 1000
record_rate: 500
cell:
  seed: 1
operator:
  arm_stiffness: 600   # N/m: a relaxed, guiding arm
  arm_damping: 40      # N·s/m
coaching:
  path:
    goal_offset: [0.0, 0.35, 0.0]   # m: a lateral sweep in front of the robot
    wave: [0.05, 0.0, 0.0]          # m: one S-bend towards and away from the robot
    waves: 1
    yaw: 0.3                         # rad about z from start to goal (pose DMP)
    duration: 5.0
    lead_time: 0.3
    tail_time: 3.0
  # m per axis: the operator's own wander while correcting (intent_wander.hpp, as the guiding
  # population's 1-6 mm), its phases from cell.seed: each seed is another repetition by hand.
  intent_wander: 0.003
  corrections:
    - {start: 1.6, end: 3.1, offset: [0.0, 0.0, 0.08], rise_fraction: 0.3, release_fraction: 0.3}
  controller:
    sensing:
      # Exact encoders in the cell: a high-bandwidth pose filter (as the guiding scenarios).
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
    coaching:
      admittance:
        inertia: [1, 1, 1, 0.5, 0.5, 0.5]   # kg, kg·m² (thesis sec. 4.6)
        damping: [7, 7, 7, 0.7, 0.7, 0.7]   # N·s/m, N·m·s/rad
        axes_enabled: [1, 1, 1, 0, 0, 0]    # the hand moves the handle; the orientation follows the taught one
      stiffness:
        nominal: [200, 200, 200, 20, 20, 20]  # N/m, N·m/rad
        compliant: [0, 0, 0, 0, 0, 0]
        max_error: 0.1       # m: ||x~||_M of eq. 4.24
        interval: 1.0        # s: t_f - t_i
      braking: {damping: [10, 10, 10, 0.1, 0.1, 0.1], speed_threshold: 0.2}
  join: {epsilon: 2.0}
  join_period_ref: 0.3
  join_period: 0.01
  join_tolerance: 0.002   # m: eq. 4.30 smooths the curved retained path by about 1-2 mm
  # mm, the joined path's last sample to the retained path: there the retained path has been at
  # rest for tail_time - 0.2 s and what is left of the join decays by about 0.6 per 0.3 s, so it
  # ends far inside join_tolerance. Measured 0.0278-0.0285 mm over seeds 1-3 (the seed moves the
  # release); the limit is 2x the largest, rounded up.
  max_join_final_gap_mm: 0.06
  replan:
    shift: [0.0, 0.0, 0.1]   # m: start and goal 10 cm higher
    # mm: a correction segment is replayed as encoded (start and goal fixed), so it moves by its
    # DMP's fit error (25 basis functions per s) plus what the previous segment's end hands on
    # (5e-5 of the shift, 5 um): measured 0.127-0.134 mm over seeds 1-3; the limit is 1.5x the
    # largest, rounded up.
    max_fixed_deviation_mm: 0.2
    # Start and goal moved by the same vector translate a DMP's rollout by it, so one DMP moves
    # the correction by the shift up to its fit error (measured +0.06-0.07 mm): at least 99 %.
    min_single_fraction: 0.99
  # Tracking check: no limit here. Before anybody touches, the TCP lags the reference by the
  # drive's delay, so the runner derives the limit from it: peak reference speed x (delay + one
  # command period) + 0.1 mm (timed_error_budget.hpp; metric tracking_tcp_error_limit_mm).
