#include "fabl_dds_node/bag_skeletons.hpp"

#include <algorithm>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/message_types.hpp"
#include "fabl_dds_node/tracker_input.hpp"

namespace fabl_dds_node
{

const std::vector<std::string> & skeleton_topic_types()
{
  static const std::vector<std::string> t = {"fabl_idl/msg/SkeletonArray", "visualization_msgs/msg/MarkerArray",
    "tf2_msgs/msg/TFMessage"};
  return t;
}

rosbag2::TopicInfo choose_skeleton_topic(const rosbag2::BagReader & bag, const std::string & requested,
  const std::string & name)
{
  const auto & types = skeleton_topic_types();
  const auto playable = [&](const rosbag2::TopicInfo & t) {
      return std::find(types.begin(), types.end(), t.type) != types.end();
    };
  const auto usual = [](const rosbag2::TopicInfo & t) {
      return t.name == "/fabl/skeletons" || t.name == "/body_tracking_data" || t.name == "/tf";
    };
  std::string listing;
  std::vector<const rosbag2::TopicInfo *> candidates, on_usual;
  for (const auto & t : bag.metadata().topics) {
    listing += "\n  " + t.name + " (" + t.type + ", " + std::to_string(t.message_count) + " messages)";
    if (playable(t)) {
      candidates.push_back(&t);
      if (usual(t)) {on_usual.push_back(&t);}
    }
  }
  if (!requested.empty()) {
    const auto * t = bag.topic(requested);
    if (!t) {throw fabl_core::FablError(name + ": no topic " + requested + "; it has:" + listing);}
    if (!playable(*t)) {
      throw fabl_core::FablError(name + ": topic " + requested + " is " + t->type + ", not SkeletonArray, MarkerArray or TFMessage");
    }
    return *t;
  }
  if (candidates.size() == 1) {return *candidates.front();}
  // Several (a recording of the node's own RViz markers too): the one on a tracker's usual topic.
  if (on_usual.size() == 1) {return *on_usual.front();}
  throw fabl_core::FablError(name + ": " + (candidates.empty() ? "no skeleton topic" : "several skeleton topics") +
          " (choose one with --bag-topic); it has:" + listing);
}

void for_each_skeleton_frame(rosbag2::BagReader & bag, const rosbag2::TopicInfo & topic,
  const std::function<void(std::int64_t, const fabl_idl::msg::SkeletonArray &)> & frame,
  std::size_t & undecodable, std::size_t & dropped)
{
  Sample sample(message_type(topic.type));
  OpenniTfAssembler tf;
  std::vector<InputDrop> drops;
  fabl_idl::msg::SkeletonArray converted;
  rosbag2::BagMessage m;
  while (bag.next(m)) {
    if (m.topic != topic.name) {continue;}
    if (!sample.deserialize(m.data)) {
      ++undecodable;
      continue;
    }
    if (topic.type == skeleton_topic_types()[0]) {
      frame(m.timestamp_ns, *static_cast<fabl_idl::msg::SkeletonArray *>(sample.get()));
      continue;
    }
    if (topic.type == skeleton_topic_types()[1]) {
      markers_to_skeletons(*static_cast<visualization_msgs::msg::MarkerArray *>(sample.get()), converted, drops);
    } else {
      tf.add(*static_cast<tf2_msgs::msg::TFMessage *>(sample.get()), converted, drops);
    }
    dropped += drops.size();
    drops.clear();
    if (!converted.skeletons().empty()) {frame(m.timestamp_ns, converted);}
  }
}

}  // namespace fabl_dds_node
