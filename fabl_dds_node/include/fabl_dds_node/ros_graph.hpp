#pragma once
/// @file ros_graph.hpp
/// A ROS 2 node on the graph, as rmw_fastrtps presents one, so that `ros2 node list` and `ros2 node info`
/// show this workspace's executables: the participant announces its ROS nodes on the `ros_discovery_info`
/// topic (rmw_dds_common/msg/ParticipantEntitiesInfo; reliable, transient local, keep last 1, no "rt/"
/// prefix) with each node's name, namespace and the GIDs of its readers and writers, and publishes it again
/// whenever they change. Like every rmw participant it also reads the topic.

#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include "fabl_dds_node/node_name.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

namespace fabl_dds_node
{

/// The DDS topic and type of ROS 2's graph information.
inline constexpr const char * kRosDiscoveryTopic = "ros_discovery_info";

/// The GID of a DDS entity (its GUID: 12-byte prefix and 4-byte entity id, zero-padded to the
/// distribution's Gid size).
rmw_dds_common::msg::Gid to_gid(const eprosima::fastrtps::rtps::GUID_t & guid);

class RosGraphNode
{
public:
  /// Creates the ros_discovery_info writer and reader on @p participant (which must outlive this) and
  /// announces @p node with no endpoints yet. @throws fabl_core::FablError when Fast DDS refuses.
  RosGraphNode(eprosima::fastdds::dds::DomainParticipant * participant, NodeName node);
  ~RosGraphNode();
  RosGraphNode(const RosGraphNode &) = delete;
  RosGraphNode & operator=(const RosGraphNode &) = delete;

  /// The node's endpoints, as they are created and before they are deleted; each call republishes.
  void add(const eprosima::fastdds::dds::DataReader * reader);
  void add(const eprosima::fastdds::dds::DataWriter * writer);
  void remove(const eprosima::fastdds::dds::DataReader * reader);
  void remove(const eprosima::fastdds::dds::DataWriter * writer);

  const NodeName & node() const {return node_;}
  /// What was last published.
  rmw_dds_common::msg::ParticipantEntitiesInfo info() const;

private:
  void publish();

  eprosima::fastdds::dds::DomainParticipant * participant_;
  NodeName node_;
  mutable std::mutex mutex_;
  rmw_dds_common::msg::ParticipantEntitiesInfo info_;
  eprosima::fastdds::dds::DataWriter * writer_{nullptr};
  eprosima::fastdds::dds::DataReader * reader_{nullptr};
};

}  // namespace fabl_dds_node
