#include "fabl_baxter_bridge/baxter_limits.hpp"

namespace fabl_baxter_bridge
{

const char * to_string(Arm arm) {return arm == Arm::left ? "left" : "right";}

std::string joint_name(Arm arm, int joint)
{
  return std::string(to_string(arm)) + "_" + kJointSuffixes[static_cast<std::size_t>(joint)];
}

int first_joint_out_of_limits(const ArmPose & pose)
{
  for (int j = 0; j < kArmJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (!(pose[k] >= kLowerLimit[k] && pose[k] <= kUpperLimit[k])) {return j;}   // NaN is out too
  }
  return -1;
}

}  // namespace fabl_baxter_bridge
