# visualization_msgs/msg/MarkerArray as ROS 2 defines it.
Marker[] markers
