#pragma once
/// @file simulated_arm.hpp
/// One simulated Baxter arm, for the demo and the tests in place of the robot: each joint follows its
/// commanded position as a first-order lag (time constant `lag`), never faster than Baxter's maximum joint
/// speed and never outside its position limits. Pure: the caller advances it in time.

#include <random>

#include "fabl_baxter_bridge/baxter_limits.hpp"

namespace fabl_baxter_bridge
{

struct SimulatedArmSettings
{
  double lag{0.08};            ///< s: the time constant of each joint's approach to its command
  double speed_fraction{1.0};  ///< of kMaxSpeed: the fastest a joint moves
};

class SimulatedArm
{
public:
  /// Starts at rest at @p start, commanded to stay there.
  /// @throws fabl_core::ConfigError for a start outside the limits or settings out of range.
  SimulatedArm(const ArmPose & start, const SimulatedArmSettings & settings = {});

  /// A new position command; positions outside the limits are clamped to them (a real Baxter does so too).
  void command(const ArmPose & target);
  /// Advances the arm by @p dt seconds (0 < dt <= 1).
  void step(double dt);

  const ArmPose & position() const {return position_;}
  const ArmPose & velocity() const {return velocity_;}
  const ArmPose & target() const {return target_;}

private:
  SimulatedArmSettings settings_;
  ArmPose position_{}, velocity_{}, target_{};
};

/// A pose drawn uniformly inside Baxter's limits, @p margin radians from each bound.
ArmPose random_pose_within_limits(std::mt19937 & rng, double margin = 0.1);

}  // namespace fabl_baxter_bridge
