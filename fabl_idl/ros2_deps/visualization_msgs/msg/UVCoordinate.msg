# visualization_msgs/msg/UVCoordinate as ROS 2 defines it (Humble and later).
float32 u
float32 v
