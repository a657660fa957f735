# The safety cell trimmed for the two-process tests (web/test/nodes.test.cjs): one person who
# walks up within 2 s and reaches across the path, 4 s, CBF and SSM (SSM takes the true-radii
# capsules too). Run in-process (`tandem run`) and as `tandem node tracking` + `tandem node
# control --lockstep`: the same summary.json.
name: safety-two-nodes
description: "Trimmed safety cell for the node tests: one person reaches within 4 s, CBF and SSM."
type: safety
robot: ur5
tool: gripper
duration: 4
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05
  single_camera_margin: 0.10
  people: 1
  methods: [cbf, ssm]
  person: {t_start: 0.1, walk_speed: 1.6, stand_before: 0.3}
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
