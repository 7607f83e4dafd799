# sensor_msgs/msg/CompressedImage as ROS 2 defines it (ros2/common_interfaces); Marker's texture is one.
std_msgs/Header header
string format
uint8[] data
