# A task of the schedule started, ended or failed (thesis ch. 7).
std_msgs/Header header
string task
string worker
# 0 started, 1 ended, 2 failed
uint8 kind
