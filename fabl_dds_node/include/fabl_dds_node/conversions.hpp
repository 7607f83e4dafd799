#pragma once
/// @file conversions.hpp
/// Messages <-> fabl_core types. Pure functions, tested without DDS.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_dds_node/input_counters.hpp"
#include "fabl_idl/msg/Behavior.h"
#include "fabl_idl/msg/RecognizerStatistics.h"
#include "fabl_idl/msg/Skeleton.h"

namespace fabl_dds_node
{

double to_seconds(const builtin_interfaces::msg::Time & t);
/// Rounds to the nearest nanosecond; negative times are clamped to 0 (ROS 2 time is unsigned since 1970).
builtin_interfaces::msg::Time to_time(double seconds);

/// Whether a skeleton fits the model's layout: the layout name (empty means the model's) and the number
/// of coordinates. Finiteness and timestamps are the recogniser's to judge.
/// @return false and the reason when it does not fit.
bool fits_layout(const fabl_idl::msg::Skeleton & s, const fabl_core::JointLayout & layout, DropReason & reason);

/// The joint positions as the recogniser takes them ([3 x joints], metres); no copy.
inline Eigen::Map<const Eigen::VectorXd> positions_of(const fabl_idl::msg::Skeleton & s)
{
  return {s.positions().data(), static_cast<Eigen::Index>(s.positions().size())};
}

DropReason drop_reason(fabl_core::FrameStatus status);

/// Whether @p t is a time as builtin_interfaces defines it: nanosec below 1e9; negative seconds are
/// refused too (no tracker stamps frames before 1970).
inline bool valid_stamp(const builtin_interfaces::msg::Time & t) {return t.sec() >= 0 && t.nanosec() < 1000000000u;}

/// Fills @p out (reusing its storage) from a decision; the header is @p frame's, the skeleton's that
/// completed the window, so that a consumer can match the two by equality.
void to_behavior(
  const fabl_core::Decision & d, const std::vector<std::string> & class_names, const std_msgs::msg::Header & frame,
  fabl_idl::msg::Behavior & out);

void to_statistics(
  const InputCounters & c, const std::vector<std::string> & class_names, std::size_t persons, double stamp,
  fabl_idl::msg::RecognizerStatistics & out);

/// The label published for a rejected decision.
constexpr const char * kNoBehavior = "none";

}  // namespace fabl_dds_node
