# The 12 body capsules of thesis fig. 6.4 (tandem's model/human_body.hpp order), robot base
# frame, m: segment a-b, radius, usable or not.
std_msgs/Header header
geometry_msgs/Point[12] a
geometry_msgs/Point[12] b
float64[12] radius
bool[12] valid
bool known
# What the safety barrier needs beside them (eq. 6.22) and the tracking's verdict: end-point
# velocities (m/s) and accelerations (m/s^2); age (s) of the older end's data, +inf when never
# measured; a part guarded by its grown last capsule (LostPartGuard): radius rate (m/s) and
# acceleration (m/s^2); the guard's counts.
geometry_msgs/Vector3[12] velocity_a
geometry_msgs/Vector3[12] velocity_b
geometry_msgs/Vector3[12] acceleration_a
geometry_msgs/Vector3[12] acceleration_b
float64[12] age
float64[12] radius_rate
float64[12] radius_acceleration
bool[12] guarded
int32 guarded_parts
float64 max_growth
bool guard_tripped
