#include "fabl_dds_node/participant_setup.hpp"

#include <filesystem>
#include <iostream>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "fabl_core/errors.hpp"

namespace fabl_dds_node
{

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

namespace
{

/// Participants on one host take participant ids 0, 1, 2, ...; discovery through initial peers only
/// reaches ids below this (Fast DDS's default 4 leaves later participants unmet).
constexpr uint32_t kMaxInitialPeersRange = 32;
/// Reliable loopback traffic of 100 persons x 30 Hz needs more than the default socket buffers.
constexpr uint32_t kSocketBufferBytes = 4u << 20;
constexpr uint32_t kShmPortQueueCapacity = 4096;

/// A UDPv4 locator of @p address; port 0: Fast DDS fills in the well-known ports of the domain.
eprosima::fastrtps::rtps::Locator_t udp_locator(const std::string & address)
{
  eprosima::fastrtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, address);
  loc.port = 0;
  return loc;
}

eprosima::fastrtps::rtps::Locator_t loopback_locator() {return udp_locator("127.0.0.1");}

/// RTPS's default multicast address of discovery.
constexpr const char * kDiscoveryMulticast = "239.255.0.1";

}  // namespace

ParticipantOptions participant_options_from_environment(const std::string & name)
{
  ParticipantOptions o;
  o.name = name;
  o.node.name = name;
  if (const char * d = std::getenv("ROS_DOMAIN_ID"); d && *d) {
    char * end = nullptr;
    const long v = std::strtol(d, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      throw fabl_core::ConfigError(std::string("ROS_DOMAIN_ID='") + d + "' is not a domain id in 0..232");
    }
    o.domain_id = static_cast<int>(v);
  }
  const char * range = std::getenv("ROS_AUTOMATIC_DISCOVERY_RANGE");
  if (range && *range) {
    const std::string r = range;
    if (r == "LOCALHOST") {
      o.localhost_only = true;
    } else if (r == "SUBNET") {
      o.discovery = DiscoveryRange::subnet;
    } else if (r == "OFF") {
      o.discovery = DiscoveryRange::off;
    } else if (r == "SYSTEM_DEFAULT") {
      o.discovery = DiscoveryRange::system_default;
    } else {
      throw fabl_core::ConfigError("ROS_AUTOMATIC_DISCOVERY_RANGE='" + r + "': expected SUBNET, LOCALHOST, OFF or SYSTEM_DEFAULT");
    }
  } else if (const char * l = std::getenv("ROS_LOCALHOST_ONLY")) {
    o.localhost_only = std::string(l) == "1";
  }
  if (const char * peers = std::getenv("ROS_STATIC_PEERS"); peers && *peers) {
    std::string list = peers;
    for (std::size_t start = 0; start <= list.size(); ) {
      const auto end = std::min(list.find(';', start), list.size());
      std::string peer = list.substr(start, end - start);
      start = end + 1;
      if (peer.empty()) {continue;}
      if (peer == "localhost") {peer = "127.0.0.1";}
      if (!eprosima::fastrtps::rtps::IPLocator::isIPv4(peer)) {
        throw fabl_core::ConfigError("ROS_STATIC_PEERS: '" + peer + "' is not an IPv4 address");
      }
      if (o.localhost_only && peer.rfind("127.", 0) != 0) {
        throw fabl_core::ConfigError("ROS_STATIC_PEERS: '" + peer + "' cannot be reached with the discovery range "
          "LOCALHOST (ROS_LOCALHOST_ONLY=1): this host only");
      }
      o.static_peers.push_back(peer);
    }
  }
  o.enclave = "/fabl/" + name;
  if (const char * e = std::getenv("ROS_SECURITY_ENABLE")) {o.security = std::string(e) == "true";}
  if (const char * s = std::getenv("ROS_SECURITY_STRATEGY"); s && *s) {
    const std::string strategy = s;
    if (strategy != "Enforce" && strategy != "Permissive") {
      throw fabl_core::ConfigError("ROS_SECURITY_STRATEGY='" + strategy + "': expected Enforce or Permissive");
    }
    o.security_enforce = strategy == "Enforce";
  }
  if (const char * k = std::getenv("ROS_SECURITY_KEYSTORE")) {o.keystore = k;}
  if (o.security && o.keystore.empty() && o.security_enforce) {
    throw fabl_core::ConfigError("ROS_SECURITY_ENABLE=true and ROS_SECURITY_STRATEGY=Enforce, but ROS_SECURITY_KEYSTORE is not set");
  }
  if (const char * e = std::getenv("ROS_SECURITY_ENCLAVE_OVERRIDE"); e && *e) {
    if (e[0] != '/') {throw fabl_core::ConfigError(std::string("ROS_SECURITY_ENCLAVE_OVERRIDE='") + e + "': an enclave name starts with /");}
    o.enclave = e;
  }
  return o;
}

std::vector<std::string> enclave_files()
{
  return {"identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"};
}

bool apply_security(const ParticipantOptions & o, eprosima::fastrtps::rtps::PropertyPolicy & properties, std::string & missing)
{
  missing.clear();
  if (!o.security) {return false;}
  const std::string dir = o.keystore + "/enclaves" + (o.enclave == "/" ? "" : o.enclave);
  for (const auto & f : enclave_files()) {
    if (!std::filesystem::is_regular_file(dir + "/" + f)) {   // follows sros2's links
      missing = dir + "/" + f;
      if (o.security_enforce) {
        throw fabl_core::ConfigError("ROS_SECURITY_STRATEGY=Enforce: the enclave " + o.enclave + " has no " + f + " (" +
          missing + "; ROS_SECURITY_KEYSTORE=" + o.keystore + "; scripts/create_keystore.sh makes a keystore)");
      }
      return false;
    }
  }
  const std::string uri = "file://" + std::filesystem::absolute(dir).string() + "/";
  auto & p = properties.properties();
  // The properties rmw_fastrtps sets for Fast DDS's builtin plugins.
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri + "identity_ca.cert.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri + "cert.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri + "key.pem");
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri + "permissions_ca.cert.pem");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri + "governance.p7s");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri + "permissions.p7s");
  return true;
}

dds::DomainParticipant * create_participant(const ParticipantOptions & o)
{
  auto * factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(o.name);
  std::string missing;
  const bool secure = apply_security(o, qos.properties(), missing);
  if (o.security && !secure) {
    // ROS 2's Permissive: without the enclave's files the participant runs unprotected, and says so.
    std::cerr << "[" << o.name << "] warning: ROS_SECURITY_ENABLE=true but " << missing << " is missing; "
              << "ROS_SECURITY_STRATEGY=Permissive: running WITHOUT security" << std::endl;
  }
  // As rmw_fastrtps writes it: ROS 2's graph tools read the participant's enclave from here.
  const std::string user_data = "enclave=" + o.enclave + ";";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  if (o.localhost_only) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = kMaxInitialPeersRange;
    udp->sendBufferSize = kSocketBufferBytes;
    udp->receiveBufferSize = kSocketBufferBytes;
    qos.transport().user_transports.push_back(udp);
    auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
    shm->port_queue_capacity(kShmPortQueueCapacity);
    qos.transport().user_transports.push_back(shm);
    auto & builtin = qos.wire_protocol().builtin;
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.initialPeersList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(loopback_locator());
    builtin.initialPeersList.push_back(loopback_locator());
    qos.wire_protocol().default_unicast_locator_list.clear();
    qos.wire_protocol().default_multicast_locator_list.clear();
    qos.wire_protocol().default_unicast_locator_list.push_back(loopback_locator());
    for (const auto & peer : o.static_peers) {
      if (peer != "127.0.0.1") {builtin.initialPeersList.push_back(udp_locator(peer));}
    }
  } else if (o.discovery == DiscoveryRange::off) {
    // Only the static peers: no multicast locator to listen on or announce to. A unicast metatraffic
    // locator on any address keeps Fast DDS from adding its multicast default.
    auto & builtin = qos.wire_protocol().builtin;
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator("0.0.0.0"));
    builtin.initialPeersList.clear();
    for (const auto & peer : o.static_peers) {builtin.initialPeersList.push_back(udp_locator(peer));}
  } else if (o.discovery == DiscoveryRange::subnet && !o.static_peers.empty()) {
    // Initial peers replace the multicast default: keep announcing there too.
    auto & builtin = qos.wire_protocol().builtin;
    builtin.initialPeersList.push_back(udp_locator(kDiscoveryMulticast));
    for (const auto & peer : o.static_peers) {builtin.initialPeersList.push_back(udp_locator(peer));}
  }
  auto * p = factory->create_participant(static_cast<dds::DomainId_t>(o.domain_id), qos);
  if (!p && secure) {
    throw fabl_core::FablError("Fast DDS refused the security files of enclave " + o.enclave + " in " + o.keystore +
      "/enclaves" + o.enclave + ": a certificate or key that does not match its CA, or a governance or permissions "
      "document whose signature does not verify against permissions_ca.cert.pem (Fast DDS's log above says which)");
  }
  if (!p) {throw fabl_core::FablError("Fast DDS could not create a participant on domain " + std::to_string(o.domain_id));}
  if (secure) {
    std::cerr << "[" << o.name << "] DDS-Security: enclave " << o.enclave << " of " << o.keystore << " ("
              << (o.security_enforce ? "Enforce" : "Permissive") << ")" << std::endl;
  }
  return p;
}

namespace
{

template<typename Qos>
void apply(Qos & q, const TopicQos & t)
{
  q.reliability().kind = t.reliability == "reliable" ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = t.durability == "transient_local" ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  // Sequences and strings are unbounded: let samples grow as ROS 2's Fast DDS layer does.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

dds::DataWriterQos writer_qos(const dds::Publisher & publisher, const TopicQos & t)
{
  dds::DataWriterQos q = publisher.get_default_datawriter_qos();
  apply(q, t);
  q.representation().m_value.clear();
  q.representation().m_value.push_back(dds::XCDR_DATA_REPRESENTATION);   // plain CDR, as ROS 2
  return q;
}

dds::DataReaderQos reader_qos(const dds::Subscriber & subscriber, const TopicQos & t)
{
  dds::DataReaderQos q = subscriber.get_default_datareader_qos();
  apply(q, t);
  return q;
}

}  // namespace fabl_dds_node
