// A skeleton message as it comes off the wire: the CDR bytes any peer may send under SkeletonArray's type
// name, decoded by the type the node registers (counted_decoding.hpp), then every check and conversion the
// node applies to a skeleton before it reaches the recogniser.
#include <memory>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/counted_decoding.hpp"
#include "fabl_dds_node/log_text.hpp"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static auto failures = std::make_shared<fabl_dds_node::DecodeFailures>(0);
  static fabl_dds_node::CountedDecoding<fabl_idl::msg::SkeletonArrayPubSubType> type(failures);
  static const fabl_core::JointLayout layout = fabl_core::parse_joint_layout(
    "name: three_joints\ntorso: torso\njoints:\n  - {name: torso}\n  - {name: hand, parent: torso}\n"
    "  - {name: foot, parent: torso}\n", "three_joints.yaml");
  // A reader's payload is bounded by the type's maximum size; larger samples never reach deserialize().
  if (size > type.m_typeSize) {return 0;}
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::copy(data, data + size, payload.data);
  payload.length = static_cast<std::uint32_t>(size);
  fabl_idl::msg::SkeletonArray msg;
  const auto before = failures->load();
  const bool decoded = type.deserialize(&payload, &msg);
  if (decoded == (failures->load() != before)) {std::abort();}   // each failure counted, and only failures
  if (!decoded) {return 0;}
  fabl_fuzz::expect_clear_error([&] {
      for (const auto & s : msg.skeletons()) {
        (void)fabl_dds_node::log_text(s.header().frame_id());
        (void)fabl_dds_node::log_text(s.layout());
        if (!fabl_dds_node::valid_stamp(s.header().stamp())) {continue;}
        (void)fabl_dds_node::to_seconds(s.header().stamp());
        fabl_dds_node::DropReason reason{};
        if (!fabl_dds_node::fits_layout(s, layout, reason)) {continue;}
        const auto positions = fabl_dds_node::positions_of(s);
        if (positions.size() != 9) {std::abort();}
      }
    });
  return 0;
}
