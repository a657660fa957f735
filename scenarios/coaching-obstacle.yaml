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
  replan: {shift: [0.1, 0.0, 0.0]}
  max_tracking_error_mm: 3.0
