#pragma once
/// @file participant_setup.hpp
/// DomainParticipant and QoS set up as ROS 2 does: domain from ROS_DOMAIN_ID, loopback-only traffic
/// with ROS_LOCALHOST_ONLY=1, ROS 2's QoS profiles set explicitly (Fast DDS's defaults differ).

#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "fabl_dds_node/node_config.hpp"
#include "fabl_dds_node/node_name.hpp"

namespace fabl_dds_node
{

/// ROS 2's ROS_AUTOMATIC_DISCOVERY_RANGE (Iron and later).
enum class DiscoveryRange
{
  subnet,           ///< Fast DDS's multicast discovery on every interface (ROS 2's default)
  localhost,        ///< this host only: loopback transports and unicast discovery on 127.0.0.1
  off,              ///< no automatic discovery: only ROS_STATIC_PEERS are contacted
  system_default,   ///< Fast DDS's settings as they are (XML profiles, ROS_DISCOVERY_SERVER)
};

struct ParticipantOptions
{
  int domain_id{0};
  bool localhost_only{false};   ///< all traffic on 127.0.0.1: UDP whitelist, unicast discovery, shared memory
  /// Without localhost_only; ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST sets localhost_only instead.
  DiscoveryRange discovery{DiscoveryRange::subnet};
  /// ROS_STATIC_PEERS: IPv4 addresses contacted for discovery beside (or, with off, instead of) the range's.
  std::vector<std::string> static_peers;
  std::string name{"fabl_dds_node"};   ///< the participant's name
  /// The ROS node this participant holds (ros_graph.hpp): by default the executable's name in "/".
  NodeName node{"fabl_dds_node", "/"};
  /// The security enclave, as ROS 2 names it; in the participant's user data as `enclave=<enclave>;`,
  /// where ROS 2 tools look for it. ROS_SECURITY_ENCLAVE_OVERRIDE sets it; default "/".
  std::string enclave{"/"};
};

/// ROS_DOMAIN_ID (default 0, 0..232); ROS_AUTOMATIC_DISCOVERY_RANGE (SUBNET, LOCALHOST, OFF, SYSTEM_DEFAULT)
/// and ROS_STATIC_PEERS (addresses separated by ;), Jazzy's discovery variables; ROS_LOCALHOST_ONLY (1 = on,
/// Humble's, used when ROS_AUTOMATIC_DISCOVERY_RANGE is unset); ROS_SECURITY_ENCLAVE_OVERRIDE.
/// @throws fabl_core::ConfigError for a value that is not a valid domain.
ParticipantOptions participant_options_from_environment(const std::string & name);

/// Creates the participant. Without localhost_only it starts from Fast DDS's default participant QoS,
/// so that XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE) keep working.
/// @throws fabl_core::FablError when Fast DDS refuses.
eprosima::fastdds::dds::DomainParticipant * create_participant(const ParticipantOptions & options);

eprosima::fastdds::dds::DataWriterQos writer_qos(
  const eprosima::fastdds::dds::Publisher & publisher, const TopicQos & qos);
eprosima::fastdds::dds::DataReaderQos reader_qos(
  const eprosima::fastdds::dds::Subscriber & subscriber, const TopicQos & qos);

}  // namespace fabl_dds_node
