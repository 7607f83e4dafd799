# rmw_dds_common/msg/ParticipantEntitiesInfo, as ROS 2 defines it: what a participant publishes on the
# ros_discovery_info topic, the ROS nodes it holds.
Gid gid
NodeEntitiesInfo[] node_entities_info_seq
