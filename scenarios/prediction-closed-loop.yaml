# Prediction in the closed loop (issue 18, docs/prediction-closed-loop.md): the UR5 runs the
# safety scenarios' pick-and-place path beside a live person who rests a hand on the table and
# reaches for objects there - two by the robot's pick and place points, two away from its path -
# and for the robot's tool (aimed at its live position every step). Two simulated cameras, the
# fused skeleton, the CBF QP at 1 kHz, and at 30 Hz segmentation + Alg. 2 + S-ANN on the fused
# hand with the robot's active plan as its trajectory; the reaction policy pauses the path for a
# hand going to the tool or the path. Three configurations on the same five people: cbf,
# cbf+prediction, prediction (no barriers). Tuned on people 1-3, people 4-5 held out.
name: prediction-closed-loop
description: "UR5 pick-and-place beside a live person reaching for objects, the robot's path and its tool: CBF only vs CBF + prediction vs prediction only, 5 people."
type: prediction_loop
robot: ur5
tool: gripper
duration: 120
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05
  single_camera_margin: 0.10
  # As safety-pick-place (see its comments): the UR5's own acceleration limit, the least-violating
  # fallback, rows against the 3 nearest parts of each link, recovery at 0.1 m/s.
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
prediction_loop:
  people: 5
  tuned_people: 3
  person:
    # Where the hand rests: chosen on people 1-3 away from the place point (at [0.72, 0.36] the
    # resting forearm was within D_s of the robot placing, and the ways home headed for its path).
    home: [0.80, 0.40, 0.03]
    # The hand stops 0.30 m short of the TCP, waiting for a part (~18 cm between the hand's and
    # the gripper's surfaces, beyond D_s + the 5 cm tracking margin): chosen on people 1-3 (at
    # 0.25 m the seen hand was inside D_s at every hand-over).
    tool_standoff: 0.30
    objects:
      - [0.53, -0.22, 0.05]   # by the pick point (on the robot's path)
      - [0.53, 0.22, 0.05]    # by the place point (on the robot's path)
      - [0.74, -0.18, 0.05]   # in front of the person, 0.3 m from the path
      - [0.84, 0.58, 0.05]    # to the person's right
  prediction:
    # Chosen on people 1-3 (docs/prediction-closed-loop.md): the receding and home rules act on
    # "approaching" decisions too (here an approach pauses the robot; most false pauses were the
    # hand's way home matched to some point of the robot's future path), and the fit's t_f at most
    # 1.6 s after the onset (every reach takes 0.5-1.5 s; up to 3 s the fit found a far point of
    # the path). People 1-3, cbf+prediction / prediction: reaches elsewhere paused 23/118 and
    # 22/117 before, 9/117 and 8/117 after; reaches toward the robot paused 40/65 and 40/64
    # before, 42/65 and 42/64 after.
    intention: {observed_points: 10, predicted_points: 10, rules_on_approach: true,
                fit: {max_duration: 1.6}}
