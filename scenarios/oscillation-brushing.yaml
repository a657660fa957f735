# Rapidity task of thesis sec. 3.5.2 on the KUKA LWR 4+ with the brush: six fast strokes
# back and forth (0.3 m, 1.0 s each, about 0.56 m/s peak) stepping 3 cm towards the robot, done as fast
# as the robot lets the operator. The operator grabs the brush strongly throughout (the thesis:
# "grab strongly the brush and apply high and sharp forces"). Translational admittance; control
# mode 1 (passive adaptation, tuned threshold). `tandem study oscillations` runs it for a
# population and modes 1 and 3.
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
  # Sec. 3.5.2 gives no arm stiffness, only "grab strongly". 5 kN/m is the stiffest brushing grip
  # of the study's population (app/operator_population.cpp: 1.5-5 kN/m, held throughout). The
  # former 12 kN/m (7.5 kN/m at the handle with the 20 kN/m grip) tripped the interlock at the
  # first 3 cm step (2.25 s, seeds 1-3): the step's 2.8 m/s² peak is above the 2.4 m/s² along x
  # that the elbow's (a4, 3.4 rad per m of x here) acceleration limit allows, the robot overshot
  # the hand by 1 cm at that bound and the arm pushed back: 81 N, 20 N·m about the TCP (the
  # torque limit; the TCP is 0.25 m below the grip).
  arm_stiffness: [[0, 600], [0.3, 600], [0.6, 5000]]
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
