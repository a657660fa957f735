# Threshold tuning log (thesis sec. 3.3.3): 60 s of stable guiding, the operator relaxed
# (400-1500 N/m), no adaptation (method none), the same robot, tool and M(0), D(0) as
# scenarios/oscillation-push.yaml. Run it, then fit epsilon to its psi column:
#   tandem run scenarios/oscillation-tuning-log.yaml
#   tandem tune-threshold runs/oscillation-tuning-log-<time>/signals.csv
name: oscillation-tuning-log
description: "60 s of relaxed, stable guiding on one DOF: the psi log for tandem tune-threshold."
type: guiding
robot: kuka_lwr4
tool: laser_pointer
duration: 62
record_rate: 1000
cell:
  seed: 2
  # 4 ms from set-point to drive: the LWR 4+ behind FRI with the command-smoothing filters of
  # the thesis's setup (sec. 3.5: admittance at 2 ms, joint commands through nonlinear filters).
  servo: {delay_cycles: 4}

operator:
  arm_stiffness: [[0, 400], [15, 1500], [30, 600], [45, 1200], [60, 400]]
  arm_damping: 30
guiding:
  task: {task: push, push_axis: [1, 0, 0], push_amplitude: 0.1, push_frequency: 0.3}
  controller:
    sensing:
      # Exact encoders in the cell: a high-bandwidth pose filter (as scenarios/walkthrough-painting.yaml).
      estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
      ft_latency: 0.00082
    admittance:
      inertia: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      damping: [5, 5, 5, 0.4, 0.4, 0.4]
      axes_enabled: [1, 0, 0, 0, 0, 0]
    stability: {method: none}
