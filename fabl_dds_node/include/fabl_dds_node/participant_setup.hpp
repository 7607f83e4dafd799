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
#include <fastrtps/rtps/attributes/PropertyPolicy.h>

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
  /// where ROS 2 tools look for it. ROS_SECURITY_ENCLAVE_OVERRIDE (or `--ros-args -e`) sets it; by default
  /// "/fabl/<name>" (participant_options_from_environment), an enclave of scripts/create_keystore.sh.
  std::string enclave{"/"};
  /// ROS 2's DDS-Security: ROS_SECURITY_ENABLE=true turns it on; the enclave's files are read from
  /// <keystore>/enclaves<enclave>/ (sros2's layout) and given to Fast DDS's builtin plugins (PKI-DH,
  /// Access-Permissions, AES-GCM-GMAC), as rmw_fastrtps does.
  bool security{false};
  /// ROS_SECURITY_STRATEGY=Enforce: a missing enclave file is an error. Permissive (the default, as in
  /// ROS 2): the participant then runs without security, and says so.
  bool security_enforce{false};
  std::string keystore;   ///< ROS_SECURITY_KEYSTORE
};

/// ROS_DOMAIN_ID (default 0, 0..232); ROS_AUTOMATIC_DISCOVERY_RANGE (SUBNET, LOCALHOST, OFF, SYSTEM_DEFAULT)
/// and ROS_STATIC_PEERS (addresses separated by ;), Jazzy's discovery variables; ROS_LOCALHOST_ONLY (1 = on,
/// Humble's, used when ROS_AUTOMATIC_DISCOVERY_RANGE is unset); ROS_SECURITY_ENABLE, ROS_SECURITY_STRATEGY,
/// ROS_SECURITY_KEYSTORE, ROS_SECURITY_ENCLAVE_OVERRIDE.
/// @throws fabl_core::ConfigError for a value that is not a valid domain.
ParticipantOptions participant_options_from_environment(const std::string & name);

/// Creates the participant. Without localhost_only it starts from Fast DDS's default participant QoS,
/// so that XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE) keep working.
/// @throws fabl_core::ConfigError when security is enforced and an enclave file is missing;
///         fabl_core::FablError when Fast DDS refuses (with security: a certificate, key or signed
///         document that does not verify).
eprosima::fastdds::dds::DomainParticipant * create_participant(const ParticipantOptions & options);

/// The six files of an enclave, as sros2 names them, in the order Fast DDS's plugins take them.
std::vector<std::string> enclave_files();
/// Sets Fast DDS's security properties for @p options' enclave on @p properties; returns false (and sets
/// nothing) when security is off, or permissive with a file missing (@p missing names it).
/// @throws fabl_core::ConfigError when enforced and a file is missing.
bool apply_security(const ParticipantOptions & options, eprosima::fastrtps::rtps::PropertyPolicy & properties,
  std::string & missing);

eprosima::fastdds::dds::DataWriterQos writer_qos(
  const eprosima::fastdds::dds::Publisher & publisher, const TopicQos & qos);
eprosima::fastdds::dds::DataReaderQos reader_qos(
  const eprosima::fastdds::dds::Subscriber & subscriber, const TopicQos & qos);

}  // namespace fabl_dds_node
