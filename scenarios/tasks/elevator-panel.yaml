# Elevator car operating panel (COP), one panel per cycle: a Schindler-like fixtures-assembly
# cell (thesis sec. 7.1.3, use case 2) with one operator and one low-payload collaborative arm.
#
# What is assumed (no plant data is public; the figures are plausible, not measured):
# - The kit arrives complete on a tray; the front panel is built face down on one fixture
#   in the order the process sheet gives (one workpiece, mostly a chain); the back cover is
#   pre-assembled in parallel at a side station; the two are joined, screwed and tested on a
#   bench. Zones: tray (kitting), fixture, side (side station), bench (test). A task includes
#   picking its part from the tray (task = pick + place + fasten, as in assembly task models).
# - The robot has a screwdriver with a screw feeder, a two-finger gripper with a button-insertion
#   finger, a barcode reader and a camera; it cannot handle flexible cables or ESD checks.
# - Durations are nominal times in s: the operator's from typical MTM-like figures for small
#   parts (pick 5-10 s, insert 2-3 s per button, screw 4-6 s per screw), the robot's slower for
#   dexterous work and faster for screwing and scanning.
# - Cost factors are penalties in [0, 1] (0 = best): job_quality = ergonomic load for the
#   worker (repetitive screwing is bad for the operator), agent_capability = how poorly the
#   worker suits the task, economic_cost = normalised running cost (operator 0.5, robot 0.2),
#   production_quality = defect risk. Weights are s per unit penalty.
name: elevator-panel
description: Schindler-like elevator car operating panel, 28 tasks, one operator and one robot
weights: {job_quality: 10, agent_capability: 10, economic_cost: 5, production_quality: 10}
workers:
  - {name: operator, kind: human}
  - {name: robot, kind: robot}
tasks:
  - name: scan_order
    description: "read the order barcode, load the variant (button count, display type)"
    zone: tray
    by:
      operator: {duration: 8, economic_cost: 0.5}
      robot: {duration: 5, economic_cost: 0.2}
  - name: place_faceplate
    description: "pick the faceplate from the kit tray, face down into the fixture, clamp"
    zone: fixture
    after: [scan_order]
    by:
      operator: {duration: 10, job_quality: 0.2, economic_cost: 0.5}
      robot: {duration: 12, production_quality: 0.1, economic_cost: 0.2}
  - name: insert_buttons
    description: "snap the 12 push buttons into the faceplate"
    zone: fixture
    after: [place_faceplate]
    by:
      operator: {duration: 30, job_quality: 0.4, economic_cost: 0.5}
      robot: {duration: 42, agent_capability: 0.5, production_quality: 0.3, economic_cost: 0.2}
  - name: mount_display
    description: "pick and seat the display module"
    zone: fixture
    after: [place_faceplate]
    by:
      operator: {duration: 16, economic_cost: 0.5}
      robot: {duration: 22, agent_capability: 0.3, production_quality: 0.2, economic_cost: 0.2}
  - name: screw_display
    description: "4 M3 screws"
    zone: fixture
    after: [mount_display]
    by:
      operator: {duration: 20, job_quality: 0.6, production_quality: 0.2, economic_cost: 0.5}
      robot: {duration: 14, production_quality: 0.05, economic_cost: 0.2}
  - name: esd_check_pcb
    description: "visual check of the PCB and the ESD strap log (operator only)"
    zone: tray
    after: [scan_order]
    by:
      operator: {duration: 10, economic_cost: 0.5}
  - name: mount_pcb
    description: "pick and seat the controller PCB on its standoffs"
    zone: fixture
    after: [screw_display, esd_check_pcb]
    by:
      operator: {duration: 15, economic_cost: 0.5}
      robot: {duration: 20, agent_capability: 0.3, production_quality: 0.2, economic_cost: 0.2}
  - name: screw_pcb
    description: "6 M3 screws"
    zone: fixture
    after: [mount_pcb]
    by:
      operator: {duration: 26, job_quality: 0.6, production_quality: 0.2, economic_cost: 0.5}
      robot: {duration: 18, production_quality: 0.05, economic_cost: 0.2}
  - name: connect_button_harness
    description: "12 button connectors onto the PCB (flexible cable: operator only)"
    zone: fixture
    after: [insert_buttons, screw_pcb]
    by:
      operator: {duration: 34, job_quality: 0.3, economic_cost: 0.5}
  - name: connect_display_cable
    description: "flat cable display-PCB (operator only)"
    zone: fixture
    after: [screw_pcb]
    by:
      operator: {duration: 12, economic_cost: 0.5}
  - name: route_cables
    description: "dress the harnesses into the clips, tie (operator only)"
    zone: fixture
    after: [connect_button_harness, connect_display_cable]
    by:
      operator: {duration: 28, job_quality: 0.3, economic_cost: 0.5}
  - name: apply_label
    description: "variant and serial-number label on the faceplate rim"
    zone: fixture
    after: [place_faceplate]
    by:
      operator: {duration: 7, economic_cost: 0.5}
      robot: {duration: 6, economic_cost: 0.2}
  - name: place_backcover
    description: "back cover from the kit tray onto the side-station nest"
    zone: side
    after: [scan_order]
    by:
      operator: {duration: 8, economic_cost: 0.5}
      robot: {duration: 9, economic_cost: 0.2}
  - name: mount_speaker
    description: "pick and seat the speaker on the back cover"
    zone: side
    after: [place_backcover]
    by:
      operator: {duration: 10, economic_cost: 0.5}
      robot: {duration: 13, agent_capability: 0.2, economic_cost: 0.2}
  - name: screw_speaker
    description: "2 screws"
    zone: side
    after: [mount_speaker]
    by:
      operator: {duration: 12, job_quality: 0.5, economic_cost: 0.5}
      robot: {duration: 8, economic_cost: 0.2}
  - name: mount_keyswitch
    description: "pick and seat the key switch"
    zone: side
    after: [place_backcover]
    by:
      operator: {duration: 12, economic_cost: 0.5}
      robot: {duration: 18, agent_capability: 0.3, economic_cost: 0.2}
  - name: screw_keyswitch
    description: "2 screws"
    zone: side
    after: [mount_keyswitch]
    by:
      operator: {duration: 10, job_quality: 0.5, economic_cost: 0.5}
      robot: {duration: 7, economic_cost: 0.2}
  - name: mount_cable_clips
    description: "press 4 cable clips into the back cover"
    zone: side
    after: [screw_speaker, screw_keyswitch]
    by:
      operator: {duration: 14, job_quality: 0.3, economic_cost: 0.5}
      robot: {duration: 16, agent_capability: 0.2, economic_cost: 0.2}
  - name: apply_rating_plate
    description: "rating plate on the back cover"
    zone: side
    after: [place_backcover]
    by:
      operator: {duration: 6, economic_cost: 0.5}
      robot: {duration: 5, economic_cost: 0.2}
  - name: connect_speaker
    description: "speaker lead onto the PCB (operator only)"
    zone: fixture
    after: [route_cables, mount_cable_clips]
    by:
      operator: {duration: 8, economic_cost: 0.5}
  - name: fit_backcover
    description: "carry the back cover to the fixture and fit it on the faceplate"
    zone: fixture
    after: [connect_speaker, apply_rating_plate, apply_label]
    by:
      operator: {duration: 12, economic_cost: 0.5}
      robot: {duration: 15, agent_capability: 0.2, economic_cost: 0.2}
  - name: screw_backcover
    description: "8 screws"
    zone: fixture
    after: [fit_backcover]
    by:
      operator: {duration: 32, job_quality: 0.7, production_quality: 0.2, economic_cost: 0.5}
      robot: {duration: 22, production_quality: 0.05, economic_cost: 0.2}
  - name: transfer_to_bench
    description: "turn the panel over onto the test bench"
    zone: bench
    after: [screw_backcover]
    by:
      operator: {duration: 8, job_quality: 0.3, economic_cost: 0.5}
      robot: {duration: 10, economic_cost: 0.2}
  - name: connect_tester
    description: "plug the test adapter (operator only)"
    zone: bench
    after: [transfer_to_bench]
    by:
      operator: {duration: 9, economic_cost: 0.5}
  - name: button_test
    description: "press every button, check the lamp and the bus message"
    zone: bench
    after: [connect_tester]
    by:
      operator: {duration: 30, job_quality: 0.3, economic_cost: 0.5}
      robot: {duration: 24, economic_cost: 0.2}
  - name: display_test
    description: "check the test pattern (camera or eye)"
    zone: bench
    after: [connect_tester]
    by:
      operator: {duration: 8, economic_cost: 0.5}
      robot: {duration: 6, production_quality: 0.1, economic_cost: 0.2}
  - name: speaker_test
    description: "play the test chime, check the level"
    zone: bench
    after: [connect_tester]
    by:
      operator: {duration: 6, economic_cost: 0.5}
      robot: {duration: 8, production_quality: 0.1, economic_cost: 0.2}
  - name: unload_panel
    description: "unplug the tester, panel into the outgoing rack"
    zone: bench
    after: [button_test, display_test, speaker_test]
    by:
      operator: {duration: 10, job_quality: 0.3, economic_cost: 0.5}
      robot: {duration: 12, economic_cost: 0.2}
