# Lock-step, `tandem node scheduler` to `tandem node control`: the answer to one CellReport.
int64 index
uint32 run
# the report had a hand sample; OE-DTW took it
bool sampled
bool sample_ok
# s, the person's task's predicted end (when sample_ok)
float64 predicted_end
# tasks the workers start now, -1: none
int32 person_task
bool person_out_of_order
bool person_out_of_plan
int32 robot_task
bool robot_out_of_order
# a layer-1 answer came back: its request's cell time (s), wall time (s), gap, proven, applied
bool replan
float64 replan_time
float64 replan_seconds
float64 replan_gap
bool replan_proven
bool replan_applied
int32 replan_cycle
bool cycle_ended
bool cycle_completed
# ask again at this period at the latest
int64 next_index
