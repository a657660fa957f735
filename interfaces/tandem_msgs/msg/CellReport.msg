# Lock-step, `tandem node control` (the assembly cell) to `tandem node scheduler`: what happened in
# one period of the cell (docs/distribution.md).
builtin_interfaces/Time clock
# s, the cell time itself (the stamp is rounded to 1 ns)
float64 time
# period of the production run; the method's place in the scenario's list; the run's seed
int64 index
uint32 run
int32 seed
bool begin
bool person_left
bool person_finished
bool robot_finished
bool sample
# m, base frame: the fused hand (when sample)
float64[3] hand
bool person_idle
bool timeout
# the control node is done: the scheduler node exits
bool end
# real time: the cell's state for a scheduler that (re)started: the cycle (0-based), its start
# (s), the tasks done in it in order with their workers, the running ones (-1: none) and starts
bool resync
uint32 cycle
float64 cycle_start
bool person_gone
int32 person_task
float64 person_start
int32 robot_task
float64 robot_start
int32[] done_tasks
int32[] done_workers
