// A tracker's message as it comes off the wire: CDR bytes under the Azure Kinect driver's MarkerArray (first
// byte even) or an OpenNI tracker's TFMessage (odd), decoded by the generated type, then converted to
// skeletons as the node does; every drop names its reason.
#include <fastdds/rtps/common/SerializedPayload.h>

#include "fabl_core/testing/fuzz_support.hpp"
#include "fabl_dds_node/tracker_input.hpp"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace
{

template<typename PubSubType, typename Msg>
bool decode(const std::uint8_t * data, std::size_t size, Msg & msg)
{
  static PubSubType type;
  if (size > type.m_typeSize) {return false;}   // a reader never hands on more than the type's maximum
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::copy(data, data + size, payload.data);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &msg);
  } catch (const std::exception &) {
    return false;   // counted_decoding.hpp counts these as undecodable
  }
}

void check(const fabl_idl::msg::SkeletonArray & out, const std::vector<fabl_dds_node::InputDrop> & drops, std::size_t joints)
{
  for (const auto & s : out.skeletons()) {
    if (s.positions().size() != 3 * joints) {std::abort();}
  }
  for (const auto & d : drops) {
    if (d.what.empty()) {std::abort();}
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 1) {return 0;}
  static fabl_dds_node::OpenniTfAssembler tf(8);   // state across inputs, as on a live topic
  fabl_idl::msg::SkeletonArray out;
  std::vector<fabl_dds_node::InputDrop> drops;
  if (data[0] % 2 == 0) {
    visualization_msgs::msg::MarkerArray m;
    if (!decode<visualization_msgs::msg::MarkerArrayPubSubType>(data + 1, size - 1, m)) {return 0;}
    fabl_dds_node::markers_to_skeletons(m, out, drops);
    check(out, drops, fabl_dds_node::kAzureKinectJoints);
  } else {
    tf2_msgs::msg::TFMessage m;
    if (!decode<tf2_msgs::msg::TFMessagePubSubType>(data + 1, size - 1, m)) {return 0;}
    tf.add(m, out, drops);
    check(out, drops, 15);
    if (tf.pending_users() > 8) {std::abort();}
  }
  return 0;
}
