# The intention predictor's decision (thesis ch. 5).
std_msgs/Header header
# index of the predicted target, -1: none yet
int32 target
# of that target, 0..1
float64 probability
# the reaction policy pauses the robot
bool pause
# the reach is a hand-over to the robot's tool
bool handover
