# geometry_msgs/msg/Pose as ROS 2 defines it.
Point position
Quaternion orientation
