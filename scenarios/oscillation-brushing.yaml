# Rapidity task of thesis sec. 3.5.2 on the KUKA LWR 4+ with the brush: six fast strokes
# back and forth (0.3 m, 1.0 s each, about 0.56 m/s peak) stepping 3 cm towards the robot, done as fast
# as the robot lets the operator. The operator grabs the brush strongly throughout (the thesis:
# "high and sharp forces"). Translational admittance; control mode 1 (passive adaptation, tuned
# threshold). `tandem study oscillations` runs it for a population and modes 1 and 3.
name: oscillation-brushing
description: "Brushing (thesis sec. 3.5.2), KUKA LWR 4+, mode 1 (passive adaptation, tuned threshold)."
type: guiding
robot: kuka_lwr4
tool: brush
duration: 30
cell:
  seed: 1
  servo: {delay_cycles: 4}   # as scenarios/oscillation-push.yaml
operator:
  arm_stiffness: [[0, 600], [0.3, 600], [0.6, 12000]]
  arm_damping: 25
guiding:
  task: {task: brushing, stroke_length: 0.3, stroke_time: 1.0, stroke_step: 0.03, strokes: 6}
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
