#pragma once
/// @file dds_participant.hpp
/// The one place where this workspace creates and deletes DDS entities. A DdsParticipant owns a
/// DomainParticipant set up from the ROS 2 environment (participant_setup.hpp) and everything created in
/// it: one publisher, one subscriber, topics under ROS 2's names ("rt/" + name), readers and writers with
/// ROS 2's QoS. Every return code is checked (a FablError names the owner and the entity), and deletion runs
/// in the one right order: readers first (Fast DDS calls a reader's listener under the reader's lock, so
/// deleting it waits for a running callback), the ROS graph left, the other entities, the participant.

#include <map>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fabl_dds_node/node_config.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/ros_graph.hpp"

namespace fabl_dds_node
{

/// A type support of a generated type: `type_support<fabl_idl::msg::BehaviorPubSubType>()`.
template<typename PubSubType>
eprosima::fastdds::dds::TypeSupport type_support()
{
  return eprosima::fastdds::dds::TypeSupport(new PubSubType());
}

class DdsParticipant
{
public:
  /// Whether the participant holds a ROS node on the graph (ros_graph.hpp): the executables do, so that
  /// `ros2 node list` shows them; test and benchmark peers need not.
  enum class Graph {announce, hidden};

  /// @p owner names the program or component in error messages ("fabl_baxter_bridge: could not create ...").
  /// @throws fabl_core::FablError when Fast DDS refuses the participant.
  DdsParticipant(const ParticipantOptions & options, std::string owner, Graph graph = Graph::announce);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant &) = delete;
  DdsParticipant & operator=(const DdsParticipant &) = delete;

  /// The topic of ROS 2 name @p ros_name ("/fabl/skeletons" becomes "rt/fabl/skeletons"), created on first
  /// use; the type is registered under its name once (a later type support of the same name is not needed).
  eprosima::fastdds::dds::Topic & topic(const std::string & ros_name, const eprosima::fastdds::dds::TypeSupport & type);
  eprosima::fastdds::dds::DataWriter & writer(
    const std::string & ros_name, const eprosima::fastdds::dds::TypeSupport & type, const TopicQos & qos);
  /// @p listener must stay valid until delete_readers() or the destructor. It may be called before this
  /// returns (a writer already discovered matches at once), so it must not depend on the returned reader
  /// having been stored: one listener per reader (SampleListener) rather than a dispatch on the pointer.
  eprosima::fastdds::dds::DataReader & reader(
    const std::string & ros_name, const eprosima::fastdds::dds::TypeSupport & type, const TopicQos & qos,
    eprosima::fastdds::dds::DataReaderListener * listener = nullptr,
    const eprosima::fastdds::dds::StatusMask & mask = eprosima::fastdds::dds::StatusMask::all());
  /// Deletes the readers created here: no listener of theirs runs after this returns. An owner whose
  /// members a listener uses calls it first in its destructor (the destructor calls it too, but later).
  void delete_readers();

  eprosima::fastdds::dds::Subscriber & subscriber() {return *subscriber_;}

private:
  template<typename T>
  T & check(T * entity, const std::string & what) const;
  void release();

  std::string owner_;
  eprosima::fastdds::dds::DomainParticipant * participant_{nullptr};
  eprosima::fastdds::dds::Publisher * publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber * subscriber_{nullptr};
  std::map<std::string, eprosima::fastdds::dds::TypeSupport> types_;
  std::map<std::string, eprosima::fastdds::dds::Topic *> topics_;
  std::unique_ptr<RosGraphNode> graph_;
};

}  // namespace fabl_dds_node
