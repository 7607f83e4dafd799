# geometry_msgs/msg/Point as ROS 2 defines it (ros2/common_interfaces).
float64 x
float64 y
float64 z
