# std_msgs/msg/ColorRGBA as ROS 2 defines it: each channel 0..1.
float32 r
float32 g
float32 b
float32 a
