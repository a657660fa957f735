# The safety layer's state (thesis ch. 6).
std_msgs/Header header
# m, smallest robot-person distance
float64 clearance
# m, D_s
float64 safety_distance
# 0..1, path-rate scale
float64 speed_scale
bool person_known
bool protective_stop
