# One translational DOF, the thesis's stability test (sec. 3.5.3): m(0) = 0.5 kg, d(0) = 5 N·s/m
# on x only, a KUKA LWR 4+ with the laser-pointer handle. The simulated operator pushes the
# handle back and forth along x and stiffens the arm twice (co-contraction, 2 s each); with
# fixed parameters the loop then oscillates. This file uses the thesis's method (passive
# adaptation, Algorithm 1); compare with stability.method none, vibration_index, fft_index
# (scenarios/oscillation-compare-*.yaml).
name: oscillation-push
description: "KUKA LWR 4+, 1 DOF (x), m(0) = 0.5 kg, d(0) = 5 Ns/m: an operator who stiffens twice; passive adaptation (thesis Algorithm 1)."
type: guiding
robot: kuka_lwr4
tool: laser_pointer
duration: 12
cell:
  seed: 1
operator:
  # relaxed 400 N/m, co-contracted 8000 N/m from 2.5 to 4.5 s and from 7 to 9 s
  arm_stiffness: [[0, 400], [2.0, 400], [2.5, 8000], [4.5, 8000], [5.0, 400], [6.5, 400], [7.0, 8000], [9.0, 8000], [9.5, 400]]
  arm_damping: [[0, 30], [2.0, 30], [2.5, 15], [4.5, 15], [5.0, 30], [6.5, 30], [7.0, 15], [9.0, 15], [9.5, 30]]
guiding:
  task: {task: push, push_axis: [1, 0, 0], push_amplitude: 0.08, push_frequency: 0.4}
  controller:
    admittance:
      inertia: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      damping: [5, 5, 5, 0.4, 0.4, 0.4]
      axes_enabled: [1, 0, 0, 0, 0, 0]
    stability:
      method: passive
      # epsilon for this cell: the thesis's 0.22 (KUKA, 1 DOF) is robot-specific; see
      # scenarios/oscillation-tuning-log.yaml and docs/energy-tank-and-index.md for how 0.42 was found.
      index: {threshold: 0.42}
      adaptation:
        velocity_bounds: [2.3, 2.3, 2.3, 6, 6, 6]   # KUKA LWR 4+ (thesis sec. 3.5)
        weights: [1, 0, 0, 0, 0, 0]                 # one DOF: all the tank's energy to x
checks:
  max_oscillation_time: 0.5
