// Links the node's library and the bridge's core: a message converted, an arm motion planned.
#include <cstdio>

#include "fabl_baxter_bridge/arm_trajectory.hpp"
#include "fabl_dds_node/conversions.hpp"

int main()
{
  const auto t = fabl_dds_node::to_time(12.5);
  fabl_baxter_bridge::ArmPose home{};
  const fabl_baxter_bridge::ArmTrajectory motion(home, {{"raise", {0.0, -0.3, 0.0, 0.5, 0.0, 0.0, 0.0}}}, 0.5);
  std::printf("convert_and_plan: stamp %d s %u ns, motion %.2f s\n", t.sec(), t.nanosec(), motion.duration());
  return t.sec() == 12 && t.nanosec() == 500000000u && motion.duration() > 0.0 ? 0 : 1;
}
