# Robot coaching, multiple corrections in different planes (thesis sec. 4.6.2, fig. 4.7): the
# first correction pushes the path 7 cm towards the robot's base side in the horizontal (x-y)
# plane, the second lifts it 7 cm in the vertical (y-z) plane. Each time the stiffness drops
# at the grasp and comes back after the release; the modified path keeps both corrections.
name: coaching-multiple
description: "KUKA LWR 4+: two manual corrections in different planes (x-y, then y-z), each rejoined; modified path recorded and re-encoded."
type: coaching
robot: kuka_lwr4
tool: laser_pointer
controller_rate: 1000
record_rate: 500
cell:
  seed: 2
operator:
  arm_stiffness: 600
  arm_damping: 40
coaching:
  path:
    goal_offset: [0.0, 0.45, 0.0]
    wave: [0.04, 0.0, 0.0]
    waves: 1
    yaw: 0.3
    duration: 7.0
    lead_time: 0.3
    tail_time: 3.0
  # m per axis: the operator's own wander while correcting (intent_wander.hpp, as the guiding
  # population's 1-6 mm), its phases from cell.seed: each seed is another repetition by hand.
  intent_wander: 0.003
  corrections:
    - {start: 1.9, end: 3.0, offset: [-0.07, 0.0, 0.0], rise_fraction: 0.3, release_fraction: 0.3}
    - {start: 4.9, end: 6.0, offset: [0.0, 0.0, 0.07], rise_fraction: 0.3, release_fraction: 0.3}
  controller:
    sensing:
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
  join_tolerance: 0.002   # m: eq. 4.30 smooths the curved retained path by about 1-2 mm
  # mm, the joined path's last sample to the retained path: there the retained path has been at
  # rest for tail_time - 0.2 s and what is left of the join decays by about 0.6 per 0.3 s, so it
  # ends far inside join_tolerance. Measured 0.00993 mm over seeds 1-3 (to 3 digits for each;
  # the seed moves the releases); the limit is 2x that.
  max_join_final_gap_mm: 0.02
  # Tracking check: no limit here. Before anybody touches, the TCP lags the reference by the
  # drive's delay, so the runner derives the limit from it: peak reference speed x (delay + one
  # command period) + 0.1 mm (timed_error_budget.hpp; metric tracking_tcp_error_limit_mm).
