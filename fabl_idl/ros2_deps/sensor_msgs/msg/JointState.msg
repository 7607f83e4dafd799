# sensor_msgs/msg/JointState as ROS 2 defines it (ros2/common_interfaces), restated field for field: the
# state of a set of joints at one time. Each joint by its name; the arrays are of the same length, or empty.
std_msgs/Header header
string[] name
float64[] position   # rad or m
float64[] velocity   # rad/s or m/s
float64[] effort     # Nm or N
