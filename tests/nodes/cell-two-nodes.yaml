# The node tests' assembly cell (web/test/cell-nodes.test.cjs, docs/distribution.md):
# scenarios/cell-assembly-short.yaml with one production cycle of layer 1 + 2 only (the
# static plan's run left out), to keep the tests short; everything else as there.
name: cell-two-nodes
description: "The node tests' assembly cell: cell-assembly-short with one production cycle of layer 1 + 2 only."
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
  teaching: ../../scenarios/cell-assembly/teaching.yaml
  correction: ../../scenarios/cell-assembly/correction.yaml
  tasks: ../../scenarios/tasks/cell-assembly.yaml
  cycles: 1
  methods: [two_layer]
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
