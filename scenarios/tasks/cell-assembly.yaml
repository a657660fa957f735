# Reduced elevator-panel job for scenarios/cell-assembly.yaml (from tasks/elevator-panel.yaml,
# thesis sec. 7.1.3 use case 2): one front panel per cycle, 7 tasks shared by the operator and
# the UR5, with precedences. Stations (the operator's reach targets) are named in the scenario.
# The durations below are overwritten at load, by design: the operator's by the duration of a
# reference execution of the task's script (sim::LivePerson), the robot's by the time its path
# runs for the task at full rate. Cost factors and weights as elevator-panel.yaml.
name: cell-assembly
description: Reduced elevator car operating panel, 7 tasks, one operator and one UR5
weights: {job_quality: 10, agent_capability: 10, economic_cost: 5, production_quality: 10}
workers:
  - {name: operator, kind: human}
  - {name: ur5, kind: robot}
tasks:
  - name: scan_order
    description: "read the order barcode"
    by:
      operator: {duration: 4, economic_cost: 0.5}
      ur5: {duration: 3, economic_cost: 0.2}
  - name: place_faceplate
    description: "faceplate from the kit tray face down into the fixture"
    after: [scan_order]
    by:
      operator: {duration: 6, job_quality: 0.2, economic_cost: 0.5}
      ur5: {duration: 6, production_quality: 0.1, economic_cost: 0.2}
  - name: insert_buttons
    description: "snap the push buttons into the faceplate"
    after: [place_faceplate]
    by:
      operator: {duration: 10, job_quality: 0.4, economic_cost: 0.5}
      ur5: {duration: 14, agent_capability: 0.5, production_quality: 0.3, economic_cost: 0.2}
  - name: mount_display
    description: "pick and seat the display module"
    after: [place_faceplate]
    by:
      operator: {duration: 6, economic_cost: 0.5}
      ur5: {duration: 8, agent_capability: 0.3, production_quality: 0.2, economic_cost: 0.2}
  - name: screw_display
    description: "4 M3 screws"
    after: [mount_display]
    by:
      operator: {duration: 8, job_quality: 0.6, production_quality: 0.2, economic_cost: 0.5}
      ur5: {duration: 6, production_quality: 0.05, economic_cost: 0.2}
  - name: prepare_cover
    description: "pre-assemble the back cover at the side station"
    after: [scan_order]
    by:
      operator: {duration: 6, job_quality: 0.3, economic_cost: 0.5}
      ur5: {duration: 6, economic_cost: 0.2}
  - name: take_cover
    description: "take the back cover the robot holds out, seat it on the panel"
    after: [screw_display, insert_buttons, prepare_cover]
    by:
      operator: {duration: 5, economic_cost: 0.5}
      ur5: {duration: 9, agent_capability: 0.4, economic_cost: 0.2}
