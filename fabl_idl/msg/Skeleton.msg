# One tracked person in one frame, as a skeleton tracker publishes it.
std_msgs/Header header  # stamp: capture time of the frame; frame_id: the sensor frame of the positions
uint32 person_id        # the tracker's id of the person, stable while it is tracked
string layout           # joint layout name, e.g. openni15 (see config/layouts); empty: the model's layout
float64[] positions     # x, y, z of each joint in layout order, metres (3 values per joint)
float32[] confidence    # per joint, 0..1; empty when the tracker gives none
