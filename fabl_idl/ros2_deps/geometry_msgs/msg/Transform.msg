# geometry_msgs/msg/Transform as ROS 2 defines it: from the child frame to the parent frame.
Vector3 translation
Quaternion rotation
