#include "fabl_baxter_bridge/baxter_sim_node.hpp"

#include <chrono>
#include <iostream>

#include "baxter_core_msgs/msg/EndEffectorCommandPubSubTypes.h"
#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/log_text.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace fabl_baxter_bridge
{

BaxterSimNode::BaxterSimNode(const BaxterSimOptions & options, const fabl_dds_node::ParticipantOptions & participant, Log log)
: options_(options), log_(std::move(log)), left_(options.left_start, options.arm), right_(options.right_start, options.arm)
{
  using fabl_dds_node::type_support;
  if (!log_) {log_ = [](const std::string & l) {std::cerr << l << std::endl;};}
  for (const Arm arm : {Arm::left, Arm::right}) {
    for (int j = 0; j < kArmJoints; ++j) {state_.name().push_back(joint_name(arm, j));}
  }
  dds_ = std::make_unique<fabl_dds_node::DdsParticipant>(participant, "fabl_baxter_sim");
  // ROS 2's sensor-data profile would drop states under load; Baxter's driver publishes with the default.
  joint_states_ = &dds_->writer(options_.joint_state_topic, type_support<sensor_msgs::msg::JointStatePubSubType>(),
      {"reliable", "volatile", 10});
  const fabl_dds_node::TopicQos ros_default{"reliable", "volatile", 10};
  const auto joints = type_support<baxter_core_msgs::msg::JointCommandPubSubType>();
  const auto grippers = type_support<baxter_core_msgs::msg::EndEffectorCommandPubSubType>();
  // One listener per reader, each knowing its arm: they may fire before reader() returns.
  for (const Arm arm : {Arm::left, Arm::right}) {
    const std::string side = arm == Arm::left ? "left" : "right";
    command_listeners_.push_back(std::make_unique<fabl_dds_node::SampleListener<baxter_core_msgs::msg::JointCommand>>(
      [this, arm](const baxter_core_msgs::msg::JointCommand & c) {on_joint_command(arm, c.names(), c.command(), c.mode());}));
    dds_->reader("/robot/limb/" + side + "/joint_command", joints, ros_default, command_listeners_.back().get());
    gripper_listeners_.push_back(std::make_unique<fabl_dds_node::SampleListener<baxter_core_msgs::msg::EndEffectorCommand>>(
      [this, arm](const baxter_core_msgs::msg::EndEffectorCommand & g) {on_gripper(arm, g.command());}));
    dds_->reader("/robot/end_effector/" + side + "_gripper/command", grippers, ros_default, gripper_listeners_.back().get());
  }
}

BaxterSimNode::~BaxterSimNode()
{
  dds_->delete_readers();   // no callback into this node runs after this
}

void BaxterSimNode::on_joint_command(Arm arm, const std::vector<std::string> & names, const std::vector<double> & positions,
  int mode)
{
  std::lock_guard<std::mutex> lock(mutex_);
  auto & sim = arm == Arm::left ? left_ : right_;
  ArmPose target = sim.target();
  bool ok = mode == baxter_core_msgs::msg::JointCommand_Constants::POSITION_MODE && names.size() == positions.size();
  for (std::size_t i = 0; ok && i < names.size(); ++i) {
    int j = 0;
    while (j < kArmJoints && names[i] != joint_name(arm, j)) {++j;}
    if (j == kArmJoints) {ok = false; break;}
    target[static_cast<std::size_t>(j)] = positions[i];
  }
  if (!ok) {
    // Reported at the 1st, 2nd, 4th ... rejection.
    const auto n = ++rejected_;
    if ((n & (n - 1)) == 0) {
      log_("[fabl_baxter_sim] warning: rejected a joint command for the " + std::string(to_string(arm)) + " arm (" +
        std::to_string(rejected_) + " so far): position mode with " + std::to_string(kArmJoints) +
        " names of that arm expected, first name '" + fabl_dds_node::log_text(names.empty() ? "" : names.front()) + "'");
    }
    return;
  }
  ++accepted_;
  sim.command(target);
}

void BaxterSimNode::on_gripper(Arm arm, const std::string & command)
{
  std::lock_guard<std::mutex> lock(mutex_);
  (arm == Arm::left ? left_gripper_ : right_gripper_) = command;
}

void BaxterSimNode::step(double dt)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    left_.step(dt);
    right_.step(dt);
    state_.position().clear();
    state_.velocity().clear();
    for (const auto * sim : {&left_, &right_}) {
      state_.position().insert(state_.position().end(), sim->position().begin(), sim->position().end());
      state_.velocity().insert(state_.velocity().end(), sim->velocity().begin(), sim->velocity().end());
    }
  }
  state_.header().stamp(fabl_dds_node::to_time(
    std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()));
  joint_states_->write(&state_);
}

ArmPose BaxterSimNode::position(Arm arm) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return (arm == Arm::left ? left_ : right_).position();
}

std::string BaxterSimNode::gripper(Arm arm) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return arm == Arm::left ? left_gripper_ : right_gripper_;
}

std::uint64_t BaxterSimNode::commands_accepted() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return accepted_;
}

std::uint64_t BaxterSimNode::commands_rejected() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return rejected_;
}

}  // namespace fabl_baxter_bridge
