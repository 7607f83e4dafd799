// Task files: the shipped serving-drinks task loads; poses outside Baxter's limits and bad keys are refused.

#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>

#include "fabl_baxter_bridge/task.hpp"
#include "fabl_core/errors.hpp"

namespace
{

using fabl_baxter_bridge::load_task;

const std::string kTask = std::string(FABL_CONFIG_DIR) + "/serving_drinks.yaml";

std::string shipped()
{
  std::ifstream in(kTask);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string write(const std::string & text)
{
  // One file per process: ctest runs every test case as a process of its own, in parallel.
  const auto p = ::testing::TempDir() + "task_test_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(p) << text;
  return p;
}

void expect_refused(const std::string & text, const std::string & fragment)
{
  try {
    load_task(write(text));
    FAIL() << "expected ConfigError mentioning " << fragment;
  } catch (const fabl_core::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

std::string replaced(const std::string & from, const std::string & to)
{
  auto t = shipped();
  const auto pos = t.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return t.replace(pos, from.size(), to);
}

TEST(Task, serving_drinks_has_six_steps_triggered_by_the_paper_gestures)
{
  const auto t = load_task(kTask);
  ASSERT_EQ(t.steps.size(), 6u);
  EXPECT_EQ(t.steps[0].trigger, "right arm up");
  EXPECT_EQ(t.steps[2].action, "pour");
  EXPECT_EQ(t.actions.at("fetch_bottle").arm, fabl_baxter_bridge::Arm::right);
  EXPECT_EQ(t.actions.at("fetch_cup").gripper, "grip");
  EXPECT_EQ(t.settings.hold_decisions, 5);
}

TEST(Task, refuses_a_pose_outside_the_joint_limits)
{
  // e1 (elbow pitch) is limited to [-0.05, 2.618] rad.
  expect_refused(replaced("[-0.60, -0.20, 0.10, 1.45, -0.10, 0.40, 0.00]}\n  fetch_cup",
    "[-0.60, -0.20, 0.10, 2.80, -0.10, 0.40, 0.00]}\n  fetch_cup"), "joint e1 = 2.8");
  expect_refused(replaced("left:  [0.0, -0.55", "left:  [2.0, -0.55"), "left_home: joint s0");
}

TEST(Task, refuses_unknown_actions_keys_and_bad_values)
{
  expect_refused(replaced("{action: pour,", "{action: juggle,"), "no action called 'juggle'");
  expect_refused(replaced("hold_decisions: 5", "hold_decisions: 0"), "hold_decisions");
  expect_refused(replaced("speed_fraction: 0.3", "speed_fraction: 3"), "speed_fraction");
  expect_refused(replaced("gripper: release\n    waypoints:\n      - {name: at_bottle_place",
    "gripper: squeeze\n    waypoints:\n      - {name: at_bottle_place"), "gripper 'squeeze'");
  expect_refused(replaced("arm: right\n    gripper: grip", "arm: middle\n    gripper: grip"), "arm 'middle'");
  expect_refused(replaced("hold_seconds: 0.0", "hold_secs: 0.0"), "unknown key 'hold_secs'");
  expect_refused(replaced("[-0.20, -0.50, 0.10, 1.20, -0.10, 0.80, 1.50]", "[-0.20, -0.50, 0.10]"), "7 joint angles");
  expect_refused(replaced("trigger: left serve", "trigger: none"), "none never triggers");
  expect_refused("name: x\n  bad: [\n", "malformed YAML");
}

TEST(Task, sections_of_the_wrong_shape_are_refused_naming_the_section)
{
  // From ../shared/fuzz_findings: home a scalar or a list, a step a scalar. yaml-cpp's own exceptions
  // escaped load_task() and aborted the bridge.
  expect_refused("name: x\nhome: 5\n", "home: expected a mapping");
  expect_refused("name: x\nhome: [1]\n", "home: expected a mapping");
  const std::string pose = "[0, -0.55, 0, 0.75, 0, 1.26, 0]";
  expect_refused("name: x\nhome:\n  left: " + pose + "\n  right: " + pose + "\nactions:\n  a:\n    arm: left\n"
    "    waypoints: [{name: w, positions: " + pose + "}]\nsteps: [5]\n", "step: expected a mapping");
  expect_refused("name: x\nhome:\n  left: " + pose + "\n  right: " + pose + "\nactions:\n  a: [1]\n", "action 'a': expected a mapping");
  const std::string shared = FABL_FUZZ_FINDINGS_DIR;
  for (const char * name : {"task_min_home_scalar.yaml", "task_min_step_scalar.yaml", "task_min_home_list.yaml"}) {
    const std::string path = shared + "/" + name;
    if (!std::ifstream(path)) {
      std::printf("note: %s absent: only the restated fixtures are checked\n", path.c_str());
      continue;
    }
    try {
      load_task(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const fabl_core::ConfigError & e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
