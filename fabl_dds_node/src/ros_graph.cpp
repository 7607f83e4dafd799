#include "fabl_dds_node/ros_graph.hpp"

#include <algorithm>
#include <cctype>

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"

namespace fabl_dds_node
{

namespace dds = eprosima::fastdds::dds;

namespace
{

/// ROS 2's graph QoS: the last announcement of each participant, kept for late joiners.
const TopicQos kGraphQos{"reliable", "transient_local", 1};

/// A token of a ROS name: letters, digits, underscores, not starting with a digit.
bool valid_token(const std::string & t)
{
  if (t.empty() || std::isdigit(static_cast<unsigned char>(t[0]))) {return false;}
  return std::all_of(t.begin(), t.end(), [](char c) {return std::isalnum(static_cast<unsigned char>(c)) || c == '_';});
}

template<typename Entity>
rmw_dds_common::msg::Gid gid_of(const Entity * e) {return to_gid(e->guid());}

void erase_gid(std::vector<rmw_dds_common::msg::Gid> & v, const rmw_dds_common::msg::Gid & g)
{
  v.erase(std::remove_if(v.begin(), v.end(), [&](const auto & x) {return x.data() == g.data();}), v.end());
}

}  // namespace

std::string NodeName::fully_qualified() const {return (ns == "/" ? "" : ns) + "/" + name;}

void NodeName::validate() const
{
  if (!valid_token(name)) {
    throw fabl_core::ConfigError("node name '" + name + "': expected letters, digits and underscores, not starting with a digit");
  }
  const auto bad_ns = [&](const char * why) {throw fabl_core::ConfigError("node namespace '" + ns + "': " + why);};
  if (ns.empty() || ns[0] != '/') {bad_ns("expected an absolute namespace, starting with /");}
  if (ns.size() > 1) {
    if (ns.back() == '/') {bad_ns("expected no trailing /");}
    std::size_t start = 1;
    while (start <= ns.size()) {
      const auto end = std::min(ns.find('/', start), ns.size());
      if (!valid_token(ns.substr(start, end - start))) {bad_ns("expected tokens of letters, digits and underscores between the /");}
      start = end + 1;
    }
  }
}

rmw_dds_common::msg::Gid to_gid(const eprosima::fastrtps::rtps::GUID_t & guid)
{
  rmw_dds_common::msg::Gid g;
  auto & d = g.data();
  d.fill(0);
  static_assert(sizeof(guid.guidPrefix.value) + sizeof(guid.entityId.value) <= sizeof(d), "a GUID fits a Gid");
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), d.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), d.begin() + sizeof(guid.guidPrefix.value));
  return g;
}

RosGraphNode::RosGraphNode(dds::DomainParticipant * participant, NodeName node)
: participant_(participant), node_(std::move(node))
{
  node_.validate();
  dds::TypeSupport type(new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw fabl_core::FablError("could not register type " + type.get_type_name());
  }
  // Several nodes of one process share the participant's topic.
  auto * description = participant_->lookup_topicdescription(kRosDiscoveryTopic);
  auto * topic = description ? dynamic_cast<dds::Topic *>(description) :
    participant_->create_topic(kRosDiscoveryTopic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  auto * publisher = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  auto * subscriber = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (topic && publisher) {writer_ = publisher->create_datawriter(topic, writer_qos(*publisher, kGraphQos));}
  if (topic && subscriber) {reader_ = subscriber->create_datareader(topic, reader_qos(*subscriber, kGraphQos));}
  if (!writer_ || !reader_) {throw fabl_core::FablError("could not create the ros_discovery_info writer and reader");}
  info_.gid(to_gid(participant_->guid()));
  rmw_dds_common::msg::NodeEntitiesInfo n;
  n.node_namespace(node_.ns);
  n.node_name(node_.name);
  info_.node_entities_info_seq().push_back(n);
  publish();
}

RosGraphNode::~RosGraphNode()
{
  // The node leaves the graph: an announcement without it (the participant's entities go with it).
  std::lock_guard<std::mutex> lock(mutex_);
  info_.node_entities_info_seq().clear();
  if (writer_) {writer_->write(&info_);}
}

void RosGraphNode::add(const dds::DataReader * r)
{
  std::lock_guard<std::mutex> lock(mutex_);
  info_.node_entities_info_seq().front().reader_gid_seq().push_back(gid_of(r));
  publish();
}

void RosGraphNode::add(const dds::DataWriter * w)
{
  std::lock_guard<std::mutex> lock(mutex_);
  info_.node_entities_info_seq().front().writer_gid_seq().push_back(gid_of(w));
  publish();
}

void RosGraphNode::remove(const dds::DataReader * r)
{
  std::lock_guard<std::mutex> lock(mutex_);
  erase_gid(info_.node_entities_info_seq().front().reader_gid_seq(), gid_of(r));
  publish();
}

void RosGraphNode::remove(const dds::DataWriter * w)
{
  std::lock_guard<std::mutex> lock(mutex_);
  erase_gid(info_.node_entities_info_seq().front().writer_gid_seq(), gid_of(w));
  publish();
}

rmw_dds_common::msg::ParticipantEntitiesInfo RosGraphNode::info() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return info_;
}

void RosGraphNode::publish()
{
  // A failed write is not fatal to recognition; the next change publishes the whole state again.
  writer_->write(&info_);
}

}  // namespace fabl_dds_node
