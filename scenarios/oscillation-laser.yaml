# Precision task of thesis sec. 3.5.1 on the KUKA LWR 4+ with the laser-pointer handle: the
# operator grabs the handle firmly, brings it fast (0.8 s) to a path drawn on a sphere, then
# follows the path with the laser dot to its end and back, relaxed. Translational admittance
# (the dot is the TCP projected radially onto the sphere), control mode 1 of the thesis: the
# passive adaptation with the tuned threshold. `tandem study oscillations` runs this task for a
# population of operators and the three control modes.
name: oscillation-laser
description: "Laser tracking on a sphere (thesis sec. 3.5.1), KUKA LWR 4+, mode 1 (passive adaptation, tuned threshold)."
type: guiding
robot: kuka_lwr4
tool: laser_pointer
duration: 30
cell:
  seed: 1
  servo: {delay_cycles: 4}   # as scenarios/oscillation-push.yaml
operator:
  # firm grip for the fast approach (0.5-1.3 s), relaxed while tracking
  arm_stiffness: [[0, 600], [0.3, 600], [0.5, 15000], [1.3, 15000], [1.6, 600]]
  arm_damping: 25
guiding:
  task: {task: laser_tracking, sphere_offset: [0.2, 0.0, -0.2], sphere_radius: 0.15, standoff: 0.03, arc_angle: 1.2, approach_time: 0.8, path_time: 3.0}
  controller:
    sensing:
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
    admittance:
      inertia: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      damping: [5, 5, 5, 0.4, 0.4, 0.4]
      axes_enabled: [1, 1, 1, 0, 0, 0]
    stability:
      method: passive
      index: {threshold: 0.40}
      adaptation:
        velocity_bounds: [2.3, 2.3, 2.3, 6, 6, 6]      # KUKA LWR 4+ (thesis sec. 3.5)
        weights: [0.3333, 0.3333, 0.3334, 0, 0, 0]    # three translational DOFs
