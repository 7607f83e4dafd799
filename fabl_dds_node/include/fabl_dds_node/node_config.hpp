#pragma once
/// @file node_config.hpp
/// Settings of fabl_dds_node, read from a ROS 2 parameter file and command-line overrides.

#include <string>
#include <utility>
#include <vector>

#include "fabl_core/streaming/streaming_recognizer.hpp"

#include "fabl_dds_node/node_name.hpp"

namespace fabl_dds_node
{

/// The QoS of one topic, in ROS 2's terms.
struct TopicQos
{
  std::string reliability{"reliable"};   ///< reliable | best_effort
  std::string durability{"volatile"};    ///< volatile | transient_local
  int depth{10};                         ///< keep-last history depth
};

struct NodeConfig
{
  std::string model;                                   ///< model file written by `fabl train` (required)
  std::string skeleton_topic{"/fabl/skeletons"};       ///< ROS topic name; DDS topic "rt" + name
  /// What the node reads (tracker_input.hpp): "skeletons" (fabl_idl/SkeletonArray), "azure_kinect_markers"
  /// (the Azure Kinect ROS driver's MarkerArray) or "openni_tf" (an OpenNI tracker's tf2 frames).
  std::string input{"skeletons"};
  /// The input's topic; empty: skeleton_topic for skeletons, /body_tracking_data, /tf for the trackers.
  std::string input_topic;
  /// RViz's picture of the decisions (visualization_msgs/MarkerArray): each person's skeleton, a label with
  /// the behaviour and score, and the joints coloured by the learned importance of the recognised class.
  bool publish_markers{true};
  std::string markers_topic{"/fabl/markers"};
  double marker_lifetime{0.5};                         ///< s a person's markers stay without a new decision
  /// s between looks at the model file; a changed file (once it has stopped changing) is loaded and swapped
  /// in without losing tracked persons. 0: never.
  double model_check_period{1.0};
  std::string behavior_topic{"/fabl/behaviors"};
  std::string statistics_topic{"/fabl/statistics"};
  double statistics_period{1.0};                       ///< s between statistics messages
  double warning_period{5.0};                          ///< s between repeated warnings about bad input
  bool publish_rejected{true};                         ///< also publish decisions below the thresholds, as "none"
  /// Which decisions to print: "changes" (when a person's label changes), "all", or "none".
  std::string log_behaviors{"changes"};
  /// Each person's stamps are mapped onto the receive clock by its first frame; a later frame whose stamp
  /// lies further than this from where that mapping puts it is dropped (stamp_out_of_range), for that
  /// person only, so that one tracker's faulty clock disturbs no one else. s; 0: no check.
  double max_stamp_skew{5.0};
  /// Persons tracked at once; a new person beyond it is dropped (too_many_persons), never a tracked one
  /// evicted. Each costs ~100 KB of window.
  int max_persons{256};
  /// header.frame_id longer than this is dropped (frame_id_too_long): it is copied into every behaviour.
  int max_frame_id_length{256};
  /// Where recognition and publishing run: "worker", a thread of the node's own, fed through a queue by the
  /// DDS listener, which only takes samples (a slow publish or a burst never holds up Fast DDS's receive
  /// thread); or "listener", on Fast DDS's receive thread itself (one hand-over less, kept for comparison).
  std::string processing_thread{"worker"};
  /// Skeleton messages the worker's queue holds; a message arriving when it is full is dropped (queue_full)
  /// and counted, each of its skeletons.
  int input_queue_depth{64};
  fabl_core::StreamingSettings streaming;
  /// ROS 2's sensor-data profile for skeletons, its default profile for behaviours and statistics.
  TopicQos skeleton_qos{"best_effort", "volatile", 5};
  TopicQos behavior_qos{"reliable", "volatile", 10};

  /// The topic the node subscribes to (input_topic, or the input's conventional one).
  std::string effective_input_topic() const;

  /// @throws fabl_core::ConfigError naming the key and the value.
  void validate() const;
};

/// Reads `<node>: ros__parameters: {...}` from @p path, where <node> is, as in ROS 2, the node's fully
/// qualified name (/ns/name), its name, or the wildcard /** (the first of them the file has). Nested maps are flattened into dotted
/// keys (qos.skeletons.depth) as ROS 2 does; every key must be known.
/// @throws fabl_core::ConfigError naming the file, line and key.
NodeConfig load_node_config(const std::string & path, const NodeName & node = {"fabl_dds_node", "/"});

/// Applies "key:=value" (ROS 2's syntax) or "key=value"; the value is parsed as YAML.
/// @throws fabl_core::ConfigError naming the key.
void apply_override(NodeConfig & config, const std::string & assignment);

/// What a command line gives: the parameter file @p config_file (empty: the defaults), then each of
/// @p overrides (key:=value) in order, then @p model (a path taken as it is, not parsed) when not empty;
/// validated. Shared by fabl_dds_node and the processes that host the recogniser themselves
/// (fabl_baxter_bridge --recognizer).
/// @throws fabl_core::ConfigError naming the file, line or key.
NodeConfig resolve_node_config(
  const std::string & config_file, const std::vector<std::string> & overrides, const std::string & model = "",
  const NodeName & node = {"fabl_dds_node", "/"});

/// Every key the node understands, with a one-line description, for --help and the README.
std::vector<std::pair<std::string, std::string>> node_config_keys();

/// "/fabl/skeletons" -> "rt/fabl/skeletons", as ROS 2 names DDS topics.
/// @throws fabl_core::ConfigError for a name that is not an absolute ROS topic name.
std::string dds_topic_name(const std::string & ros_topic);

}  // namespace fabl_dds_node
