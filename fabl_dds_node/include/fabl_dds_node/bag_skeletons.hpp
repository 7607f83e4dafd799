#pragma once
/// @file bag_skeletons.hpp
/// The skeleton topic of a rosbag2 bag (SkeletonArray, the Azure Kinect driver's MarkerArray or an OpenNI
/// tracker's TFMessage), for fabl_replay --bag and fabl_label.

#include <functional>
#include <string>
#include <vector>

#include "fabl_dds_node/rosbag2/bag_reader.hpp"
#include "fabl_idl/msg/SkeletonArray.h"

namespace fabl_dds_node
{

/// The ROS 2 types a skeleton topic may have.
const std::vector<std::string> & skeleton_topic_types();

/// @p requested, or else the bag's only skeleton topic, or else the one on a tracker's usual topic
/// (/fabl/skeletons, /body_tracking_data, /tf). @throws fabl_core::FablError listing the bag's topics.
fabl_dds_node::rosbag2::TopicInfo choose_skeleton_topic(const rosbag2::BagReader & bag, const std::string & requested,
  const std::string & bag_name);

/// Calls @p frame with every message of @p topic converted to skeletons (trackers' messages in their
/// layouts, azure_kinect_32 or openni15), with the message's receive time in the bag. Messages that do not
/// decode are counted in @p undecodable; trackers' drops in @p dropped.
void for_each_skeleton_frame(rosbag2::BagReader & bag, const rosbag2::TopicInfo & topic,
  const std::function<void(std::int64_t receive_ns, const fabl_idl::msg::SkeletonArray & frame)> & frame,
  std::size_t & undecodable, std::size_t & dropped);

}  // namespace fabl_dds_node
