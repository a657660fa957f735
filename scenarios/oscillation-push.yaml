# One translational DOF, the thesis's stability test (sec. 3.5.3): m(0) = 0.5 kg, d(0) = 5 N·s/m
# on x only, a KUKA LWR 4+ with the laser-pointer handle. The simulated operator pushes the
# handle back and forth along x and stiffens the arm twice (co-contraction, 2 s each); with
# fixed parameters the loop then oscillates. This file uses the thesis's method (passive
# adaptation, Algorithm 1). `tandem study oscillations` runs this same scenario with each
# stability.method (none, passive, vibration_index, fft_index) and writes the comparison
# (comparison.csv, comparison.svg in its run folder; app/oscillation_study.cpp, step 5); to run
# one method alone, copy this file and change guiding.controller.stability.method.
name: oscillation-push
description: "KUKA LWR 4+, 1 DOF (x), m(0) = 0.5 kg, d(0) = 5 Ns/m: an operator who stiffens twice; passive adaptation (thesis Algorithm 1)."
type: guiding
robot: kuka_lwr4
tool: laser_pointer
duration: 12
record_rate: 1000
cell:
  seed: 1
  # 4 ms from set-point to drive: the LWR 4+ behind FRI with the command-smoothing filters of
  # the thesis's setup (sec. 3.5: admittance at 2 ms, joint commands through nonlinear filters).
  servo: {delay_cycles: 4}
operator:
  # relaxed 400 N/m; co-contracted 20 kN/m (in series with the 20 kN/m grip: 10 kN/m at the
  # handle) from 2.5 to 4.5 s and from 7 to 9 s
  arm_stiffness: [[0, 400], [2.0, 400], [2.5, 20000], [4.5, 20000], [5.0, 400], [6.5, 400], [7.0, 20000], [9.0, 20000], [9.5, 400]]
  arm_damping: [[0, 30], [2.0, 30], [2.5, 15], [4.5, 15], [5.0, 30], [6.5, 30], [7.0, 15], [9.0, 15], [9.5, 30]]
guiding:
  task: {task: push, push_axis: [1, 0, 0], push_amplitude: 0.08, push_frequency: 0.4}
  controller:
    sensing:
      # Exact encoders in the cell: a high-bandwidth pose filter (as scenarios/walkthrough-painting.yaml).
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
    admittance:
      inertia: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      damping: [5, 5, 5, 0.4, 0.4, 0.4]
      axes_enabled: [1, 0, 0, 0, 0, 0]
    stability:
      method: passive
      # epsilon tuned for this cell by sec. 3.3.3 (alpha 0.9999) on the 60 s stable log of
      # scenarios/oscillation-tuning-log.yaml: tandem tune-threshold <signals.csv> --skip 1
      # (the thesis's 0.22 for its KUKA is robot-specific).
      index: {threshold: 0.40}
      adaptation:
        velocity_bounds: [2.3, 2.3, 2.3, 6, 6, 6]   # KUKA LWR 4+ (thesis sec. 3.5)
        weights: [1, 0, 0, 0, 0, 0]                 # one DOF: all the tank's energy to x
checks:
  # The acceptance of issue 4: every oscillating stretch over within 0.5 s (the thesis's times to
  # stability after the first oscillation are 0.48 s and 0.77 s, sec. 3.5.3). Measured: no stretch
  # at all on seeds 1-6 (longest_oscillation_s 0); 0.294 s with the worst-case tank draw; the
  # fixed loop 2.5-2.8 s (docs/energy-tank-and-index.md). Not tighter: 0 is what the goldens
  # (tests/golden) hold, and this check is the acceptance, which a stretch under 0.5 s still meets.
  max_oscillation_time: 0.5
