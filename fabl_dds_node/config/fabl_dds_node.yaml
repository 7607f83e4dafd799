# Parameters of fabl_dds_node (ROS 2 parameter-file layout). Every key: `fabl_dds_node --list-parameters`.
# Use: fabl_dds_node --config config/fabl_dds_node.yaml -p model:=/path/model.yaml
fabl_dds_node:
  ros__parameters:
    model: ""                       # model file written by `fabl train` (required; relative to this file)
    input: skeletons                # skeletons (fabl_idl/SkeletonArray) | azure_kinect_markers | openni_tf
    input_topic: ""                 # "": skeleton_topic, /body_tracking_data or /tf by input
    skeleton_topic: /fabl/skeletons # fabl_idl/msg/SkeletonArray in
    behavior_topic: /fabl/behaviors # fabl_idl/msg/Behavior out
    statistics_topic: /fabl/statistics
    publish_markers: true           # RViz markers (visualization_msgs/MarkerArray) of every decision
    markers_topic: /fabl/markers
    marker_lifetime: 0.5            # s the markers stay without a new decision (they vanish with the person)
    model_check_period: 1.0         # s between looks at the model file: a new model is swapped in; 0: never
    statistics_period: 1.0          # s
    warning_period: 5.0             # s between repeated warnings about bad input
    publish_rejected: true          # publish decisions below the thresholds as label none
    log_behaviors: changes          # print decisions: changes (of a person's label), all, none
    window_frames: 45               # 1.5 s at 30 Hz
    window_seconds: 0.0             # > 0: a window in seconds instead of frames
    min_frames: 0                   # 0: decide once the window is full
    stride: 1                       # decide every frame
    min_score: 0.3                  # reject below this best score (one-hot targets: ~1 is a clear match)
    min_margin: 0.1                 # reject when best - second best is below this
    person_timeout: 1.0             # s without frames before a person is forgotten (on the receive clock)
    max_stamp_skew: 5.0             # s a frame's stamp may stray from its person's own clock; 0: no check
    max_persons: 256                # persons tracked at once; newcomers beyond it are dropped
    max_frame_id_length: 256        # longest header.frame_id (it is copied into every behaviour)
    processing_thread: worker       # worker (the node's own thread) | listener (Fast DDS's receive thread)
    input_queue_depth: 64           # skeleton messages queued for the worker; beyond it: dropped, counted
    qos:
      skeletons: {reliability: best_effort, durability: volatile, depth: 5}   # ROS 2 sensor data
      behaviors: {reliability: reliable, durability: volatile, depth: 10}     # ROS 2 default
