#pragma once
/// @file baxter_sim_node.hpp
/// A simulated Baxter on DDS, in place of the robot for the demo and the tests: it reads the same
/// JointCommand and EndEffectorCommand topics as the real robot, moves two SimulatedArms towards the
/// commanded positions, and publishes sensor_msgs/JointState on /robot/joint_states, as Baxter does. It
/// starts where it is told (by default a pose that is not the task's home), so that a bridge that assumed
/// the arm at home would be caught out.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "baxter_core_msgs/msg/EndEffectorCommand.h"
#include "baxter_core_msgs/msg/JointCommand.h"
#include "fabl_baxter_bridge/baxter_limits.hpp"
#include "fabl_baxter_bridge/simulated_arm.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/sample_listener.hpp"
#include "sensor_msgs/msg/JointState.h"

namespace fabl_baxter_bridge
{

/// Not Baxter's home: both arms somewhat raised and turned out.
inline constexpr ArmPose kSimLeftStart = {0.35, -0.85, 0.2, 1.25, 0.1, 0.9, 0.3};
inline constexpr ArmPose kSimRightStart = {-0.35, -0.85, -0.2, 1.25, -0.1, 0.9, -0.3};

struct BaxterSimOptions
{
  std::string joint_state_topic{"/robot/joint_states"};
  ArmPose left_start{kSimLeftStart};
  ArmPose right_start{kSimRightStart};
  SimulatedArmSettings arm;
};

class BaxterSimNode
{
public:
  using Log = std::function<void(const std::string &)>;
  /// @throws fabl_core::FablError when an entity cannot be created, ConfigError for a bad start pose.
  BaxterSimNode(const BaxterSimOptions & options, const fabl_dds_node::ParticipantOptions & participant, Log log = nullptr);
  ~BaxterSimNode();
  BaxterSimNode(const BaxterSimNode &) = delete;
  BaxterSimNode & operator=(const BaxterSimNode &) = delete;

  /// Advances both arms by @p dt seconds and publishes their joint states. Call at the state rate (100 Hz).
  void step(double dt);
  ArmPose position(Arm arm) const;
  /// The last gripper command of @p arm ("" before any).
  std::string gripper(Arm arm) const;
  std::uint64_t commands_accepted() const;
  /// Commands that named an unknown joint, were not in position mode, or had mismatched lengths.
  std::uint64_t commands_rejected() const;

private:
  void on_joint_command(Arm arm, const std::vector<std::string> & names, const std::vector<double> & positions, int mode);
  void on_gripper(Arm arm, const std::string & command);

  BaxterSimOptions options_;
  Log log_;
  mutable std::mutex mutex_;
  SimulatedArm left_, right_;
  std::string left_gripper_, right_gripper_;
  std::uint64_t accepted_{0}, rejected_{0};
  sensor_msgs::msg::JointState state_;
  // The listeners outlive their readers (dds_ goes first).
  std::vector<std::unique_ptr<fabl_dds_node::SampleListener<baxter_core_msgs::msg::JointCommand>>> command_listeners_;
  std::vector<std::unique_ptr<fabl_dds_node::SampleListener<baxter_core_msgs::msg::EndEffectorCommand>>> gripper_listeners_;
  eprosima::fastdds::dds::DataWriter * joint_states_{nullptr};
  std::unique_ptr<fabl_dds_node::DdsParticipant> dds_;   // last: its entities go first
};

}  // namespace fabl_baxter_bridge
