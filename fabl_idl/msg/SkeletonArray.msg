# All persons of one frame: trackers publish per frame.
std_msgs/Header header
Skeleton[] skeletons
