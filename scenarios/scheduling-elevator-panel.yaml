# Two-layer scheduling of the Schindler-like elevator-panel assembly (thesis ch. 7,
# scenarios/tasks/elevator-panel.yaml: one person, one robot): layer 1 plans the cycle (MILP,
# CBC), then 50 production cycles are simulated with a person whose pace and task times vary,
# pauses, robot failures and tasks done out of plan, for the static plan, layer 1 + layer 2, and
# a greedy list scheduler on the same random draws. About 2 minutes (re-plans dominate).
name: scheduling-elevator-panel
description: "Elevator-panel assembly, 1 person + 1 robot: static plan vs two-layer vs greedy over 50 cycles."
type: scheduling
cell: {seed: 1}          # cycle c uses seed 1 + c
scheduling:
  tasks: tasks/elevator-panel.yaml
  cycles: 50
  line:
    human_sigma: 0.25          # log-normal sigma of a task's duration factor
    human_pace_sigma: 0.15     # of the person's pace per cycle
    pause_probability: 0.1
    robot_failure_probability: 0.08
    out_of_plan_probability: 0.3
