# The layout of ROS 2's builtin_interfaces/msg/Time, for builds without a ROS 2 installation.
int32 sec
uint32 nanosec
