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
  encoder_resolution: 2.0e-5   # rad: a real arm's encoders (the LWR 4+ resolves about 1e-5 rad)
operator:
  arm_stiffness: [[0, 400], [15, 1500], [30, 600], [45, 1200], [60, 400]]
  arm_damping: 30
guiding:
  task: {task: push, push_axis: [1, 0, 0], push_amplitude: 0.1, push_frequency: 0.3}
  controller:
    admittance:
      inertia: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      damping: [5, 5, 5, 0.4, 0.4, 0.4]
      axes_enabled: [1, 0, 0, 0, 0, 0]
    stability: {method: none}
