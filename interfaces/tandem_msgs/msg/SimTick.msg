# Lock-step simulation (tandem node ... --lockstep): the control node's cell time of this
# period; the tracking node answers with its outputs stamped `clock`. time is the cell clock
# itself (s, a float64; clock rounds it to ns). run counts the scenario's runs (method x
# person), seed is the run's person, true_radii asks for the true-radii capsules too (SSM),
# end: the control node is done.
builtin_interfaces/Time clock
float64 time
int64 index
uint32 run
int32 seed
bool true_radii
bool end
