# The 12 body capsules of thesis fig. 6.4 (tandem's model/human_body.hpp order), robot base
# frame, m: segment a-b, radius, usable or not.
std_msgs/Header header
geometry_msgs/Point[12] a
geometry_msgs/Point[12] b
float64[12] radius
bool[12] valid
bool known
