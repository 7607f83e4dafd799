#pragma once
/// @file cyclone_loopback.hpp
/// Test helper shared by the tests that run Eclipse Cyclone DDS peers beside the node (an independent DDS
/// implementation, as ROS 2's rmw_cyclonedds uses): the CYCLONEDDS_URI that keeps such a peer on this
/// machine, as the network rule asks of every test participant. Not part of the node's API.

namespace fabl_dds_node::testing
{

/// Loopback only, no multicast, unicast discovery of 127.0.0.1, where Fast DDS participants sit at their
/// well-known ports (participant indices up to 30).
inline constexpr const char * kCycloneLoopbackUri =
  "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
  "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
  "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
  "</Discovery></Domain></CycloneDDS>";

}  // namespace fabl_dds_node::testing
