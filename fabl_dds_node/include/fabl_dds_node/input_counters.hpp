#pragma once
/// @file input_counters.hpp
/// What happened to every received skeleton: accepted, or dropped and why. Nothing is lost silently.

#include <array>
#include <cstdint>
#include <string>

namespace fabl_dds_node
{

enum class DropReason : int
{
  wrong_joint_count = 0,
  unknown_layout,
  non_finite,
  timestamp_backwards,
  duplicate,
  deserialization,        ///< a sample that could not be decoded (counted as one received skeleton)
  invalid_stamp,          ///< nanosec >= 1e9 or negative seconds
  stamp_out_of_range,     ///< far from the person's own clock mapping (max_stamp_skew)
  frame_id_too_long,      ///< longer than max_frame_id_length
  too_many_persons,       ///< a new person while max_persons are tracked
  queue_full,             ///< the worker's queue held input_queue_depth messages already
  bad_marker_id,          ///< a tracker marker whose id encodes no body joint (input azure_kinect_markers)
  incomplete_skeleton,    ///< a tracker's body without all its joints (a marker or a TF frame missing)
};
constexpr int kDropReasonCount = 13;
const char * to_string(DropReason reason);

struct InputCounters
{
  std::uint64_t received{0};     ///< person-frames received
  std::uint64_t accepted{0};     ///< person-frames that entered a window
  std::uint64_t published{0};    ///< behaviour messages published
  std::uint64_t timed_out{0};    ///< persons forgotten after the timeout
  std::array<std::uint64_t, kDropReasonCount> dropped{};
  /// Samples Fast DDS reports lost before they reached the reader (a best-effort gap, a full history):
  /// never received, so outside received = accepted + dropped.
  std::uint64_t lost{0};
  std::uint64_t model_reloads{0};  ///< models swapped in while running (reload_model)

  std::uint64_t dropped_total() const;
  /// One line: "received 120, accepted 118, published 60, dropped 2 (non_finite 1, duplicate 1), timed out 0, lost 0".
  std::string summary() const;
};

/// Says whether a warning about @p reason should be printed now: at most one per reason per period, so
/// that a faulty tracker at 30 Hz does not flood the log, while the counters keep the full count.
class WarningLimiter
{
public:
  explicit WarningLimiter(double period_seconds) : period_(period_seconds) {}
  bool should_warn(DropReason reason, double now_seconds);

private:
  double period_;
  std::array<double, kDropReasonCount> last_ = [] {
      std::array<double, kDropReasonCount> a{};
      a.fill(-1e300);
      return a;
    }();
};

}  // namespace fabl_dds_node
