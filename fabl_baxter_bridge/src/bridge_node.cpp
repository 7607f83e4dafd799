#include "fabl_baxter_bridge/bridge_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "baxter_core_msgs/msg/EndEffectorCommandPubSubTypes.h"
#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "fabl_core/errors.hpp"
#include "fabl_dds_node/log_text.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/BridgeCommandPubSubTypes.h"
#include "fabl_idl/msg/BridgeStatusPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace fabl_baxter_bridge
{

namespace
{

std::string stamp_text(double stamp)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6f", stamp);
  return buf;
}

}  // namespace

BridgeNode::BridgeNode(Task task, const BridgeOptions & options, const fabl_dds_node::ParticipantOptions & participant, Log log)
: task_(std::move(task)), options_(options), log_(std::move(log)), machine_(task_),
  left_pose_(task_.left_home), right_pose_(task_.right_home)
{
  using fabl_dds_node::type_support;
  if (!log_) {log_ = [](const std::string & l) {std::cerr << l << std::endl;};}
  dds_ = std::make_unique<fabl_dds_node::DdsParticipant>(participant, "fabl_baxter_bridge");
  const fabl_dds_node::TopicQos ros_default{"reliable", "volatile", 10};
  const auto joints = type_support<baxter_core_msgs::msg::JointCommandPubSubType>();
  const auto gripper = type_support<baxter_core_msgs::msg::EndEffectorCommandPubSubType>();
  left_joints_ = &dds_->writer("/robot/limb/left/joint_command", joints, ros_default);
  right_joints_ = &dds_->writer("/robot/limb/right/joint_command", joints, ros_default);
  left_gripper_ = &dds_->writer("/robot/end_effector/left_gripper/command", gripper, ros_default);
  right_gripper_ = &dds_->writer("/robot/end_effector/right_gripper/command", gripper, ros_default);
  status_writer_ = &dds_->writer(options_.status_topic, type_support<fabl_idl::msg::BridgeStatusPubSubType>(), ros_default);
  // The readers last: their listeners may fire as soon as they exist, even before reader() returns.
  command_listener_ = std::make_unique<fabl_dds_node::SampleListener<fabl_idl::msg::BridgeCommand>>(
    [this](const fabl_idl::msg::BridgeCommand & c) {on_command(c.command());});
  dds_->reader(options_.command_topic, type_support<fabl_idl::msg::BridgeCommandPubSubType>(), ros_default,
    command_listener_.get());
  if (options_.require_joint_states) {
    joint_state_listener_ = std::make_unique<fabl_dds_node::SampleListener<sensor_msgs::msg::JointState>>(
      [this](const sensor_msgs::msg::JointState & j) {on_joint_state(j.name(), j.position());});
    // Baxter's driver publishes joint states with ROS 2's default profile; keep only the newest few.
    dds_->reader(options_.joint_state_topic, type_support<sensor_msgs::msg::JointStatePubSubType>(),
      {"reliable", "volatile", 5}, joint_state_listener_.get());
  }
  if (options_.subscribe_behaviors) {
    behavior_listener_ = std::make_unique<fabl_dds_node::SampleListener<fabl_idl::msg::Behavior>>(
      [this](const fabl_idl::msg::Behavior & b) {deliver(b);});
    dds_->reader(options_.behavior_topic, type_support<fabl_idl::msg::BehaviorPubSubType>(), ros_default,
      behavior_listener_.get());
  }
}

BridgeNode::~BridgeNode()
{
  dds_->delete_readers();   // no callback into this node runs after this
}

double BridgeNode::now() const {return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();}

namespace
{

/// Why a behaviour cannot be the recogniser's, or "" when it can.
std::string implausible(const fabl_idl::msg::Behavior & b)
{
  constexpr double kMaxScore = 1000.0;   // FABL's scores are near [0, 1] for one-hot targets
  if (!std::isfinite(b.score()) || std::abs(b.score()) > kMaxScore) {return "score not finite or beyond ±1000";}
  if (b.label().empty() || b.label().size() > 256) {return "empty or over-long label";}
  const auto & scores = b.scores();
  if (b.class_index() < -1 || (!scores.empty() && b.class_index() >= static_cast<int>(scores.size()))) {
    return "class index " + std::to_string(b.class_index()) + " outside the " + std::to_string(scores.size()) + " scores";
  }
  if (b.class_index() >= 0 && !scores.empty() &&
    !(std::abs(scores[static_cast<std::size_t>(b.class_index())] - b.score()) <= 1e-9 * std::max(1.0, std::abs(b.score()))))
  {
    return "score is not the score of its class index";
  }
  if (b.class_index() == -1 && b.label() != "none") {return "class index -1 with a label other than none";}
  return "";
}

}  // namespace

void BridgeNode::deliver(const fabl_idl::msg::Behavior & b)
{
  std::string why = implausible(b);
  if (why.empty() && b.class_index() >= 0 && b.label() != "none") {
    // One model's classes: an index keeps its label. Another number of classes is another model (the
    // recogniser reloaded one, taught new gestures): its labels are learnt afresh.
    std::lock_guard<std::mutex> lock(mutex_);
    if (!b.scores().empty() && b.scores().size() != class_count_) {
      if (class_count_ != 0) {
        log_("[fabl_baxter_bridge] the recogniser's classes changed (" + std::to_string(class_count_) + " -> " +
          std::to_string(b.scores().size()) + "): a new model");
      }
      class_labels_.clear();
      class_count_ = b.scores().size();
    }
    const auto [it, fresh] = class_labels_.try_emplace(b.class_index(), b.label());
    if (!fresh && it->second != b.label()) {
      why = "class index " + std::to_string(b.class_index()) + " came before as '" + fabl_dds_node::log_text(it->second) + "'";
    }
  }
  if (!why.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Reported at the 1st, 2nd, 4th ... one, so that a flood cannot flood the log.
    const auto n = ++behaviors_rejected_;
    if ((n & (n - 1)) == 0) {
      log_("[fabl_baxter_bridge] warning: refused a behaviour of person " + std::to_string(b.person_id()) + " on " +
        options_.behavior_topic + " (" + std::to_string(behaviors_rejected_) + " so far): " + why);
    }
    return;
  }
  on_behavior(b.label(), b.score(), b.person_id(), fabl_dds_node::to_seconds(b.header().stamp()));
}

void BridgeNode::on_joint_state(const std::vector<std::string> & names, const std::vector<double> & positions)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++joint_states_received_;
  if (names.size() != positions.size()) {return;}
  const double t = now();
  for (const Arm arm : {Arm::left, Arm::right}) {
    // An arm's measurement counts only whole: all seven joints, finite, inside the limits.
    ArmPose pose{};
    int found = 0;
    for (int j = 0; j < kArmJoints; ++j) {
      const auto name = joint_name(arm, j);
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == name && std::isfinite(positions[i])) {
          pose[static_cast<std::size_t>(j)] = positions[i];
          ++found;
          break;
        }
      }
    }
    if (found == kArmJoints && first_joint_out_of_limits(pose) < 0) {
      (arm == Arm::left ? left_measured_ : right_measured_) = Measured{pose, t, true};
    }
  }
}

bool BridgeNode::measured_fresh(Arm arm, double t) const
{
  if (!options_.require_joint_states) {return true;}
  const auto & m = arm == Arm::left ? left_measured_ : right_measured_;
  return m.valid && t - m.received <= options_.joint_state_timeout;
}

void BridgeNode::abort_motion(const std::string & why)
{
  motion_.reset();   // nothing more is streamed; the limb holds where it was last commanded
  machine_.on_action_aborted(why);
  log_("[fabl_baxter_bridge] halted: " + why);
  publish_status();
}

void BridgeNode::on_behavior(const std::string & label, double score, std::uint32_t person, double stamp)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++behaviors_received_;
  if (options_.person_id != 0 && person != options_.person_id) {return;}
  const double t = now();
  if (options_.person_id == 0) {
    if (followed_ != 0 && person != followed_ && t - last_behavior_ <= task_.settings.stale_seconds) {return;}
    followed_ = person;
  }
  last_behavior_ = t;
  const auto event = machine_.on_behavior(label, score, t);
  if (!event) {return;}
  const auto & action = task_.actions.at(event->action);
  if (!measured_fresh(action.arm, t)) {
    abort_motion("no joint state of the " + std::string(to_string(action.arm)) + " arm younger than " +
      std::to_string(options_.joint_state_timeout).substr(0, 4) + " s on " + options_.joint_state_topic +
      ": its pose is unknown, not moving");
    return;
  }
  // Closed loop: from where the arm is, as measured; open loop: from where it was last sent.
  const ArmPose & from = options_.require_joint_states ?
    (action.arm == Arm::left ? left_measured_ : right_measured_).pose : (action.arm == Arm::left ? left_pose_ : right_pose_);
  motion_.emplace(Motion{action.arm, ArmTrajectory(from, action.waypoints, task_.settings.speed_fraction), action.gripper, now()});
  log_("[fabl_baxter_bridge] step " + std::to_string(event->step + 1) + "/" + std::to_string(task_.steps.size()) + ": '" +
    event->trigger + "' -> " + event->action + " (" + to_string(action.arm) + " arm, " +
    std::to_string(motion_->trajectory.duration()).substr(0, 4) + " s, decision stamp " + stamp_text(stamp) + ")");
  publish_status();
}

void BridgeNode::on_command(const std::string & command)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (command == "stop") {
    machine_.stop();
    motion_.reset();   // nothing more is streamed; the limb holds where it was last commanded
    log_("[fabl_baxter_bridge] stop: all streaming halted");
  } else if (command == "reset") {
    machine_.reset();
    motion_.reset();
    followed_ = 0;
    class_labels_.clear();
    log_("[fabl_baxter_bridge] reset: task restarted at step 1");
  } else {
    log_("[fabl_baxter_bridge] warning: unknown command '" + fabl_dds_node::log_text(command) + "' on " + options_.command_topic + " (stop, reset)");
  }
  publish_status();
}

void BridgeNode::tick()
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++ticks_;
  const double t = now();
  machine_.on_tick(t);
  if (motion_ && !measured_fresh(motion_->arm, t)) {
    // Watchdog: the arm's state is unknown, so is where a command would take it.
    abort_motion("joint states of the " + std::string(to_string(motion_->arm)) + " arm stopped mid-motion (none for " +
      std::to_string(options_.joint_state_timeout).substr(0, 4) + " s)");
  } else if (motion_ && t - last_behavior_ > task_.settings.stale_seconds) {
    // Watchdog: nobody recognises what the person does any more (recogniser gone, person gone).
    abort_motion("behaviours stopped mid-motion (none for " + std::to_string(task_.settings.stale_seconds).substr(0, 4) + " s)");
  }
  if (motion_) {
    const double elapsed = t - motion_->start;
    const ArmPose pose = motion_->trajectory.at(elapsed);
    // Belt and braces: the trajectory cannot leave the limits, but nothing outside them is ever sent.
    if (first_joint_out_of_limits(pose) >= 0) {
      machine_.stop();
      motion_.reset();
      log_("[fabl_baxter_bridge] error: a commanded pose left Baxter's limits; stopped");
    } else {
      baxter_core_msgs::msg::JointCommand cmd;
      cmd.mode(baxter_core_msgs::msg::JointCommand_Constants::POSITION_MODE);
      cmd.command().assign(pose.begin(), pose.end());
      for (int j = 0; j < kArmJoints; ++j) {cmd.names().push_back(joint_name(motion_->arm, j));}
      (motion_->arm == Arm::left ? left_joints_ : right_joints_)->write(&cmd);
      (motion_->arm == Arm::left ? left_pose_ : right_pose_) = pose;
      if (elapsed >= motion_->trajectory.duration()) {
        // Closed loop: done when the arm is there as measured, not when the last command was sent.
        double off = 0.0;
        int worst = 0;
        if (options_.require_joint_states) {
          const auto & m = (motion_->arm == Arm::left ? left_measured_ : right_measured_).pose;
          for (int j = 0; j < kArmJoints; ++j) {
            const double d = std::abs(m[static_cast<std::size_t>(j)] - motion_->trajectory.end()[static_cast<std::size_t>(j)]);
            if (d > off) {off = d; worst = j;}
          }
        }
        if (off <= options_.arrival_tolerance) {
          if (!motion_->gripper.empty()) {
            baxter_core_msgs::msg::EndEffectorCommand g;
            g.id(options_.gripper_id);
            g.command(motion_->gripper);
            g.args("{}");
            g.sender("fabl_baxter_bridge");
            g.sequence_number(++sequence_);
            (motion_->arm == Arm::left ? left_gripper_ : right_gripper_)->write(&g);
          }
          log_("[fabl_baxter_bridge] done: " + machine_.status().running_action +
            (motion_->gripper.empty() ? "" : " (" + motion_->gripper + ")"));
          motion_.reset();
          machine_.on_action_finished();
        } else if (elapsed > motion_->trajectory.duration() + options_.arrival_timeout) {
          abort_motion("the " + std::string(to_string(motion_->arm)) + " arm did not arrive: joint " +
            joint_name(motion_->arm, worst) + " still " + std::to_string(off).substr(0, 5) + " rad off, " +
            std::to_string(options_.arrival_timeout).substr(0, 4) + " s after the motion's end");
        }
      }
    }
  }
  const auto & s = machine_.status();
  const std::string key = std::to_string(s.step) + to_string(s.phase) + s.last_ignored;
  if (key != last_status_key_ || t >= next_status_) {publish_status();}
}

void BridgeNode::publish_status()
{
  const auto & s = machine_.status();
  fabl_idl::msg::BridgeStatus m;
  m.header().stamp(fabl_dds_node::to_time(now()));
  m.task(task_.name);
  m.step(static_cast<uint32_t>(s.step));
  m.steps(static_cast<uint32_t>(s.steps));
  m.phase(to_string(s.phase));
  m.running_action(s.running_action);
  m.last_trigger(s.last_trigger);
  m.last_ignored(s.last_ignored);
  m.wrong_triggers(static_cast<uint32_t>(s.wrong_triggers));
  status_writer_->write(&m);
  last_status_key_ = std::to_string(s.step) + to_string(s.phase) + s.last_ignored;
  next_status_ = now() + 0.5;
}

BridgeStatus BridgeNode::status() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return machine_.status();
}

std::uint64_t BridgeNode::ticks() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return ticks_;
}

std::uint64_t BridgeNode::behaviors_received() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return behaviors_received_;
}

std::uint64_t BridgeNode::behaviors_rejected() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return behaviors_rejected_;
}

std::uint64_t BridgeNode::joint_states_received() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return joint_states_received_;
}

}  // namespace fabl_baxter_bridge
