#pragma once
/// @file message_types.hpp
/// The message types fabl_replay and fabl_record move between DDS and rosbag2 bags, by their ROS 2 names
/// (fabl_idl/msg/SkeletonArray …). Samples stay opaque (TopicDataType's createData/serialize/deserialize),
/// so that recording is one code path for every type.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TypeSupport.hpp>

namespace fabl_dds_node
{

/// The type support of @p ros_type ("pkg/msg/Name"); an empty TypeSupport for a type not known here.
eprosima::fastdds::dds::TypeSupport message_type(const std::string & ros_type);
/// The ROS 2 names of the known types, for messages that list them.
std::vector<std::string> known_message_types();

/// A sample of one type, created and freed by its type support.
class Sample
{
public:
  explicit Sample(eprosima::fastdds::dds::TypeSupport type) : type_(std::move(type)), data_(type_->createData()) {}
  ~Sample() {type_->deleteData(data_);}
  Sample(const Sample &) = delete;
  Sample & operator=(const Sample &) = delete;
  void * get() {return data_;}
  /// CDR with its encapsulation, as on the wire and in a bag.
  bool serialize(std::vector<std::uint8_t> & out);
  bool deserialize(const std::vector<std::uint8_t> & in);

private:
  eprosima::fastdds::dds::TypeSupport type_;
  void * data_;
};

}  // namespace fabl_dds_node
