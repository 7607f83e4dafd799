#include "fabl_baxter_bridge/task_state_machine.hpp"

#include <algorithm>

namespace fabl_baxter_bridge
{

const char * to_string(Phase p)
{
  switch (p) {
    case Phase::waiting: return "waiting";
    case Phase::running: return "running";
    case Phase::paused: return "paused";
    case Phase::stopped: return "stopped";
    case Phase::done: return "done";
  }
  return "unknown";
}

TaskStateMachine::TaskStateMachine(Task task)
: task_(std::move(task))
{
  task_.validate();
  status_.steps = static_cast<int>(task_.steps.size());
}

void TaskStateMachine::clear_hold()
{
  held_label_.clear();
  held_count_ = 0;
  ignored_this_hold_ = false;
}

std::optional<TriggerEvent> TaskStateMachine::on_behavior(const std::string & label, double score, double now)
{
  last_behavior_ = now;
  seen_behavior_ = true;
  if (status_.phase == Phase::paused) {
    status_.phase = Phase::waiting;   // the stream is back; holds start afresh
    clear_hold();
  }
  if (status_.phase == Phase::stopped || status_.phase == Phase::done) {return std::nullopt;}
  // A flickering or weak behaviour breaks any hold: only a steady gesture may move the robot.
  const auto & rest = task_.settings.rest_labels;
  if (label == "none" || label.empty() || score < task_.settings.min_score ||
    std::find(rest.begin(), rest.end(), label) != rest.end())
  {
    clear_hold();
    return std::nullopt;
  }
  if (label != held_label_) {
    held_label_ = label;
    held_count_ = 0;
    held_since_ = now;
    ignored_this_hold_ = false;
  }
  ++held_count_;
  const bool held = task_.settings.hold_seconds > 0.0 ? now - held_since_ >= task_.settings.hold_seconds :
    held_count_ >= task_.settings.hold_decisions;
  if (!held) {return std::nullopt;}
  const auto & step = task_.steps[static_cast<std::size_t>(status_.step)];
  if (status_.phase == Phase::running) {
    if (!ignored_this_hold_) {status_.last_ignored = "'" + label + "' while action '" + status_.running_action + "' runs";}
    ignored_this_hold_ = true;
    return std::nullopt;
  }
  if (label != step.trigger) {
    if (!ignored_this_hold_) {
      status_.last_ignored = "'" + label + "' does not fit step " + std::to_string(status_.step + 1) + " (" + step.action +
        " expects '" + step.trigger + "')";
      ++status_.wrong_triggers;
    }
    ignored_this_hold_ = true;
    return std::nullopt;
  }
  TriggerEvent e{status_.step, step.action, label};
  status_.phase = Phase::running;
  status_.running_action = step.action;
  status_.last_trigger = label;
  clear_hold();
  return e;
}

void TaskStateMachine::on_action_finished()
{
  if (status_.phase != Phase::running) {return;}
  status_.running_action.clear();
  ++status_.step;
  status_.phase = status_.step >= status_.steps ? Phase::done : Phase::waiting;
  clear_hold();
}

void TaskStateMachine::on_action_aborted(const std::string & why)
{
  if (status_.phase != Phase::running) {return;}
  status_.running_action.clear();
  status_.phase = Phase::paused;
  status_.last_ignored = why;
  clear_hold();
}

void TaskStateMachine::on_tick(double now)
{
  if (status_.phase == Phase::waiting && seen_behavior_ && now - last_behavior_ > task_.settings.stale_seconds) {
    status_.phase = Phase::paused;
    clear_hold();
  }
}

void TaskStateMachine::stop()
{
  status_.phase = Phase::stopped;
  status_.running_action.clear();
  clear_hold();
}

void TaskStateMachine::reset()
{
  const int steps = status_.steps;
  status_ = BridgeStatus{};
  status_.steps = steps;
  seen_behavior_ = false;
  clear_hold();
}

}  // namespace fabl_baxter_bridge
