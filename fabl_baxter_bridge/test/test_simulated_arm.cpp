// The simulated arm: a first-order lag within Baxter's speed and position limits.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fabl_baxter_bridge/simulated_arm.hpp"
#include "fabl_core/errors.hpp"

namespace
{

using namespace fabl_baxter_bridge;

TEST(SimulatedArm, follows_a_command_never_faster_than_baxter_and_settles_on_it)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const ArmPose start = random_pose_within_limits(rng), goal = random_pose_within_limits(rng);
    SimulatedArm arm(start, {0.08, 1.0});
    arm.command(goal);
    ArmPose before = arm.position();
    for (int k = 0; k < 1000; ++k) {   // 10 s at 100 Hz
      arm.step(0.01);
      for (std::size_t j = 0; j < goal.size(); ++j) {
        EXPECT_LE(std::abs(arm.position()[j] - before[j]), kMaxSpeed[j] * 0.01 + 1e-12) << "joint " << j;
      }
      EXPECT_EQ(first_joint_out_of_limits(arm.position()), -1);
      before = arm.position();
    }
    for (std::size_t j = 0; j < goal.size(); ++j) {EXPECT_NEAR(arm.position()[j], goal[j], 1e-6) << "trial " << trial;}
  }
}

TEST(SimulatedArm, commands_outside_the_limits_are_clamped_and_non_finite_ones_ignored)
{
  const ArmPose start{};
  SimulatedArm arm(start);
  ArmPose far = kUpperLimit;
  far[0] += 10.0;
  far[1] = std::numeric_limits<double>::quiet_NaN();
  arm.command(far);
  EXPECT_EQ(arm.target()[0], kUpperLimit[0]);
  EXPECT_EQ(arm.target()[1], 0.0);
  for (int k = 0; k < 2000; ++k) {arm.step(0.01);}
  EXPECT_NEAR(arm.position()[0], kUpperLimit[0], 1e-9);
  EXPECT_EQ(first_joint_out_of_limits(arm.position()), -1);
}

TEST(SimulatedArm, a_start_outside_the_limits_is_an_error)
{
  ArmPose p{};
  p[3] = kUpperLimit[3] + 0.1;
  EXPECT_THROW(SimulatedArm arm(p), fabl_core::ConfigError);
  EXPECT_THROW(SimulatedArm arm(ArmPose{}, {0.0, 1.0}), fabl_core::ConfigError);
}

}  // namespace
