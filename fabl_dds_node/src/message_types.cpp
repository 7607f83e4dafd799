#include "fabl_dds_node/message_types.hpp"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <functional>
#include <map>

#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/BridgeCommandPubSubTypes.h"
#include "fabl_idl/msg/BridgeStatusPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/StringPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace fabl_dds_node
{

namespace
{

using Factory = std::function<eprosima::fastdds::dds::TypeSupport()>;

const std::map<std::string, Factory> & factories()
{
  static const std::map<std::string, Factory> f = {
    {"fabl_idl/msg/SkeletonArray", [] {return type_support<fabl_idl::msg::SkeletonArrayPubSubType>();}},
    {"fabl_idl/msg/Behavior", [] {return type_support<fabl_idl::msg::BehaviorPubSubType>();}},
    {"fabl_idl/msg/RecognizerStatistics", [] {return type_support<fabl_idl::msg::RecognizerStatisticsPubSubType>();}},
    {"fabl_idl/msg/BridgeCommand", [] {return type_support<fabl_idl::msg::BridgeCommandPubSubType>();}},
    {"fabl_idl/msg/BridgeStatus", [] {return type_support<fabl_idl::msg::BridgeStatusPubSubType>();}},
    {"visualization_msgs/msg/MarkerArray", [] {return type_support<visualization_msgs::msg::MarkerArrayPubSubType>();}},
    {"tf2_msgs/msg/TFMessage", [] {return type_support<tf2_msgs::msg::TFMessagePubSubType>();}},
    {"sensor_msgs/msg/JointState", [] {return type_support<sensor_msgs::msg::JointStatePubSubType>();}},
    {"std_msgs/msg/String", [] {return type_support<std_msgs::msg::StringPubSubType>();}},
  };
  return f;
}

}  // namespace

eprosima::fastdds::dds::TypeSupport message_type(const std::string & ros_type)
{
  const auto it = factories().find(ros_type);
  return it == factories().end() ? eprosima::fastdds::dds::TypeSupport() : it->second();
}

std::vector<std::string> known_message_types()
{
  std::vector<std::string> names;
  for (const auto & [name, f] : factories()) {names.push_back(name);}
  return names;
}

bool Sample::serialize(std::vector<std::uint8_t> & out)
{
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type_->getSerializedSizeProvider(data_)());
  if (!type_->serialize(data_, &payload)) {return false;}
  out.assign(payload.data, payload.data + payload.length);
  return true;
}

bool Sample::deserialize(const std::vector<std::uint8_t> & in)
{
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(in.size()));
  std::copy(in.begin(), in.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(in.size());
  try {
    return type_->deserialize(&payload, data_);
  } catch (const std::exception &) {
    return false;   // the generated code throws for some malformed input
  }
}

}  // namespace fabl_dds_node
