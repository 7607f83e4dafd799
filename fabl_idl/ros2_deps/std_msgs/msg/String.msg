# std_msgs/msg/String as ROS 2 defines it (ros2/common_interfaces): what the talker demo publishes, and what
# the rosbag2 test bags hold.
string data
