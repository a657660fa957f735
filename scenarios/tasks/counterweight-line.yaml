# Washing-machine counterweight station on a continuous-flow line: a Whirlpool-like use case
# (thesis sec. 7.1.3, use case 1) with one operator and one robot arm with a counterweight
# gripper.
#
# What is assumed (no plant data is public; the figures are plausible, not measured):
# - One washing unit per cycle; two concrete counterweights (12-14 kg each, front and top)
#   are fixed with 3 bolts each. The robot lifts and holds the weights; lifting them by hand
#   (with the existing zero-gravity tool) is the ergonomic problem the use case removes, so the
#   operator's job_quality penalty on the lifts is high (0.9).
# - The robot cannot start bolts by hand (thread catching) but runs a nutrunner on a held
#   weight; the operator positions, starts and checks. Durations are nominal times in s.
# - Cost factors are penalties in [0, 1] (0 = best); economic_cost: operator 0.5, robot 0.2.
#   Weights are s per unit penalty.
name: counterweight-line
description: Whirlpool-like counterweight picking and screwing, 12 tasks, one operator and one robot
weights: {job_quality: 15, agent_capability: 10, economic_cost: 5, production_quality: 10}
workers:
  - {name: operator, kind: human}
  - {name: robot, kind: robot}
tasks:
  - name: identify_model
    description: "read the unit's label, select the counterweight type"
    zone: line
    by:
      operator: {duration: 4, economic_cost: 0.5}
      robot: {duration: 3, economic_cost: 0.2}
  - name: pick_front_weight
    description: "front counterweight from the pallet"
    zone: pallet
    after: [identify_model]
    by:
      operator: {duration: 9, job_quality: 0.9, economic_cost: 0.5}
      robot: {duration: 7, economic_cost: 0.2}
  - name: position_front_weight
    zone: unit
    after: [pick_front_weight]
    by:
      operator: {duration: 6, job_quality: 0.7, economic_cost: 0.5}
      robot: {duration: 8, agent_capability: 0.2, production_quality: 0.1, economic_cost: 0.2}
  - name: start_front_bolts
    description: "catch the threads of 3 bolts by hand"
    zone: unit
    after: [position_front_weight]
    by:
      operator: {duration: 8, economic_cost: 0.5}
  - name: tighten_front_bolts
    description: "nutrunner to torque"
    zone: unit
    after: [start_front_bolts]
    by:
      operator: {duration: 9, job_quality: 0.5, production_quality: 0.1, economic_cost: 0.5}
      robot: {duration: 7, economic_cost: 0.2}
  - name: pick_top_weight
    zone: pallet
    after: [identify_model]
    by:
      operator: {duration: 9, job_quality: 0.9, economic_cost: 0.5}
      robot: {duration: 7, economic_cost: 0.2}
  - name: position_top_weight
    zone: unit
    after: [pick_top_weight, position_front_weight]
    by:
      operator: {duration: 6, job_quality: 0.7, economic_cost: 0.5}
      robot: {duration: 8, agent_capability: 0.2, production_quality: 0.1, economic_cost: 0.2}
  - name: start_top_bolts
    zone: unit
    after: [position_top_weight]
    by:
      operator: {duration: 8, economic_cost: 0.5}
  - name: tighten_top_bolts
    zone: unit
    after: [start_top_bolts]
    by:
      operator: {duration: 9, job_quality: 0.5, production_quality: 0.1, economic_cost: 0.5}
      robot: {duration: 7, economic_cost: 0.2}
  - name: torque_check
    description: "read the nutrunner log, mark the bolts"
    zone: unit
    after: [tighten_front_bolts, tighten_top_bolts]
    by:
      operator: {duration: 5, economic_cost: 0.5}
      robot: {duration: 4, production_quality: 0.1, economic_cost: 0.2}
  - name: refill_bolt_feeder
    description: "top up the bolt feeder from the bin"
    zone: pallet
    after: [identify_model]
    by:
      operator: {duration: 6, economic_cost: 0.5}
  - name: release_unit
    description: "confirm on the HMI, the line moves on"
    zone: line
    after: [torque_check, refill_bolt_feeder]
    by:
      operator: {duration: 3, economic_cost: 0.5}
      robot: {duration: 2, economic_cost: 0.2}
