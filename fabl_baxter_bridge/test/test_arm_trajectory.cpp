// Arm motions never leave Baxter's joint limits nor exceed the allowed joint speeds (property test).

#include <gtest/gtest.h>

#include <random>

#include "fabl_baxter_bridge/arm_trajectory.hpp"
#include "fabl_core/errors.hpp"

namespace
{

using namespace fabl_baxter_bridge;

// Sampling at 1 kHz; the speed check allows for rounding in the finite difference only.
constexpr double kStep = 1e-3;
constexpr double kSpeedSlack = 1e-9;

ArmPose random_pose(std::mt19937 & rng)
{
  ArmPose p{};
  for (std::size_t j = 0; j < kArmJoints; ++j) {p[j] = std::uniform_real_distribution<double>(kLowerLimit[j], kUpperLimit[j])(rng);}
  return p;
}

TEST(ArmTrajectory, random_motions_stay_within_limits_and_speeds)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Waypoint> wps;
    for (int k = 0; k < 1 + trial % 4; ++k) {wps.push_back({"w" + std::to_string(k), random_pose(rng)});}
    const double fraction = 0.1 + 0.9 * (trial % 10) / 9.0;
    const ArmTrajectory traj(random_pose(rng), wps, fraction);
    ArmPose prev = traj.at(0.0);
    for (double t = kStep; t <= traj.duration() + 2 * kStep; t += kStep) {
      const ArmPose p = traj.at(t);
      ASSERT_EQ(first_joint_out_of_limits(p), -1) << "trial " << trial << " t " << t;
      for (std::size_t j = 0; j < kArmJoints; ++j) {
        ASSERT_LE(std::abs(p[j] - prev[j]) / kStep, fraction * kMaxSpeed[j] + kSpeedSlack) << "trial " << trial << " joint " << j;
      }
      prev = p;
    }
    EXPECT_EQ(traj.at(traj.duration() + 1.0), wps.back().positions);
  }
}

TEST(ArmTrajectory, segment_time_is_set_by_the_slowest_joint)
{
  ArmPose a{}, b{};
  b[0] = 0.6;   // s0: 0.6 rad at 0.5 * 2 rad/s -> 0.6 s
  b[4] = 0.8;   // w0: 0.8 rad at 0.5 * 4 rad/s -> 0.4 s
  const ArmTrajectory t(a, {{"b", b}}, 0.5);
  EXPECT_NEAR(t.duration(), 0.6, 1e-12);
  EXPECT_NEAR(t.at(0.3)[0], 0.3, 1e-12);
  EXPECT_NEAR(t.at(0.3)[4], 0.4, 1e-12);
}

TEST(ArmTrajectory, refuses_poses_outside_the_limits)
{
  ArmPose bad{};
  bad[3] = -1.0;   // e1 lower limit -0.05
  EXPECT_THROW(ArmTrajectory({}, {{"bad", bad}}, 0.5), fabl_core::ConfigError);
  EXPECT_THROW(ArmTrajectory({}, {}, 0.0), fabl_core::ConfigError);
}

}  // namespace
