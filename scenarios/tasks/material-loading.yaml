# Packaging-material loading on tea-bag machines: an IMA-like use case (thesis sec. 7.1.3,
# use case 3) with two operators and one mobile manipulator (arm on an AGV).
#
# What is assumed (no plant data is public; the figures are plausible, not measured):
# - One "cycle" is one loading round over two machines (A and B): filter-paper reels, string
#   spools, tag reels and carton blanks are brought from the warehouse rack and loaded.
# - The mobile robot carries and hands over reels (up to ~15 kg) and drives between zones;
#   its durations include travel. Threading paper and string through the machine needs a
#   person. Zones: rack, machine_a, machine_b.
# - Cost factors are penalties in [0, 1] (0 = best): lifting reels is heavy for people
#   (job_quality 0.6-0.8); economic_cost: operator 0.5, robot 0.3. Weights are s per unit penalty.
name: material-loading
description: IMA-like packaging-material loading on two machines, 13 tasks, two operators and one mobile robot
weights: {job_quality: 10, agent_capability: 10, economic_cost: 5, production_quality: 10}
workers:
  - {name: operator_a, kind: human}
  - {name: operator_b, kind: human}
  - {name: mobile_robot, kind: robot}
tasks:
  - name: check_levels
    description: "read the material levels of both machines on the HMI"
    zone: rack
    by:
      operator_a: {duration: 10, economic_cost: 0.5}
      operator_b: {duration: 10, economic_cost: 0.5}
      mobile_robot: {duration: 6, economic_cost: 0.3}
  - name: fetch_paper_reel_a
    zone: rack
    after: [check_levels]
    by:
      operator_a: {duration: 40, job_quality: 0.8, economic_cost: 0.5}
      operator_b: {duration: 40, job_quality: 0.8, economic_cost: 0.5}
      mobile_robot: {duration: 45, economic_cost: 0.3}
  - name: fetch_paper_reel_b
    zone: rack
    after: [check_levels]
    by:
      operator_a: {duration: 40, job_quality: 0.8, economic_cost: 0.5}
      operator_b: {duration: 40, job_quality: 0.8, economic_cost: 0.5}
      mobile_robot: {duration: 45, economic_cost: 0.3}
  - name: splice_paper_a
    description: "thread and splice the new filter-paper reel (operator only)"
    zone: machine_a
    after: [fetch_paper_reel_a]
    by:
      operator_a: {duration: 60, economic_cost: 0.5}
      operator_b: {duration: 70, economic_cost: 0.5, agent_capability: 0.2}
  - name: splice_paper_b
    zone: machine_b
    after: [fetch_paper_reel_b]
    by:
      operator_a: {duration: 70, economic_cost: 0.5, agent_capability: 0.2}
      operator_b: {duration: 60, economic_cost: 0.5}
  - name: fetch_string_spools
    description: "spools for both machines"
    zone: rack
    after: [check_levels]
    by:
      operator_a: {duration: 30, job_quality: 0.3, economic_cost: 0.5}
      operator_b: {duration: 30, job_quality: 0.3, economic_cost: 0.5}
      mobile_robot: {duration: 35, economic_cost: 0.3}
  - name: thread_string_a
    zone: machine_a
    after: [fetch_string_spools]
    by:
      operator_a: {duration: 45, economic_cost: 0.5}
      operator_b: {duration: 50, economic_cost: 0.5}
  - name: thread_string_b
    zone: machine_b
    after: [fetch_string_spools]
    by:
      operator_a: {duration: 50, economic_cost: 0.5}
      operator_b: {duration: 45, economic_cost: 0.5}
  - name: fetch_carton_blanks
    zone: rack
    after: [check_levels]
    by:
      operator_a: {duration: 35, job_quality: 0.6, economic_cost: 0.5}
      operator_b: {duration: 35, job_quality: 0.6, economic_cost: 0.5}
      mobile_robot: {duration: 30, economic_cost: 0.3}
  - name: load_cartons_a
    zone: machine_a
    after: [fetch_carton_blanks]
    by:
      operator_a: {duration: 25, job_quality: 0.4, economic_cost: 0.5}
      operator_b: {duration: 25, job_quality: 0.4, economic_cost: 0.5}
      mobile_robot: {duration: 30, production_quality: 0.1, economic_cost: 0.3}
  - name: load_cartons_b
    zone: machine_b
    after: [fetch_carton_blanks]
    by:
      operator_a: {duration: 25, job_quality: 0.4, economic_cost: 0.5}
      operator_b: {duration: 25, job_quality: 0.4, economic_cost: 0.5}
      mobile_robot: {duration: 30, production_quality: 0.1, economic_cost: 0.3}
  - name: return_empty_cores
    description: "empty reel cores and spools back to the rack"
    zone: rack
    after: [splice_paper_a, splice_paper_b, thread_string_a, thread_string_b]
    by:
      operator_a: {duration: 30, job_quality: 0.3, economic_cost: 0.5}
      operator_b: {duration: 30, job_quality: 0.3, economic_cost: 0.5}
      mobile_robot: {duration: 25, economic_cost: 0.3}
  - name: restart_machines
    description: "test run and restart of both machines"
    zone: machine_a
    after: [splice_paper_a, splice_paper_b, thread_string_a, thread_string_b, load_cartons_a, load_cartons_b]
    by:
      operator_a: {duration: 20, economic_cost: 0.5}
      operator_b: {duration: 20, economic_cost: 0.5}
