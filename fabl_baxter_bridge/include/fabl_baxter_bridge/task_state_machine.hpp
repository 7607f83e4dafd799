#pragma once
/// @file task_state_machine.hpp
/// Which robot action to start, and when, from a stream of recognised behaviours. Pure: the node feeds it
/// decisions and clock ticks and carries out what it says. A behaviour triggers only when it is held
/// (N consecutive decisions, or T seconds, above the score threshold) and fits the task's current step.

#include <optional>
#include <string>

#include "fabl_baxter_bridge/task.hpp"

namespace fabl_baxter_bridge
{

enum class Phase
{
  waiting,   ///< for the current step's trigger
  running,   ///< an action is moving; triggers are ignored
  paused,    ///< the behaviour stream went stale, or an action was cut short; resumes when behaviours arrive again
  stopped,   ///< stop requested; nothing moves until reset()
  done,      ///< every step completed
};
const char * to_string(Phase phase);

struct TriggerEvent
{
  int step{0};            ///< 0-based
  std::string action;
  std::string trigger;
};

struct BridgeStatus
{
  int step{0};                   ///< current step, 0-based; == steps when done
  int steps{0};
  Phase phase{Phase::waiting};
  std::string running_action;
  std::string last_trigger;      ///< the behaviour that started the last action
  std::string last_ignored;      ///< why the last held behaviour did not trigger
  int wrong_triggers{0};         ///< held behaviours that did not fit the step
};

class TaskStateMachine
{
public:
  /// @throws fabl_core::ConfigError for an invalid task.
  explicit TaskStateMachine(Task task);

  /// One decision for the tracked person: its label, score and time (seconds).
  /// @return the action to start when this decision completes the hold of the current step's trigger.
  std::optional<TriggerEvent> on_behavior(const std::string & label, double score, double now);
  /// The running action has finished its motion (and gripper command).
  void on_action_finished();
  /// The running action was cut short (the arm's state or the behaviour stream went stale, or the arm did
  /// not arrive): the task pauses at the same step, which its trigger must start again; @p why is the
  /// status's last_ignored. Also before a motion starts, when it cannot.
  void on_action_aborted(const std::string & why);
  /// Clock tick: pauses the task when no behaviour came for stale_seconds.
  void on_tick(double now);
  void stop();
  void reset();

  const BridgeStatus & status() const {return status_;}
  const Task & task() const {return task_;}

private:
  void clear_hold();

  Task task_;
  BridgeStatus status_;
  std::string held_label_;
  int held_count_{0};
  double held_since_{0.0};
  double last_behavior_{0.0};
  bool seen_behavior_{false};
  bool ignored_this_hold_{false};
};

}  // namespace fabl_baxter_bridge
