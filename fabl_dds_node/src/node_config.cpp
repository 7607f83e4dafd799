#include "fabl_dds_node/node_config.hpp"


#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/tracker_input.hpp"

namespace fabl_dds_node
{

using fabl_core::ConfigError;

namespace
{

using Setter = std::function<void(NodeConfig &, const YAML::Node &)>;

template<typename T>
T scalar(const YAML::Node & v, const std::string & key, const char * expected)
{
  if (!v.IsScalar()) {throw ConfigError("key '" + key + "': expected " + expected);}
  try {
    return v.as<T>();
  } catch (const YAML::Exception &) {
    throw ConfigError("key '" + key + "': value '" + v.Scalar() + "' is not " + expected);
  }
}

struct Key
{
  const char * description;
  Setter set;
};

const std::map<std::string, Key> & keys()
{
  static const std::map<std::string, Key> k = {
    {"model", {"model file written by `fabl train` (required)",
        [](NodeConfig & c, const YAML::Node & v) {c.model = scalar<std::string>(v, "model", "a path");}}},
    {"skeleton_topic", {"ROS topic of fabl_idl/msg/SkeletonArray input",
        [](NodeConfig & c, const YAML::Node & v) {c.skeleton_topic = scalar<std::string>(v, "skeleton_topic", "a topic name");}}},
    {"input", {"what the node reads: skeletons (fabl_idl/SkeletonArray), azure_kinect_markers (the Azure Kinect ROS driver's MarkerArray) or openni_tf (an OpenNI tracker's tf2 frames)",
        [](NodeConfig & c, const YAML::Node & v) {c.input = scalar<std::string>(v, "input", "a string");}}},
    {"input_topic", {"the input's topic; empty: skeleton_topic for skeletons, /body_tracking_data or /tf for the trackers",
        [](NodeConfig & c, const YAML::Node & v) {c.input_topic = scalar<std::string>(v, "input_topic", "a topic name");}}},
    {"publish_markers", {"publish RViz markers (visualization_msgs/MarkerArray) of each person's skeleton and decision",
        [](NodeConfig & c, const YAML::Node & v) {c.publish_markers = scalar<bool>(v, "publish_markers", "true or false");}}},
    {"markers_topic", {"ROS topic of the RViz markers",
        [](NodeConfig & c, const YAML::Node & v) {c.markers_topic = scalar<std::string>(v, "markers_topic", "a topic name");}}},
    {"marker_lifetime", {"seconds a person's markers stay in RViz without a new decision",
        [](NodeConfig & c, const YAML::Node & v) {c.marker_lifetime = scalar<double>(v, "marker_lifetime", "a number");}}},
    {"model_check_period", {"seconds between looks at the model file: a changed model is loaded and swapped in, tracked persons kept; 0: never",
        [](NodeConfig & c, const YAML::Node & v) {c.model_check_period = scalar<double>(v, "model_check_period", "a number");}}},
    {"behavior_topic", {"ROS topic of fabl_idl/msg/Behavior output",
        [](NodeConfig & c, const YAML::Node & v) {c.behavior_topic = scalar<std::string>(v, "behavior_topic", "a topic name");}}},
    {"statistics_topic", {"ROS topic of fabl_idl/msg/RecognizerStatistics output",
        [](NodeConfig & c, const YAML::Node & v) {c.statistics_topic = scalar<std::string>(v, "statistics_topic", "a topic name");}}},
    {"statistics_period", {"seconds between statistics messages",
        [](NodeConfig & c, const YAML::Node & v) {c.statistics_period = scalar<double>(v, "statistics_period", "a number");}}},
    {"warning_period", {"seconds between repeated warnings about bad input",
        [](NodeConfig & c, const YAML::Node & v) {c.warning_period = scalar<double>(v, "warning_period", "a number");}}},
    {"publish_rejected", {"publish decisions below the thresholds with label none (true) or drop them",
        [](NodeConfig & c, const YAML::Node & v) {c.publish_rejected = scalar<bool>(v, "publish_rejected", "true or false");}}},
    {"log_behaviors", {"print decisions: changes (a person's label changed), all, or none",
        [](NodeConfig & c, const YAML::Node & v) {c.log_behaviors = scalar<std::string>(v, "log_behaviors", "a string");}}},
    {"window_frames", {"sliding window length in frames (when window_seconds is 0)",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.window_frames = scalar<int>(v, "window_frames", "an integer");}}},
    {"window_seconds", {"sliding window length in seconds; 0 uses window_frames",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.window_seconds = scalar<double>(v, "window_seconds", "a number");}}},
    {"min_frames", {"frames needed before the first decision; 0: a full window",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.min_frames = scalar<int>(v, "min_frames", "an integer");}}},
    {"stride", {"decide every stride-th frame of a person",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.stride = scalar<int>(v, "stride", "an integer");}}},
    {"min_score", {"reject (label none) when the best score is below this",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.min_score = scalar<double>(v, "min_score", "a number");}}},
    {"min_margin", {"reject when best minus second-best score is below this",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.min_margin = scalar<double>(v, "min_margin", "a number");}}},
    {"max_stamp_skew", {"s a frame's stamp may stray from the person's own clock mapping before it is dropped; 0: no check",
        [](NodeConfig & c, const YAML::Node & v) {c.max_stamp_skew = scalar<double>(v, "max_stamp_skew", "a number");}}},
    {"max_persons", {"persons tracked at once; a new person beyond it is dropped",
        [](NodeConfig & c, const YAML::Node & v) {c.max_persons = scalar<int>(v, "max_persons", "an integer");}}},
    {"max_frame_id_length", {"longest header.frame_id accepted (it is copied into every behaviour)",
        [](NodeConfig & c, const YAML::Node & v) {c.max_frame_id_length = scalar<int>(v, "max_frame_id_length", "an integer");}}},
    {"processing_thread", {"worker (a thread of the node's own, fed by the DDS listener) | listener (Fast DDS's receive thread)",
        [](NodeConfig & c, const YAML::Node & v) {c.processing_thread = scalar<std::string>(v, "processing_thread", "a string");}}},
    {"input_queue_depth", {"skeleton messages the worker's queue holds; a message beyond it is dropped (queue_full)",
        [](NodeConfig & c, const YAML::Node & v) {c.input_queue_depth = scalar<int>(v, "input_queue_depth", "an integer");}}},
    {"person_timeout", {"seconds without frames after which a person is forgotten",
        [](NodeConfig & c, const YAML::Node & v) {c.streaming.person_timeout = scalar<double>(v, "person_timeout", "a number");}}},
    {"qos.skeletons.reliability", {"reliable | best_effort",
        [](NodeConfig & c, const YAML::Node & v) {c.skeleton_qos.reliability = scalar<std::string>(v, "qos.skeletons.reliability", "a string");}}},
    {"qos.skeletons.durability", {"volatile | transient_local",
        [](NodeConfig & c, const YAML::Node & v) {c.skeleton_qos.durability = scalar<std::string>(v, "qos.skeletons.durability", "a string");}}},
    {"qos.skeletons.depth", {"keep-last depth",
        [](NodeConfig & c, const YAML::Node & v) {c.skeleton_qos.depth = scalar<int>(v, "qos.skeletons.depth", "an integer");}}},
    {"qos.behaviors.reliability", {"reliable | best_effort (also for statistics)",
        [](NodeConfig & c, const YAML::Node & v) {c.behavior_qos.reliability = scalar<std::string>(v, "qos.behaviors.reliability", "a string");}}},
    {"qos.behaviors.durability", {"volatile | transient_local",
        [](NodeConfig & c, const YAML::Node & v) {c.behavior_qos.durability = scalar<std::string>(v, "qos.behaviors.durability", "a string");}}},
    {"qos.behaviors.depth", {"keep-last depth",
        [](NodeConfig & c, const YAML::Node & v) {c.behavior_qos.depth = scalar<int>(v, "qos.behaviors.depth", "an integer");}}},
  };
  return k;
}

/// ROS 2's form, qos_overrides.<topic>.<publisher|subscription>.<policy>, for this node's two
/// configurable endpoints (the statistics share the behaviours' QoS, as they share qos.behaviors).
/// Returns false for any other key.
bool set_qos_override(NodeConfig & c, const std::string & key, const YAML::Node & value)
{
  const std::string prefix = "qos_overrides.";
  if (key.rfind(prefix, 0) != 0) {return false;}
  // A ROS topic name has no dots, so the last two dots end the topic and the entity kind.
  const std::string rest = key.substr(prefix.size());
  const auto p2 = rest.rfind('.');
  const auto p1 = p2 == std::string::npos || p2 == 0 ? std::string::npos : rest.rfind('.', p2 - 1);
  if (p1 == std::string::npos) {
    throw ConfigError("key '" + key + "': expected qos_overrides.<topic>.<publisher|subscription>.<policy>");
  }
  const std::string topic = rest.substr(0, p1), entity = rest.substr(p1 + 1, p2 - p1 - 1), policy = rest.substr(p2 + 1);
  TopicQos * q = nullptr;
  if (topic == c.effective_input_topic() && entity == "subscription") {
    q = &c.skeleton_qos;
  } else if (topic == c.behavior_topic && entity == "publisher") {
    q = &c.behavior_qos;
  } else {
    throw ConfigError("key '" + key + "': this node's endpoints are the subscription " + c.effective_input_topic() +
      " and the publisher " + c.behavior_topic + " (the statistics publisher shares its QoS)");
  }
  if (policy == "reliability") {
    q->reliability = scalar<std::string>(value, key, "reliable or best_effort");
  } else if (policy == "durability") {
    q->durability = scalar<std::string>(value, key, "volatile or transient_local");
  } else if (policy == "depth") {
    q->depth = scalar<int>(value, key, "an integer");
  } else if (policy == "history") {
    const auto h = scalar<std::string>(value, key, "keep_last");
    if (h != "keep_last") {throw ConfigError("key '" + key + "': '" + h + "': only keep_last is supported");}
  } else {
    throw ConfigError("key '" + key + "': unknown policy '" + policy + "' (known: reliability, durability, history, depth)");
  }
  return true;
}

void set_key(NodeConfig & c, const std::string & key, const YAML::Node & value)
{
  if (set_qos_override(c, key, value)) {return;}
  const auto it = keys().find(key);
  if (it == keys().end()) {
    std::string known;
    for (const auto & kv : keys()) {known += (known.empty() ? "" : ", ") + kv.first;}
    throw ConfigError("unknown key '" + key + "' (known: " + known + ")");
  }
  it->second.set(c, value);
}

/// Deepest nesting of parameter maps (qos_overrides./topic.publisher.depth is the deepest key: 4). Deeper
/// means a mistake, or an alias that refers to itself, which would otherwise recurse without end.
constexpr int kMaxParameterDepth = 8;

void flatten(const YAML::Node & node, const std::string & prefix, std::vector<std::pair<std::string, YAML::Node>> & out,
  int depth = 0)
{
  if (depth > kMaxParameterDepth) {
    throw ConfigError("key '" + prefix + "': parameters nested deeper than " + std::to_string(kMaxParameterDepth) +
      " levels (an alias that contains itself?)");
  }
  for (const auto & kv : node) {
    if (!kv.first.IsScalar()) {throw ConfigError("key under '" + prefix + "': expected a name, not a list or map");}
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap()) {flatten(kv.second, key, out, depth + 1);} else {out.emplace_back(key, kv.second);}
  }
}

void check_qos(const TopicQos & q, const std::string & prefix)
{
  if (q.reliability != "reliable" && q.reliability != "best_effort") {
    throw ConfigError("key '" + prefix + ".reliability': '" + q.reliability + "' is not reliable or best_effort");
  }
  if (q.durability != "volatile" && q.durability != "transient_local") {
    throw ConfigError("key '" + prefix + ".durability': '" + q.durability + "' is not volatile or transient_local");
  }
  if (q.depth < 1 || q.depth > 100000) {
    throw ConfigError("key '" + prefix + ".depth': " + std::to_string(q.depth) + " is not in 1..100000");
  }
}

}  // namespace

std::string dds_topic_name(const std::string & ros_topic)
{
  static const std::regex valid(R"(/[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)");
  if (!std::regex_match(ros_topic, valid)) {
    throw ConfigError("topic '" + ros_topic + "' is not an absolute ROS topic name (e.g. /fabl/skeletons)");
  }
  return "rt" + ros_topic;
}

std::string NodeConfig::effective_input_topic() const
{
  if (!input_topic.empty()) {return input_topic;}
  const auto kind = parse_input_kind(input);
  return kind == InputKind::skeletons ? skeleton_topic : conventional_topic(kind);
}

void NodeConfig::validate() const
{
  if (model.empty()) {throw ConfigError("key 'model': no model file given");}
  parse_input_kind(input);
  dds_topic_name(skeleton_topic);
  dds_topic_name(effective_input_topic());
  dds_topic_name(markers_topic);
  if (!(model_check_period >= 0.0) || !std::isfinite(model_check_period)) {
    throw ConfigError("key 'model_check_period': must be >= 0 seconds (0: never)");
  }
  if (!(marker_lifetime > 0.0) || !std::isfinite(marker_lifetime)) {
    throw ConfigError("key 'marker_lifetime': must be > 0 seconds");
  }
  dds_topic_name(behavior_topic);
  dds_topic_name(statistics_topic);
  if (!(statistics_period > 0.0)) {throw ConfigError("key 'statistics_period': must be > 0 seconds");}
  if (!(warning_period >= 0.0)) {throw ConfigError("key 'warning_period': must be >= 0 seconds");}
  if (!(max_stamp_skew >= 0.0) || !std::isfinite(max_stamp_skew)) {
    throw ConfigError("key 'max_stamp_skew': must be >= 0 seconds (0: no check)");
  }
  if (max_persons < 1 || max_persons > 100000) {throw ConfigError("key 'max_persons': must be in 1..100000");}
  if (max_frame_id_length < 0 || max_frame_id_length > 65536) {
    throw ConfigError("key 'max_frame_id_length': must be in 0..65536");
  }
  if (processing_thread != "worker" && processing_thread != "listener") {
    throw ConfigError("key 'processing_thread': '" + processing_thread + "' is not worker or listener");
  }
  if (input_queue_depth < 1 || input_queue_depth > 65536) {throw ConfigError("key 'input_queue_depth': must be in 1..65536");}
  if (log_behaviors != "changes" && log_behaviors != "all" && log_behaviors != "none") {
    throw ConfigError("key 'log_behaviors': '" + log_behaviors + "' is not changes, all or none");
  }
  check_qos(skeleton_qos, "qos.skeletons");
  check_qos(behavior_qos, "qos.behaviors");
  try {
    streaming.validate();
  } catch (const ConfigError & e) {
    // "streaming setting 'stride' = 0: ..." -> name it as the parameter key it came from.
    std::string what = e.what();
    const std::string prefix = "streaming setting ";
    if (what.rfind(prefix, 0) == 0) {what = "key " + what.substr(prefix.size());}
    throw ConfigError(what);
  }
}

namespace
{

NodeConfig load_node_config_unguarded(const std::string & path, const NodeName & node)
{
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile &) {
    throw ConfigError(path + ": cannot open the parameter file");
  } catch (const YAML::ParserException & e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  YAML::Node params;
  for (const std::string & key : {node.fully_qualified(), node.name, std::string("/**")}) {
    if (root.IsMap() && root[key]) {
      params = root[key]["ros__parameters"];
      break;
    }
  }
  if (!params || !params.IsMap()) {
    throw ConfigError(path + ": expected '" + node.name + ": ros__parameters: {...}' (or " + node.fully_qualified() +
      " or /**)");
  }
  NodeConfig c;
  std::vector<std::pair<std::string, YAML::Node>> flat;
  try {
    flatten(params, "", flat);
  } catch (const ConfigError & e) {
    throw ConfigError(path + ": " + e.what());
  }
  // qos_overrides name topics: after the topics themselves are set, wherever they stand in the file. (Two
  // passes rather than a reordering: assigning a YAML::Node writes into the node it refers to.)
  for (const bool overrides : {false, true}) {
    for (const auto & [key, value] : flat) {
      if ((key.rfind("qos_overrides.", 0) == 0) != overrides) {continue;}
      try {
        set_key(c, key, value);
      } catch (const ConfigError & e) {
        throw ConfigError(path + ":" + std::to_string(value.Mark().line + 1) + ": " + e.what());
      }
    }
  }
  // A relative model path is relative to the parameter file, so that a config folder can travel.
  if (!c.model.empty() && c.model[0] != '/') {
    const auto slash = path.find_last_of('/');
    if (slash != std::string::npos) {c.model = path.substr(0, slash + 1) + c.model;}
  }
  return c;
}

}  // namespace

NodeConfig load_node_config(const std::string & path, const NodeName & node)
{
  // Whatever shape the file has, the result is a ConfigError naming it, never an exception of yaml-cpp's.
  try {
    return load_node_config_unguarded(path, node);
  } catch (const YAML::Exception & e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": unexpected YAML structure: " + e.msg);
  }
}

void apply_override(NodeConfig & c, const std::string & assignment)
{
  auto pos = assignment.find(":=");
  std::size_t skip = 2;
  if (pos == std::string::npos) {
    pos = assignment.find('=');
    skip = 1;
  }
  if (pos == std::string::npos || pos == 0) {
    throw ConfigError("override '" + assignment + "': expected key:=value");
  }
  const std::string key = assignment.substr(0, pos);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(pos + skip));
  } catch (const YAML::Exception &) {
    throw ConfigError("override '" + assignment + "': the value is not valid YAML");
  }
  if (!value.IsDefined() || value.IsNull()) {value = YAML::Node(std::string());}
  set_key(c, key, value);
}

NodeConfig resolve_node_config(
  const std::string & config_file, const std::vector<std::string> & overrides, const std::string & model,
  const NodeName & node)
{
  NodeConfig config = config_file.empty() ? NodeConfig{} : load_node_config(config_file, node);
  for (const auto & o : overrides) {apply_override(config, o);}
  if (!model.empty()) {config.model = model;}
  config.validate();
  return config;
}

std::vector<std::pair<std::string, std::string>> node_config_keys()
{
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto & kv : keys()) {out.emplace_back(kv.first, kv.second.description);}
  out.emplace_back("qos_overrides.<skeleton_topic>.subscription.<policy>",
    "ROS 2's form of the qos.skeletons keys; policy: reliability, durability, history (keep_last), depth");
  out.emplace_back("qos_overrides.<behavior_topic>.publisher.<policy>",
    "ROS 2's form of the qos.behaviors keys (the statistics share them)");
  return out;
}

}  // namespace fabl_dds_node
