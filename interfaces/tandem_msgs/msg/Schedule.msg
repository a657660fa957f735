# The current schedule (the layer-1 plan as layer 2 dispatches it).
std_msgs/Header header
uint32 revision
tandem_msgs/ScheduleEntry[] entries
