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
uint64 dropped_invalid_stamp       # nanosec of 1e9 or more, or negative seconds
uint64 dropped_stamp_out_of_range  # stamped far (max_stamp_skew) from the person's own clock
uint64 dropped_frame_id_too_long   # header.frame_id longer than max_frame_id_length
uint64 dropped_too_many_persons    # a new person while max_persons were tracked
uint64 dropped_queue_full          # skeletons of a message that found the node's input queue full
uint64 dropped_bad_marker_id       # tracker markers whose id encodes no body joint (Azure Kinect input)
uint64 dropped_incomplete_skeleton # tracker bodies without all their joints (a marker or TF frame missing)
uint64 samples_lost                # samples DDS reports lost before the reader got them (not received)
uint32 persons_tracked             # persons with a window now
uint64 persons_timed_out           # persons forgotten after person_timeout without frames
uint64 model_reloads              # models swapped in while running (the model file changed)
