#include "fabl_baxter_bridge/simulated_arm.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_baxter_bridge
{

SimulatedArm::SimulatedArm(const ArmPose & start, const SimulatedArmSettings & settings)
: settings_(settings), position_(start), target_(start)
{
  if (!(settings_.lag > 0.0 && settings_.lag <= 10.0)) {
    throw fabl_core::ConfigError("simulated arm: lag must be in (0, 10] s");
  }
  if (!(settings_.speed_fraction > 0.0 && settings_.speed_fraction <= 1.0)) {
    throw fabl_core::ConfigError("simulated arm: speed fraction must be in (0, 1]");
  }
  if (const int j = first_joint_out_of_limits(start); j >= 0) {
    throw fabl_core::ConfigError(std::string("simulated arm: the start pose's joint ") + kJointSuffixes[static_cast<std::size_t>(j)] +
      " is outside Baxter's limits");
  }
}

void SimulatedArm::command(const ArmPose & target)
{
  for (std::size_t j = 0; j < target.size(); ++j) {
    target_[j] = std::isfinite(target[j]) ? std::clamp(target[j], kLowerLimit[j], kUpperLimit[j]) : target_[j];
  }
}

void SimulatedArm::step(double dt)
{
  if (!(dt > 0.0 && dt <= 1.0)) {return;}
  // The exact step of the lag (so that a long dt does not overshoot), then the speed limit.
  const double approach = 1.0 - std::exp(-dt / settings_.lag);
  for (std::size_t j = 0; j < position_.size(); ++j) {
    const double max_step = kMaxSpeed[j] * settings_.speed_fraction * dt;
    const double move = std::clamp((target_[j] - position_[j]) * approach, -max_step, max_step);
    position_[j] = std::clamp(position_[j] + move, kLowerLimit[j], kUpperLimit[j]);
    velocity_[j] = move / dt;
  }
}

ArmPose random_pose_within_limits(std::mt19937 & rng, double margin)
{
  ArmPose p{};
  for (std::size_t j = 0; j < p.size(); ++j) {
    std::uniform_real_distribution<double> d(kLowerLimit[j] + margin, kUpperLimit[j] - margin);
    p[j] = d(rng);
  }
  return p;
}

}  // namespace fabl_baxter_bridge
