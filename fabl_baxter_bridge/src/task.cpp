#include "fabl_baxter_bridge/task.hpp"

#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

#include "fabl_core/errors.hpp"

namespace fabl_baxter_bridge
{

using fabl_core::ConfigError;

void BridgeSettings::validate() const
{
  if (hold_decisions < 1) {throw ConfigError("key 'settings.hold_decisions': must be >= 1");}
  if (!(hold_seconds >= 0.0)) {throw ConfigError("key 'settings.hold_seconds': must be >= 0");}
  if (!std::isfinite(min_score)) {throw ConfigError("key 'settings.min_score': must be a number");}
  if (!(stale_seconds > 0.0)) {throw ConfigError("key 'settings.stale_seconds': must be > 0");}
  // Baxter stops a limb whose commands pause for 0.2 s: stream well above 5 Hz.
  if (!(command_rate_hz >= 20.0 && command_rate_hz <= 1000.0)) {throw ConfigError("key 'settings.command_rate_hz': must be in 20..1000");}
  if (!(speed_fraction > 0.0 && speed_fraction <= 1.0)) {throw ConfigError("key 'settings.speed_fraction': must be in (0, 1]");}
}

namespace
{

void check_pose(const ArmPose & p, const std::string & where)
{
  const int j = first_joint_out_of_limits(p);
  if (j >= 0) {
    const auto k = static_cast<std::size_t>(j);
    throw ConfigError(where + ": joint " + kJointSuffixes[k] + " = " + std::to_string(p[k]) + " rad is outside Baxter's limits [" +
            std::to_string(kLowerLimit[k]) + ", " + std::to_string(kUpperLimit[k]) + "]");
  }
}

}  // namespace

void Task::validate() const
{
  settings.validate();
  if (steps.empty()) {throw ConfigError("task '" + name + "': no steps");}
  check_pose(left_home, "task '" + name + "', left_home");
  check_pose(right_home, "task '" + name + "', right_home");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto & s = steps[i];
    if (actions.count(s.action) == 0) {
      throw ConfigError("task '" + name + "', step " + std::to_string(i + 1) + ": no action called '" + s.action + "'");
    }
    if (s.trigger.empty() || s.trigger == "none") {
      throw ConfigError("task '" + name + "', step " + std::to_string(i + 1) + ": trigger must be a behaviour label (none never triggers)");
    }
  }
  for (const auto & [key, a] : actions) {
    if (a.waypoints.empty()) {throw ConfigError("action '" + key + "': no waypoints");}
    for (const auto & w : a.waypoints) {check_pose(w.positions, "action '" + key + "', waypoint '" + w.name + "'");}
    if (!a.gripper.empty() && a.gripper != "grip" && a.gripper != "release") {
      throw ConfigError("action '" + key + "': gripper '" + a.gripper + "' is not grip or release");
    }
  }
}

namespace
{

[[noreturn]] void fail(const std::string & path, const YAML::Node & n, const std::string & what)
{
  throw ConfigError(path + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
}

void reject_unknown(const std::string & path, const YAML::Node & map, const std::set<std::string> & allowed, const std::string & where)
{
  if (!map.IsMap()) {fail(path, map, where + ": expected a mapping of keys to values");}
  for (const auto & kv : map) {
    if (allowed.count(kv.first.Scalar()) == 0) {fail(path, kv.first, "unknown key '" + kv.first.Scalar() + "' in " + where);}
  }
}

template<typename T>
T get(const std::string & path, const YAML::Node & map, const std::string & key, const char * expected)
{
  const YAML::Node v = map[key];
  if (!v) {fail(path, map, "missing key '" + key + "'");}
  try {
    return v.as<T>();
  } catch (const YAML::Exception &) {
    fail(path, v, "key '" + key + "': expected " + expected);
  }
}

ArmPose pose(const std::string & path, const YAML::Node & n, const std::string & key)
{
  if (!n || !n.IsSequence() || n.size() != kArmJoints) {fail(path, n ? n : YAML::Node(), "key '" + key + "': expected 7 joint angles [s0, s1, e0, e1, w0, w1, w2] in radians");}
  ArmPose p{};
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    try {
      p[i] = n[i].as<double>();
    } catch (const YAML::Exception &) {
      fail(path, n[i], "key '" + key + "': angle " + std::to_string(i) + " is not a number");
    }
  }
  return p;
}

}  // namespace

namespace
{

Task load_task_unguarded(const std::string & path)
{
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile &) {
    throw ConfigError(path + ": cannot open the task file");
  } catch (const YAML::ParserException & e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) {throw ConfigError(path + ": a task file must be a YAML mapping");}
  reject_unknown(path, root, {"name", "description", "settings", "home", "actions", "steps"}, "task");
  Task t;
  t.name = get<std::string>(path, root, "name", "a string");
  if (const auto s = root["settings"]) {
    reject_unknown(path, s, {"hold_decisions", "hold_seconds", "min_score", "stale_seconds", "command_rate_hz", "speed_fraction",
      "rest_labels"}, "settings");
    if (s["rest_labels"]) {t.settings.rest_labels = get<std::vector<std::string>>(path, s, "rest_labels", "a list of labels");}
    if (s["hold_decisions"]) {t.settings.hold_decisions = get<int>(path, s, "hold_decisions", "an integer");}
    if (s["hold_seconds"]) {t.settings.hold_seconds = get<double>(path, s, "hold_seconds", "a number");}
    if (s["min_score"]) {t.settings.min_score = get<double>(path, s, "min_score", "a number");}
    if (s["stale_seconds"]) {t.settings.stale_seconds = get<double>(path, s, "stale_seconds", "a number");}
    if (s["command_rate_hz"]) {t.settings.command_rate_hz = get<double>(path, s, "command_rate_hz", "a number");}
    if (s["speed_fraction"]) {t.settings.speed_fraction = get<double>(path, s, "speed_fraction", "a number");}
  }
  const YAML::Node home = root["home"];
  if (!home) {fail(path, root, "missing key 'home'");}
  reject_unknown(path, home, {"left", "right"}, "home");
  t.left_home = pose(path, home["left"], "home.left");
  t.right_home = pose(path, home["right"], "home.right");
  const YAML::Node actions = root["actions"];
  if (!actions || !actions.IsMap()) {fail(path, root, "key 'actions': expected a mapping of action names");}
  for (const auto & kv : actions) {
    const std::string key = kv.first.Scalar();
    const YAML::Node a = kv.second;
    reject_unknown(path, a, {"arm", "waypoints", "gripper", "description"}, "action '" + key + "'");
    RobotAction ra;
    ra.name = key;
    const auto arm = get<std::string>(path, a, "arm", "left or right");
    if (arm == "left") {ra.arm = Arm::left;} else if (arm == "right") {ra.arm = Arm::right;} else {
      fail(path, a["arm"], "action '" + key + "': arm '" + arm + "' is not left or right");
    }
    if (a["gripper"]) {ra.gripper = get<std::string>(path, a, "gripper", "grip or release");}
    const YAML::Node wps = a["waypoints"];
    if (!wps || !wps.IsSequence()) {fail(path, a, "action '" + key + "': expected a list of waypoints");}
    for (const auto & w : wps) {
      reject_unknown(path, w, {"name", "positions"}, "waypoint of action '" + key + "'");
      Waypoint wp;
      wp.name = get<std::string>(path, w, "name", "a string");
      wp.positions = pose(path, w["positions"], "actions." + key + "." + wp.name);
      ra.waypoints.push_back(wp);
    }
    t.actions[key] = ra;
  }
  const YAML::Node steps = root["steps"];
  if (!steps || !steps.IsSequence()) {fail(path, root, "key 'steps': expected a list of {action, trigger}");}
  for (const auto & s : steps) {
    reject_unknown(path, s, {"action", "trigger"}, "step");
    t.steps.push_back({get<std::string>(path, s, "action", "an action name"), get<std::string>(path, s, "trigger", "a behaviour label")});
  }
  try {
    t.validate();
  } catch (const ConfigError & e) {
    throw ConfigError(path + ": " + e.what());
  }
  return t;
}

}  // namespace

Task load_task(const std::string & path)
{
  // Whatever shape the file has, the result is a ConfigError naming it, never an exception of yaml-cpp's.
  try {
    return load_task_unguarded(path);
  } catch (const YAML::Exception & e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": unexpected YAML structure: " + e.msg);
  }
}

}  // namespace fabl_baxter_bridge
