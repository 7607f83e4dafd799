# Commands to fabl_baxter_bridge: stop (halt all streaming at once) or reset (restart the task).
std_msgs/Header header
string command
