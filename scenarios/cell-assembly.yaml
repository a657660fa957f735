# The collaborative assembly cell in one run (issue 18, docs/cell-assembly.md; thesis ch. 7, the
# ROSSINI cell): the UR5's path is taught by walk-through (cell-assembly/teaching.yaml) and
# corrected once by coaching (cell-assembly/correction.yaml, the taught path its
# demonstration); then 10 production cycles of a reduced elevator-panel job
# (tasks/cell-assembly.yaml) beside a live person, for the static plan and for layer 1 + 2 live
# (same person): the CBF safety layer and the prediction stage on, layer-2 dispatch and OE-DTW
# on the fused hand in the loop, layer-1 re-plans on the worker lane within 100 ms. The person
# does a task by reaching to its stations in turn (own assembly steps) or for the gripper (a
# hand-over), pace varying within and between reaches.
name: cell-assembly
description: "UR5 cell: teach by walk-through, correct once by coaching, then 10 production cycles of a reduced elevator panel with a live person: static plan vs layer 1 + 2 live."
type: cell_assembly
robot: ur5
tool: gripper
controller_rate: 1000
cell: {seed: 1}
safety:
  tracking_margin: 0.05
  single_camera_margin: 0.10
  # As prediction-closed-loop.yaml (see safety-pick-place.yaml's comments).
  filter: {max_joint_acceleration: 15.0, relaxation_weight: 100,
           barriers: {capsules_per_link: 3, barrier: {recovery_speed: 0.1}}}
cell_assembly:
  teaching: cell-assembly/teaching.yaml
  correction: cell-assembly/correction.yaml
  tasks: tasks/cell-assembly.yaml
  cycles: 10
  methods: [static_plan, two_layer]
  person:
    home: [0.80, 0.40, 0.03]   # as prediction-closed-loop.yaml: away from the place point
    tool_standoff: 0.30
    # Assembly steps follow each other: no chaining drawn (the script is the order), short
    # rests at home between steps.
    chain_probability: 0.0
    rest_min: 0.3
    rest_max: 0.6
  stations:
    tray: [0.84, 0.58, 0.05]     # the kit tray, to the person's right
    fixture: [0.80, 0.10, 0.05]  # the panel fixture in front of the person, 0.35 m from the path
    bench: [0.92, -0.15, 0.05]   # the side bench, to the person's left
  scripts:
    scan_order: [tray]
    place_faceplate: [tray, fixture]
    insert_buttons: [tray, fixture, fixture, tray, fixture]
    mount_display: [tray, fixture]
    screw_display: [bench, fixture, fixture]
    prepare_cover: [bench, bench, tray]
    take_cover: [tool, fixture]
  # An idle person with nothing of their own ready takes a ready robot task half the time
  # (LineSimParams' default is 0.3; here a person eager to go on): layer 1 re-plans then.
  out_of_plan_probability: 0.5
  replan: {budget: 0.1}   # s, the issue's default
