# The layout of ROS 2's std_msgs/msg/Header, for builds without a ROS 2 installation.
builtin_interfaces/Time stamp
string frame_id
