// Every transition of the trigger state machine: held vs flickering behaviours, gestures out of order,
// triggers while an action runs, a stale stream, stop and reset.

#include <gtest/gtest.h>

#include "fabl_baxter_bridge/task_state_machine.hpp"

namespace
{

using fabl_baxter_bridge::Phase;
using fabl_baxter_bridge::TaskStateMachine;

fabl_baxter_bridge::Task two_step_task()
{
  fabl_baxter_bridge::Task t;
  t.name = "two";
  fabl_baxter_bridge::RobotAction a;
  a.name = "wave";
  a.waypoints = {{"up", t.right_home}};
  t.actions["wave"] = a;
  a.name = "bow";
  t.actions["bow"] = a;
  t.steps = {{"wave", "right arm up"}, {"bow", "left arm up"}};
  t.settings.hold_decisions = 3;
  t.settings.min_score = 0.3;
  t.settings.stale_seconds = 1.0;
  return t;
}

/// Feeds @p n decisions of @p label 0.1 s apart from @p t; returns how many triggered.
int feed(TaskStateMachine & m, const std::string & label, int n, double & t, double score = 0.9)
{
  int triggers = 0;
  for (int i = 0; i < n; ++i, t += 0.1) {triggers += m.on_behavior(label, score, t).has_value();}
  return triggers;
}

TEST(TaskStateMachine, held_behaviour_triggers_the_current_step_once)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  EXPECT_EQ(feed(m, "right arm up", 2, t), 0);   // 2 of 3 decisions: not yet
  auto e = m.on_behavior("right arm up", 0.9, t);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->action, "wave");
  EXPECT_EQ(e->step, 0);
  EXPECT_EQ(m.status().phase, Phase::running);
  EXPECT_EQ(m.status().last_trigger, "right arm up");
}

TEST(TaskStateMachine, flickering_behaviour_never_triggers)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(feed(m, "right arm up", 2, t), 0);
    EXPECT_EQ(feed(m, "none", 1, t), 0);           // none breaks the hold
  }
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(feed(m, "right arm up", 2, t), 0);
    EXPECT_EQ(feed(m, "right arm up", 1, t, 0.1), 0);   // below min_score breaks it too
  }
  EXPECT_EQ(m.status().phase, Phase::waiting);
}

TEST(TaskStateMachine, rest_labels_break_holds_and_are_not_wrong_triggers)
{
  TaskStateMachine m(two_step_task());   // rest_labels: idle
  double t = 0;
  EXPECT_EQ(feed(m, "idle", 10, t), 0);
  EXPECT_EQ(m.status().wrong_triggers, 0);
  EXPECT_EQ(feed(m, "right arm up", 2, t), 0);
  EXPECT_EQ(feed(m, "idle", 1, t), 0);
  EXPECT_EQ(feed(m, "right arm up", 2, t), 0);   // the hold started again
  EXPECT_EQ(feed(m, "right arm up", 1, t), 1);
}

TEST(TaskStateMachine, hold_in_seconds_when_configured)
{
  auto task = two_step_task();
  task.settings.hold_seconds = 0.5;
  TaskStateMachine m(task);
  double t = 0;
  EXPECT_EQ(feed(m, "right arm up", 5, t), 0);   // 0.0 .. 0.4 s held
  EXPECT_EQ(feed(m, "right arm up", 1, t), 1);   // at 0.5 s
}

TEST(TaskStateMachine, gesture_out_of_order_is_ignored_and_counted)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  EXPECT_EQ(feed(m, "left arm up", 6, t), 0);    // step 2's gesture during step 1
  EXPECT_EQ(m.status().wrong_triggers, 1);       // one hold, counted once
  EXPECT_NE(m.status().last_ignored.find("does not fit step 1"), std::string::npos) << m.status().last_ignored;
  EXPECT_EQ(m.status().step, 0);
}

TEST(TaskStateMachine, triggers_while_running_are_ignored_with_a_reason)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  ASSERT_EQ(feed(m, "right arm up", 3, t), 1);
  EXPECT_EQ(feed(m, "left arm up", 5, t), 0);
  EXPECT_NE(m.status().last_ignored.find("while action 'wave' runs"), std::string::npos) << m.status().last_ignored;
  m.on_action_finished();
  EXPECT_EQ(m.status().step, 1);
  EXPECT_EQ(m.status().phase, Phase::waiting);
  // The hold must start afresh after the action: the gesture held during the motion does not count.
  EXPECT_EQ(feed(m, "left arm up", 2, t), 0);
  EXPECT_EQ(feed(m, "left arm up", 1, t), 1);
  m.on_action_finished();
  EXPECT_EQ(m.status().phase, Phase::done);
  EXPECT_EQ(feed(m, "right arm up", 5, t), 0);
}

TEST(TaskStateMachine, stale_stream_pauses_and_resumes)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  EXPECT_EQ(feed(m, "right arm up", 2, t), 0);
  m.on_tick(t + 0.5);
  EXPECT_EQ(m.status().phase, Phase::waiting);
  m.on_tick(t + 1.5);                             // > stale_seconds without a behaviour
  EXPECT_EQ(m.status().phase, Phase::paused);
  t += 2.0;
  // Resumed by the next behaviour, but the earlier partial hold is gone.
  EXPECT_EQ(feed(m, "right arm up", 2, t), 0);
  EXPECT_EQ(m.status().phase, Phase::waiting);
  EXPECT_EQ(feed(m, "right arm up", 1, t), 1);
}

TEST(TaskStateMachine, stop_halts_until_reset)
{
  TaskStateMachine m(two_step_task());
  double t = 0;
  ASSERT_EQ(feed(m, "right arm up", 3, t), 1);
  m.stop();
  EXPECT_EQ(m.status().phase, Phase::stopped);
  EXPECT_TRUE(m.status().running_action.empty());
  m.on_action_finished();                         // a late "finished" does not advance a stopped task
  EXPECT_EQ(m.status().step, 0);
  EXPECT_EQ(feed(m, "right arm up", 5, t), 0);
  m.reset();
  EXPECT_EQ(m.status().phase, Phase::waiting);
  EXPECT_EQ(m.status().step, 0);
  EXPECT_EQ(feed(m, "right arm up", 3, t), 1);
}

}  // namespace
