# tf2_msgs/msg/TFMessage as ROS 2 defines it (ros2/geometry2): what /tf and /tf_static carry.
geometry_msgs/TransformStamped[] transforms
