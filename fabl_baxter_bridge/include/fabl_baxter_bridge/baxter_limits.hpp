#pragma once
/// @file baxter_limits.hpp
/// Baxter's arm joints and their limits (Rethink Robotics' published specifications: the URDF's joint
/// position limits and the SDK's maximum joint speeds).

#include <array>
#include <string>

namespace fabl_baxter_bridge
{

constexpr int kArmJoints = 7;
using ArmPose = std::array<double, kArmJoints>;   ///< radians, in the order of kJointSuffixes

/// s0 shoulder yaw, s1 shoulder pitch, e0 elbow roll, e1 elbow pitch, w0 w1 w2 wrist roll, pitch, roll.
constexpr std::array<const char *, kArmJoints> kJointSuffixes = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
constexpr ArmPose kLowerLimit = {-1.7016, -2.147, -3.0541, -0.05, -3.059, -1.5707, -3.059};
constexpr ArmPose kUpperLimit = {1.7016, 1.047, 3.0541, 2.618, 3.059, 2.094, 3.059};
constexpr ArmPose kMaxSpeed = {2.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0};   ///< rad/s

enum class Arm { left, right };
const char * to_string(Arm arm);

/// "right_s0" etc.: the names Baxter's JointCommand expects.
std::string joint_name(Arm arm, int joint);

/// Index of the first joint outside its limits, or -1.
int first_joint_out_of_limits(const ArmPose & pose);

}  // namespace fabl_baxter_bridge
