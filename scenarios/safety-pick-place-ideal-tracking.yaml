# As safety-pick-place, but the safety layer sees the true skeleton (no cameras, no fusion): it
# separates what the barriers do from what the tracking errors do to them.
name: safety-pick-place-ideal-tracking
description: "As safety-pick-place with perfect knowledge of the person: the barriers alone."
type: safety
robot: ur5
tool: gripper   # the pick-and-place gripper: in the barrier (covering capsules) and the clearance figures
duration: 16
controller_rate: 1000
cell: {seed: 1}
safety:
  people: 5
  methods: [cbf, ssm, potential_field, none]
  perfect_tracking: true
  person: {stand_before: 5.1}   # the reach (about 10.6 s) meets the robot's second transfer
  # Table 6.1's alpha = 1.4 rad/s^2 is URScript's default movej acceleration: too little to give
  # way to a hand moving at 1 m/s (or even to follow this path); the UR5's own limit (estimated
  # 15 rad/s^2, models/robots/ur5.yaml) is used instead.
  # When the QP is infeasible (the person comes faster than the arm can give way), take the
  # motion that violates the barriers least instead of the thesis's braking fallback.
  # Rows against the 3 nearest body parts of every link, not only the nearest (eq. 6.8): a hand
  # that reaches in past the nearer torso has no row until it becomes the nearest, then comes in
  # at 0.8 m/s from 5 cm (seen in safety-pick-place, seed 1). No recovery speed here (the
  # tracked scenarios back out of the margin at 0.1 m/s, against estimates that step in): with
  # a true skeleton h only grazes min_h, and backing out from there made one run infeasible.
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3}}
