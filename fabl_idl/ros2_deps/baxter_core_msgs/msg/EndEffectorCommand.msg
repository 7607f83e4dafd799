# Baxter's end-effector (gripper) command (baxter_core_msgs/EndEffectorCommand). command is e.g. grip,
# release, calibrate; args a JSON object; sender names the commanding node.
uint32 id
string command
string args
string sender
# The SDK calls the last field sequence, an IDL keyword that fastddsgen rejects; the name is not on the
# wire (plain CDR carries values in order), so sequence_number is wire-identical.
uint32 sequence_number
