# geometry_msgs/msg/TransformStamped as ROS 2 defines it: header.frame_id is the parent frame.
std_msgs/Header header
string child_frame_id
Transform transform
