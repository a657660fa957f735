# The current schedule (the layer-1 plan as layer 2 dispatches it).
std_msgs/Header header
uint32 revision
tandem_msgs/ScheduleEntry[] entries
# the run's scheduling method and its production cycle, from 1
string method
uint32 cycle
