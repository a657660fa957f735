# The fused skeleton (thesis sec. 6.3), robot base frame, m. 17 joints in the order of
# tandem's model/skeleton.hpp (head, neck, pelvis, shoulder_left, elbow_left, wrist_left,
# hand_left, shoulder_right, elbow_right, wrist_right, hand_right, hip_left, knee_left,
# ankle_left, hip_right, knee_right, ankle_right).
std_msgs/Header header
geometry_msgs/Point[17] position
# orientation of the bone that starts at the joint (ends, for head, hands, ankles)
geometry_msgs/Quaternion[17] orientation
# the joints the fusion currently trusts
bool[17] valid
# false when the person is lost (treat as unknown)
bool known
# s since the newest camera measurement that went into the fusion
float64 age
