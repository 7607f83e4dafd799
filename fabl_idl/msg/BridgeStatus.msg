# State of fabl_baxter_bridge: where the task is and why the last held behaviour did not trigger.
std_msgs/Header header
string task
uint32 step                # current step, 0-based; equals steps when the task is done
uint32 steps
string phase               # waiting, running, paused, stopped or done
string running_action      # empty unless phase is running
string last_trigger        # the behaviour that started the last action
string last_ignored        # why the last held behaviour did not trigger
uint32 wrong_triggers      # held behaviours that did not fit the current step
