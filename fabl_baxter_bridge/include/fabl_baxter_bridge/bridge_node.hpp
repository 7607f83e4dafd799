#pragma once
/// @file bridge_node.hpp
/// The DDS side of the bridge: behaviours in, Baxter commands out. Callbacks convert and hand over to the
/// TaskStateMachine; a command loop streams the running motion at the task's rate.

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <map>
#include <optional>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "fabl_baxter_bridge/arm_trajectory.hpp"
#include "fabl_baxter_bridge/task_state_machine.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/sample_listener.hpp"
#include "fabl_idl/msg/Behavior.h"
#include "fabl_idl/msg/BridgeCommand.h"
#include "sensor_msgs/msg/JointState.h"

namespace fabl_baxter_bridge
{

struct BridgeOptions
{
  std::string behavior_topic{"/fabl/behaviors"};
  /// false: no reader on behavior_topic; behaviours come from a recogniser in this process through
  /// BridgeNode::deliver() (RecognizerNode::set_behavior_sink()).
  bool subscribe_behaviors{true};
  std::string command_topic{"/fabl/bridge/command"};   ///< fabl_idl/msg/BridgeCommand: stop | reset
  std::string status_topic{"/fabl/bridge/status"};
  /// Follow this person; 0: the first person whose behaviours come, until they stop for stale_seconds
  /// (decisions of two persons never add up to one held gesture).
  std::uint32_t person_id{0};
  std::uint32_t gripper_id{65538};                     ///< Baxter's electric gripper hardware id
  /// The robot's measured joints (sensor_msgs/JointState, Baxter's /robot/joint_states). Closed loop:
  /// every motion starts from the measured pose, none starts without a joint state of its arm younger
  /// than joint_state_timeout, a motion stops when they go stale, and an action ends when the measured
  /// pose is within arrival_tolerance of its last waypoint.
  std::string joint_state_topic{"/robot/joint_states"};
  bool require_joint_states{true};   ///< false: open loop, motions from the last commanded pose (no robot)
  double joint_state_timeout{0.5};   ///< s
  double arrival_tolerance{0.05};    ///< rad, every joint
  double arrival_timeout{3.0};       ///< s after the planned end of a motion; then the action is cut short
};

class BridgeNode
{
public:
  using Log = std::function<void(const std::string &)>;
  /// @throws fabl_core::FablError when an entity cannot be created.
  BridgeNode(Task task, const BridgeOptions & options, const fabl_dds_node::ParticipantOptions & participant,
    Log log = nullptr);
  ~BridgeNode();
  BridgeNode(const BridgeNode &) = delete;
  BridgeNode & operator=(const BridgeNode &) = delete;

  /// One step of the command loop: streams the running motion, finishes actions, detects a stale stream,
  /// publishes the status. Call at the task's command_rate_hz.
  void tick();
  BridgeStatus status() const;
  /// Ticks run and behaviours handed over (by the reader or deliver()) so far: what the bridge has
  /// processed, so that a caller can wait for it rather than for time.
  std::uint64_t ticks() const;
  std::uint64_t behaviors_received() const;
  /// Behaviours refused as implausible: a score not finite or beyond ±1000, a class index outside the
  /// scores or whose score is not the message's, an empty or over-long label, a class index that came
  /// before with another label.
  std::uint64_t behaviors_rejected() const;
  std::uint64_t joint_states_received() const;
  /// One behaviour, as the behaviour reader hands it over; for a recogniser in this process. Thread-safe.
  void deliver(const fabl_idl::msg::Behavior & behavior);

private:
  void on_behavior(const std::string & label, double score, std::uint32_t person, double stamp);
  void on_joint_state(const std::vector<std::string> & names, const std::vector<double> & positions);
  /// Whether @p arm's measured pose is younger than joint_state_timeout (always true in open loop).
  bool measured_fresh(Arm arm, double now) const;
  void abort_motion(const std::string & why);
  void on_command(const std::string & command);
  void publish_status();
  double now() const;

  Task task_;
  BridgeOptions options_;
  Log log_;
  TaskStateMachine machine_;
  struct Motion
  {
    Arm arm;
    ArmTrajectory trajectory;
    std::string gripper;
    double start;   ///< steady-clock seconds
  };
  std::optional<Motion> motion_;
  ArmPose left_pose_{}, right_pose_{};   // last commanded
  struct Measured
  {
    ArmPose pose{};
    double received{0.0};   ///< steady-clock seconds
    bool valid{false};
  };
  Measured left_measured_, right_measured_;
  double last_behavior_{0.0};
  std::uint32_t followed_{0};                      // the person followed now (person_id 0)
  std::map<int, std::string> class_labels_;        // class index -> label, as the recogniser sent them
  std::size_t class_count_{0};                     // of the model they came from (its number of scores)
  std::uint64_t behaviors_rejected_{0}, joint_states_received_{0};
  std::uint32_t sequence_{0};
  std::uint64_t ticks_{0}, behaviors_received_{0};
  double next_status_{0.0};
  std::string last_status_key_;
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
  mutable std::mutex mutex_;

  // The listeners outlive their readers (dds_ goes first).
  std::unique_ptr<fabl_dds_node::SampleListener<fabl_idl::msg::Behavior>> behavior_listener_;
  std::unique_ptr<fabl_dds_node::SampleListener<fabl_idl::msg::BridgeCommand>> command_listener_;
  std::unique_ptr<fabl_dds_node::SampleListener<sensor_msgs::msg::JointState>> joint_state_listener_;
  eprosima::fastdds::dds::DataWriter * left_joints_{nullptr};
  eprosima::fastdds::dds::DataWriter * right_joints_{nullptr};
  eprosima::fastdds::dds::DataWriter * left_gripper_{nullptr};
  eprosima::fastdds::dds::DataWriter * right_gripper_{nullptr};
  eprosima::fastdds::dds::DataWriter * status_writer_{nullptr};
  std::unique_ptr<fabl_dds_node::DdsParticipant> dds_;   // last: its entities go first
};

}  // namespace fabl_baxter_bridge
