# A lost limb stays guarded mid-reach (issue 15): as safety-lost-hand, but the reaching hand
# (wrist and hand joints) is hidden from BOTH cameras from 10.6 to 11.1 s, in the middle of the
# reach across the robot's path (person 14: hidden 0.22 m from the arm at ~0.94 m/s),
# the torso and the upper arm staying visible. The guard: the lost hand carried on along its last
# fused velocity (lost_part: {extrapolate: true}) and cut by the kinematic chain (chain:
# {enabled: true}: the hidden hand within forearm + hand length + 2 cm a bone of the seen
# elbow); both off by default (docs/safety-barriers.md). Without the chain this window failed
# (person 14 at 40.6 mm carried on, -2.7 mm with the speed ball); with it persons 1-25 keep
# >= 109.9 mm, the true hand inside the guard throughout the loss. Checked: the clearance to the
# TRUE hand stays >= D_s - 1 cm in every run; reported as in safety-lost-hand, and the guard's
# escape during the occlusion (cbf_max_occlusion_guard_escape_mm, <= 0: the true hand stayed
# inside the guarded capsule).
name: safety-lost-hand-mid-reach
description: "Reaching hand hidden from both cameras mid-reach (10.6-11.1 s), torso and upper arm visible: the hand carried on and cut by the kinematic chain; CBF, 5 people."
type: safety
robot: ur5
tool: gripper
duration: 13   # past the end of the reach and the hand's return (about 12.5 s)
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05   # m on the body radii for the fused skeleton's error
  single_camera_margin: 0.10   # m, instead while one camera is blind
  people: 5
  methods: [cbf]
  person: {stand_before: 5.1}   # the reach (about 10.6 s) meets the robot's second transfer
  # As safety-lost-hand (see there).
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
  lost_part: {max_human_speed: 1.6, stale_age: 0.1, max_growth: 3.5, settle_time: 0.2,
              extrapolate: true, chain: {enabled: true, length_margin: 0.02}}
  occlusions:
    - {camera: -1, begin: 10.6, end: 11.1, joints: [wrist_right, hand_right]}
