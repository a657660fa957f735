# Two-layer scheduling of the Whirlpool-like counterweight line (scenarios/tasks/counterweight-line.yaml)
# over 50 simulated cycles: static plan vs layer 1 + layer 2 vs greedy (thesis ch. 7).
name: scheduling-counterweight-line
description: "Counterweight line: static plan vs two-layer vs greedy over 50 cycles."
type: scheduling
cell: {seed: 1}
scheduling:
  tasks: tasks/counterweight-line.yaml
  cycles: 50
