#pragma once
/// @file task.hpp
/// A robot task: an ordered list of robot actions, each triggered by a recognised behaviour, and the
/// joint-space motions of the actions. Read from YAML (config/serving_drinks.yaml) and validated against
/// Baxter's limits before anything moves.

#include <map>
#include <string>
#include <vector>

#include "fabl_baxter_bridge/baxter_limits.hpp"

namespace fabl_baxter_bridge
{

struct Waypoint
{
  std::string name;
  ArmPose positions{};   ///< radians
};

/// One robot action: the arm moves through its waypoints, then its gripper command (if any) is sent.
struct RobotAction
{
  std::string name;
  Arm arm{Arm::right};
  std::vector<Waypoint> waypoints;
  std::string gripper;   ///< "grip", "release" or "" (none)
};

struct TaskStep
{
  std::string action;    ///< a key of Task::actions
  std::string trigger;   ///< the behaviour label that starts it
};

/// How a behaviour must look before it triggers, and how the arms move.
struct BridgeSettings
{
  int hold_decisions{5};          ///< consecutive decisions of the trigger label needed ...
  double hold_seconds{0.0};       ///< ... or, when > 0, this long above the score threshold
  double min_score{0.3};          ///< decisions below this do not count towards a hold
  double stale_seconds{1.0};      ///< no behaviour message for this long pauses the task
  double command_rate_hz{100.0};  ///< position commands while moving (Baxter drops a limb after 0.2 s)
  double speed_fraction{0.3};     ///< of Baxter's maximum joint speeds
  /// Labels that mean "no gesture" (besides none): they break a hold like none and are not wrong triggers.
  std::vector<std::string> rest_labels{"idle"};
  /// @throws fabl_core::ConfigError naming the key.
  void validate() const;
};

struct Task
{
  std::string name;
  std::vector<TaskStep> steps;
  std::map<std::string, RobotAction> actions;
  ArmPose left_home{}, right_home{};   ///< where each arm starts (and returns to between tasks)
  BridgeSettings settings;

  /// Every step's action exists, every pose is within Baxter's limits, grippers are known commands.
  /// @throws fabl_core::ConfigError naming the action, waypoint and joint.
  void validate() const;
};

/// @throws fabl_core::ConfigError naming the file, line and key.
Task load_task(const std::string & path);

}  // namespace fabl_baxter_bridge
