// fabl_baxter_sim: a simulated Baxter for the demo and the tests (baxter_sim_node.hpp).

#include <iostream>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

#include "fabl_baxter_bridge/baxter_sim_node.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

namespace
{

fabl_baxter_bridge::ArmPose parse_pose(const std::string & text, const char * option)
{
  fabl_baxter_bridge::ArmPose p{};
  std::stringstream ss(text);
  std::string field;
  std::size_t n = 0;
  while (std::getline(ss, field, ',')) {
    if (n == p.size()) {break;}
    try {
      std::size_t used = 0;
      p[n] = std::stod(field, &used);
      if (used != field.size()) {throw std::invalid_argument(field);}
    } catch (const std::exception &) {
      throw fabl_core::ConfigError(std::string(option) + ": '" + field + "' is not a number");
    }
    ++n;
  }
  if (n != p.size() || std::getline(ss, field, ',')) {
    throw fabl_core::ConfigError(std::string(option) + ": expected 7 angles s0,s1,e0,e1,w0,w1,w2 in radians");
  }
  return p;
}

}  // namespace

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_baxter_sim", "/"});
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_baxter_sim: error: " << e.what() << std::endl;
    return 2;
  }
  CLI::App app{"fabl_baxter_sim - a simulated Baxter: joint and gripper commands in (/robot/limb/{left,right}/joint_command,\n"
    "/robot/end_effector/{left,right}_gripper/command), sensor_msgs/JointState out (/robot/joint_states). Each joint\n"
    "follows its command with a first-order lag, within Baxter's speed and position limits.\n"
    "Domain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1."};
  fabl_baxter_bridge::BaxterSimOptions o;
  double rate = 100.0;
  std::string left, right;
  int random_seed = -1;
  app.add_option("--rate", rate, "Joint states per second")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_option("--lag", o.arm.lag, "Time constant of each joint's approach to its command, s")->capture_default_str();
  app.add_option("--speed-fraction", o.arm.speed_fraction, "Fastest joint motion, as a fraction of Baxter's maximum speeds")
    ->capture_default_str();
  app.add_option("--left-start", left, "Start pose of the left arm: s0,s1,e0,e1,w0,w1,w2 (default: raised, not home)");
  app.add_option("--right-start", right, "Start pose of the right arm (as --left-start)");
  app.add_option("--random-start", random_seed, "Start both arms at random poses within the limits, from this seed")
    ->check(CLI::NonNegativeNumber);
  app.add_option("--joint-state-topic", o.joint_state_topic, "Where the joint states go")->capture_default_str();
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  try {
    if (random_seed >= 0) {
      std::mt19937 rng(static_cast<std::uint32_t>(random_seed));
      o.left_start = fabl_baxter_bridge::random_pose_within_limits(rng);
      o.right_start = fabl_baxter_bridge::random_pose_within_limits(rng);
    }
    if (!left.empty()) {o.left_start = parse_pose(left, "--left-start");}
    if (!right.empty()) {o.right_start = parse_pose(right, "--right-start");}
    o.joint_state_topic = ros.resolve_topic(o.joint_state_topic);
    auto participant = fabl_dds_node::participant_options_from_environment("fabl_baxter_sim");
    participant.node = ros.node;
    if (!ros.enclave.empty()) {participant.enclave = ros.enclave;}
    fabl_baxter_bridge::BaxterSimNode sim(o, participant);
    std::cerr << "[fabl_baxter_sim] joint states on " << o.joint_state_topic << " at " << rate << " Hz, lag " << o.arm.lag
              << " s" << std::endl;
    while (!shutdown.wait(1.0 / rate)) {sim.step(1.0 / rate);}
    std::cerr << "[fabl_baxter_sim] shutting down: " << sim.commands_accepted() << " joint commands accepted, "
              << sim.commands_rejected() << " rejected" << std::endl;
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_baxter_sim: error: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception & e) {
    std::cerr << "fabl_baxter_sim: unexpected error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
