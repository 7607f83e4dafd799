# visualization_msgs/msg/MeshFile as ROS 2 defines it (Humble and later).
string filename
uint8[] data
