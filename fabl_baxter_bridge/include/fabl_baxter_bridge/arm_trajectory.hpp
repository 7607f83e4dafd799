#pragma once
/// @file arm_trajectory.hpp
/// A joint-space motion through waypoints, sampled for streaming position commands. Each segment is a
/// straight line in joint space whose duration makes the fastest joint move at the allowed fraction of
/// its maximum speed, so no joint ever exceeds it; straight lines between poses inside Baxter's joint
/// box stay inside it.

#include <vector>

#include "fabl_baxter_bridge/baxter_limits.hpp"
#include "fabl_baxter_bridge/task.hpp"

namespace fabl_baxter_bridge
{

class ArmTrajectory
{
public:
  /// @throws fabl_core::ConfigError for a pose outside the limits or a speed fraction outside (0, 1].
  ArmTrajectory(const ArmPose & start, const std::vector<Waypoint> & waypoints, double speed_fraction);

  double duration() const {return times_.back();}
  /// The commanded pose @p t seconds after the start (the last pose after the end).
  ArmPose at(double t) const;
  const ArmPose & end() const {return poses_.back();}

private:
  std::vector<ArmPose> poses_;   // start, then the waypoints
  std::vector<double> times_;    // when each pose is reached
};

}  // namespace fabl_baxter_bridge
