#include "fabl_dds_node/input_counters.hpp"

namespace fabl_dds_node
{

const char * to_string(DropReason r)
{
  switch (r) {
    case DropReason::wrong_joint_count: return "wrong_joint_count";
    case DropReason::unknown_layout: return "unknown_layout";
    case DropReason::non_finite: return "non_finite";
    case DropReason::timestamp_backwards: return "timestamp_backwards";
    case DropReason::duplicate: return "duplicate";
    case DropReason::deserialization: return "deserialization";
    case DropReason::invalid_stamp: return "invalid_stamp";
    case DropReason::stamp_out_of_range: return "stamp_out_of_range";
    case DropReason::frame_id_too_long: return "frame_id_too_long";
    case DropReason::too_many_persons: return "too_many_persons";
    case DropReason::queue_full: return "queue_full";
    case DropReason::bad_marker_id: return "bad_marker_id";
    case DropReason::incomplete_skeleton: return "incomplete_skeleton";
  }
  return "unknown";
}

std::uint64_t InputCounters::dropped_total() const
{
  std::uint64_t t = 0;
  for (auto d : dropped) {t += d;}
  return t;
}

std::string InputCounters::summary() const
{
  std::string reasons;
  for (int i = 0; i < kDropReasonCount; ++i) {
    if (dropped[static_cast<std::size_t>(i)] > 0) {
      reasons += (reasons.empty() ? "" : ", ") + std::string(to_string(static_cast<DropReason>(i))) + " " +
        std::to_string(dropped[static_cast<std::size_t>(i)]);
    }
  }
  return "received " + std::to_string(received) + ", accepted " + std::to_string(accepted) + ", published " +
         std::to_string(published) + ", dropped " + std::to_string(dropped_total()) +
         (reasons.empty() ? "" : " (" + reasons + ")") + ", timed out " + std::to_string(timed_out) +
         ", lost " + std::to_string(lost);
}

bool WarningLimiter::should_warn(DropReason reason, double now)
{
  auto & last = last_[static_cast<std::size_t>(reason)];
  if (now - last < period_) {return false;}
  last = now;
  return true;
}

}  // namespace fabl_dds_node
