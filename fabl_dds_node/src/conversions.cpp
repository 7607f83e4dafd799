#include "fabl_dds_node/conversions.hpp"

#include <cmath>

namespace fabl_dds_node
{

double to_seconds(const builtin_interfaces::msg::Time & t)
{
  return static_cast<double>(t.sec()) + 1e-9 * static_cast<double>(t.nanosec());
}

builtin_interfaces::msg::Time to_time(double seconds)
{
  builtin_interfaces::msg::Time t;
  if (!(seconds > 0.0)) {return t;}
  auto ns = static_cast<long long>(std::llround(seconds * 1e9));
  t.sec(static_cast<int32_t>(ns / 1000000000LL));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000LL));
  return t;
}

bool fits_layout(const fabl_idl::msg::Skeleton & s, const fabl_core::JointLayout & layout, DropReason & reason)
{
  if (!s.layout().empty() && s.layout() != layout.name) {
    reason = DropReason::unknown_layout;
    return false;
  }
  if (s.positions().size() != static_cast<std::size_t>(3 * layout.size())) {
    reason = DropReason::wrong_joint_count;
    return false;
  }
  return true;
}

DropReason drop_reason(fabl_core::FrameStatus status)
{
  switch (status) {
    case fabl_core::FrameStatus::wrong_joint_count: return DropReason::wrong_joint_count;
    case fabl_core::FrameStatus::non_finite: return DropReason::non_finite;
    case fabl_core::FrameStatus::timestamp_backwards: return DropReason::timestamp_backwards;
    case fabl_core::FrameStatus::duplicate_timestamp: return DropReason::duplicate;
    case fabl_core::FrameStatus::accepted: break;
  }
  return DropReason::deserialization;   // not reached for dropped frames
}

void to_behavior(
  const fabl_core::Decision & d, const std::vector<std::string> & class_names, const std_msgs::msg::Header & frame,
  fabl_idl::msg::Behavior & out)
{
  out.header(frame);   // the frame that completed the window: its stamp exactly, both integers
  out.person_id(d.person);
  out.class_index(d.class_index);
  out.label(d.rejected() ? kNoBehavior : class_names.at(static_cast<std::size_t>(d.class_index)));
  out.score(d.score);
  out.margin(d.margin);
  out.scores().assign(d.scores.data(), d.scores.data() + d.scores.size());
  out.frames(static_cast<uint32_t>(d.frames));
}

void to_statistics(
  const InputCounters & c, const std::vector<std::string> & class_names, std::size_t persons, double stamp,
  fabl_idl::msg::RecognizerStatistics & out)
{
  out.header().stamp(to_time(stamp));
  out.class_names(class_names);
  out.skeletons_received(c.received);
  out.frames_accepted(c.accepted);
  out.behaviors_published(c.published);
  auto d = [&](DropReason r) {return c.dropped[static_cast<std::size_t>(r)];};
  out.dropped_wrong_joint_count(d(DropReason::wrong_joint_count));
  out.dropped_unknown_layout(d(DropReason::unknown_layout));
  out.dropped_non_finite(d(DropReason::non_finite));
  out.dropped_timestamp_backwards(d(DropReason::timestamp_backwards));
  out.dropped_duplicate(d(DropReason::duplicate));
  out.dropped_deserialization(d(DropReason::deserialization));
  out.dropped_invalid_stamp(d(DropReason::invalid_stamp));
  out.dropped_stamp_out_of_range(d(DropReason::stamp_out_of_range));
  out.dropped_frame_id_too_long(d(DropReason::frame_id_too_long));
  out.dropped_too_many_persons(d(DropReason::too_many_persons));
  out.dropped_queue_full(d(DropReason::queue_full));
  out.dropped_bad_marker_id(d(DropReason::bad_marker_id));
  out.dropped_incomplete_skeleton(d(DropReason::incomplete_skeleton));
  out.samples_lost(c.lost);
  out.persons_tracked(static_cast<uint32_t>(persons));
  out.persons_timed_out(c.timed_out);
  out.model_reloads(c.model_reloads);
}

}  // namespace fabl_dds_node
