# rmw_dds_common/msg/NodeEntitiesInfo, as ROS 2 defines it: one ROS node and the GIDs of its readers and writers.
string<=256 node_namespace
string<=256 node_name
Gid[] reader_gid_seq
Gid[] writer_gid_seq
