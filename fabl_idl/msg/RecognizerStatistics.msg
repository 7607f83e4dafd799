# Counters of a running recogniser since it started, published periodically.
std_msgs/Header header
string[] class_names               # the model's classes, the order of Behavior.scores
uint64 skeletons_received          # person-frames received
uint64 frames_accepted             # person-frames that entered a window
uint64 behaviors_published
uint64 dropped_wrong_joint_count   # positions not 3 x the layout's joints
uint64 dropped_unknown_layout      # layout name not the model's
uint64 dropped_non_finite          # NaN or infinite coordinate or timestamp
uint64 dropped_timestamp_backwards # older than the person's previous frame
uint64 dropped_duplicate           # same timestamp as the person's previous frame
uint64 dropped_deserialization     # samples that could not be read at all
uint32 persons_tracked             # persons with a window now
uint64 persons_timed_out           # persons forgotten after person_timeout without frames
