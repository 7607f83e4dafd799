#include "fabl_baxter_bridge/arm_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_baxter_bridge
{

ArmTrajectory::ArmTrajectory(const ArmPose & start, const std::vector<Waypoint> & waypoints, double speed_fraction)
{
  if (!(speed_fraction > 0.0 && speed_fraction <= 1.0)) {throw fabl_core::ConfigError("speed_fraction must be in (0, 1]");}
  poses_.push_back(start);
  times_.push_back(0.0);
  for (const auto & w : waypoints) {poses_.push_back(w.positions);}
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (first_joint_out_of_limits(poses_[i]) >= 0) {
      throw fabl_core::ConfigError("trajectory pose " + std::to_string(i) + " is outside Baxter's joint limits");
    }
  }
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    double seg = 0.0;
    for (std::size_t j = 0; j < kArmJoints; ++j) {
      seg = std::max(seg, std::abs(poses_[i][j] - poses_[i - 1][j]) / (speed_fraction * kMaxSpeed[j]));
    }
    times_.push_back(times_.back() + seg);
  }
}

ArmPose ArmTrajectory::at(double t) const
{
  if (!(t > 0.0)) {return poses_.front();}
  if (t >= times_.back()) {return poses_.back();}
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - times_.begin());   // t in [times_[i-1], times_[i])
  const double span = times_[i] - times_[i - 1];
  const double a = span > 0.0 ? (t - times_[i - 1]) / span : 1.0;
  ArmPose p{};
  for (std::size_t j = 0; j < kArmJoints; ++j) {p[j] = poses_[i - 1][j] + a * (poses_[i][j] - poses_[i - 1][j]);}
  return p;
}

}  // namespace fabl_baxter_bridge
