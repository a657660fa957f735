# The safety cell for the node fault test (web/test/node-faults.test.cjs), real time: one
# person, CBF only, 6 s; the tracking node is killed while the person walks up and reaches.
name: safety-node-faults
description: "Safety cell for the node fault test: the tracking node killed and restarted."
type: safety
robot: ur5
tool: gripper
duration: 6
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05
  single_camera_margin: 0.10
  people: 1
  methods: [cbf]
  person: {t_start: 0.1, walk_speed: 1.6, stand_before: 0.3}
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
