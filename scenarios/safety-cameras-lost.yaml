# Both cameras lose the person for 2 s while they stand at the table: the fusion declares the
# person unknown after its camera timeout and the safety layer stops the robot (a check asserts
# that the tip is at rest 0.5 s after the person is lost); the robot resumes when they are seen.
name: safety-cameras-lost
description: "Both cameras lost for 2 s: the robot stops, then resumes; CBF and SSM."
type: safety
robot: ur5
tool: gripper   # the pick-and-place gripper: in the barrier (covering capsules) and the clearance figures
duration: 8   # ends before the reach (about 8 s): the CBF's reach is safety-pick-place's subject
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05   # m on the body radii for the fused skeleton's error
  single_camera_margin: 0.10   # m, instead while one camera is blind (fused error up to ~12 cm)
  people: 1
  methods: [cbf, ssm]
  # Table 6.1's alpha = 1.4 rad/s^2 is URScript's default movej acceleration: too little to give
  # way to a hand moving at 1 m/s (or even to follow this path); the UR5's own limit (estimated
  # 15 rad/s^2, models/robots/ur5.yaml) is used instead.
  # When the QP is infeasible (the person comes faster than the arm can give way), take the
  # motion that violates the barriers least instead of the thesis's braking fallback.
  # Rows against the 3 nearest body parts of every link, not only the nearest (eq. 6.8): a hand
  # that reaches in past the nearer torso has no row until it becomes the nearest, then comes in
  # at 0.8 m/s from 5 cm (seen in safety-pick-place, seed 1). Inside the margin (a noisy
  # estimate stepped in) back out at 0.1 m/s instead of only stopping the approach.
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
  occlusions:
    - {camera: -1, begin: 5.0, end: 7.0}
