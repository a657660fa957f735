# Robot coaching with a small energy tank (thesis sec. 4.3, end, and 4.6.1): the single
# correction of coaching-single.yaml, but the tank holds at most 0.6 J (T(0) = 0.5 J) and the
# error bound of eq. 4.24 is 0.15 m. Eq. 4.27 then allows at most
# 2 (T - delta) / (0.15^2 * 1 s) = 44 N/m/s: "apply the maximum increase possible with the
# available energy and wait for some other energy to plan another increment". The stiffness
# comes back over five 1 s intervals instead of one, and the braking damper stays on until it is
# back ("the braking damper would have been kept until the required energy would have been
# sufficient"). (The intervals follow each other at once: the joined path starts at the release
# point, so the error, and the energy the increase actually draws, stay near zero, and the tank
# stays full; eq. 4.27 plans with the worst-case error of eq. 4.24.)
name: coaching-small-tank
description: "KUKA LWR 4+: one manual correction with a small energy tank: the stiffness comes back in steps of eq. 4.27, the braking damper on until it is back."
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
    tail_time: 6.0   # s: time for the steps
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
        max_error: 0.15      # m: ||x~||_M of eq. 4.24
        interval: 1.0        # s: t_f - t_i
        tank: {min_energy: 0.1, max_energy: 0.6, initial_state: 1.0}   # J, J, sqrt(J): T(0) = 0.5 J
      braking: {damping: [10, 10, 10, 0.1, 0.1, 0.1], speed_threshold: 0.2}
  join: {epsilon: 2.0}
  join_period_ref: 0.3
  join_period: 0.01
  join_tolerance: 0.002   # m: eq. 4.30 smooths the curved retained path by about 1-2 mm
  # mm, the joined path's last sample to the retained path: there the retained path has been at
  # rest for tail_time - 0.2 s and what is left of the join decays by about 0.6 per 0.3 s, so it
  # ends far inside join_tolerance. Measured 4.12e-5-4.25e-5 mm over seeds 1-3 (the seed moves the
  # release); the limit is 2x the largest, rounded up.
  max_join_final_gap_mm: 1.0e-4
  # Tracking check: no limit here. Before anybody touches, the TCP lags the reference by the
  # drive's delay, so the runner derives the limit from it: peak reference speed x (delay + one
  # command period) + 0.1 mm (timed_error_budget.hpp; metric tracking_tcp_error_limit_mm).
