# Robot coaching around an obstacle (thesis sec. 4.6.3-4.6.4, figs. 4.8-4.9): a 3 cm sphere sits
# just beside the taught path. The operator corrects the path by hand around it (8 cm away from
# the robot's base), only where needed. Compared with the DMP obstacle-avoidance coupling term
# (Hoffmann et al. 2009, thesis ref. [51]) with the obstacle's position given: the repulsive
# term changes a longer stretch of the path. Then start and goal move 10 cm: the segmented
# DMPs keep the correction around the obstacle, a single re-encoding shifts it onto it.
name: coaching-obstacle
description: "KUKA LWR 4+: manual correction around an obstacle vs the repulsive DMP coupling term; start/goal moved 10 cm with the correction kept fixed."
type: coaching
robot: kuka_lwr4
tool: laser_pointer
controller_rate: 1000
record_rate: 500
cell:
  seed: 3
operator:
  arm_stiffness: 600
  arm_damping: 40
coaching:
  path:
    goal_offset: [0.0, 0.40, 0.0]
    wave: [0.0, 0.0, 0.0]
    waves: 0
    yaw: 0.0
    duration: 6.0
    lead_time: 0.3
    tail_time: 3.0
  # m per axis: the operator's own wander while correcting (intent_wander.hpp, as the guiding
  # population's 1-6 mm), its phases from cell.seed: each seed is another repetition by hand.
  intent_wander: 0.003
  corrections:
    - {start: 2.4, end: 4.2, offset: [0.08, 0.0, 0.0], rise_fraction: 0.3, release_fraction: 0.1}
  obstacle:
    enabled: true
    position: [-0.01, 0.20, 0.0]   # m from the TCP at home: beside the middle of the path
    radius: 0.03
    coupling: {gamma: 1000, beta: 6.366197723675814}   # Hoffmann et al. 2009
    changed_threshold: 0.005
  controller:
    sensing:
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
  join_tolerance: 0.002   # m: eq. 4.30 smooths the curved retained path by about 1-2 mm
  # mm, the joined path's last sample to the retained path: there the retained path has been at
  # rest for tail_time - 0.2 s and what is left of the join decays by about 0.6 per 0.3 s, so it
  # ends far inside join_tolerance. Measured 0.0206-0.0216 mm over seeds 1-3 (the seed moves the
  # release); the limit is 2x the largest, rounded up.
  max_join_final_gap_mm: 0.045
  replan:
    shift: [0.1, 0.0, 0.0]   # m: start and goal 10 cm away from the robot
    # mm: a correction segment is replayed as encoded (start and goal fixed), so it moves by its
    # DMP's fit error (25 basis functions per s) plus what the previous segment's end hands on
    # (5e-5 of the shift, 5 um): measured 0.122-0.161 mm over seeds 1-3; the limit is 1.5x the
    # largest, rounded up.
    max_fixed_deviation_mm: 0.25
    # Start and goal moved by the same vector translate a DMP's rollout by it, so one DMP moves
    # the correction by the shift up to its fit error (measured +0.06-0.07 mm): at least 99 %.
    min_single_fraction: 0.99
  # Tracking check: no limit here. Before anybody touches, the TCP lags the reference by the
  # drive's delay, so the runner derives the limit from it: peak reference speed x (delay + one
  # command period) + 0.1 mm (timed_error_budget.hpp; metric tracking_tcp_error_limit_mm).
