# builtin_interfaces/msg/Duration as ROS 2 defines it: sec may be negative; nanosec < 1e9.
int32 sec
uint32 nanosec
