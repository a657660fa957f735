# A task of the schedule started, ended or failed (thesis ch. 7), or a layer-1 re-plan applied.
std_msgs/Header header
string task
string worker
# 0 started, 1 ended, 2 failed (given up: the person left), 3 re-plan applied (task, worker empty)
uint8 kind
# the run's scheduling method (static_plan, two_layer) and its production cycle, from 1
string method
uint32 cycle
