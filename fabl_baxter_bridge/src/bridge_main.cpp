// fabl_baxter_bridge: turns recognised behaviours into Baxter commands, step by step through a task.

#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "fabl_baxter_bridge/bridge_node.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_baxter_bridge", "/"});
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_baxter_bridge: error: " << e.what() << std::endl;
    return 2;
  }
  CLI::App app{"fabl_baxter_bridge - recognised behaviours in (/fabl/behaviors), Baxter joint and gripper commands out.\n"
    "Domain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1.\n"
    "ROS 2 arguments after --ros-args: -r __node:=NAME, -r __ns:=/NS, -r /topic:=/other, -e ENCLAVE."};
  std::string task_file;
  fabl_baxter_bridge::BridgeOptions o;
  app.add_option("-t,--task", task_file, "Task file (e.g. config/serving_drinks.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--behavior-topic", o.behavior_topic, "Behaviours to follow")->capture_default_str();
  app.add_option("--command-topic", o.command_topic, "stop / reset commands (fabl_idl/msg/BridgeCommand)")->capture_default_str();
  app.add_option("--status-topic", o.status_topic, "Status out (fabl_idl/msg/BridgeStatus)")->capture_default_str();
  app.add_option("--person-id", o.person_id, "Follow only this person; 0: any")->capture_default_str();
  app.add_option("--gripper-id", o.gripper_id, "Baxter gripper hardware id in EndEffectorCommand")->capture_default_str();
  app.add_option("--joint-state-topic", o.joint_state_topic, "The robot's measured joints (sensor_msgs/JointState)")
    ->capture_default_str();
  app.add_option("--joint-state-timeout", o.joint_state_timeout,
    "No motion starts, and a running one stops, without a joint state of its arm younger than this, s")
    ->capture_default_str()->check(CLI::Range(0.01, 10.0));
  app.add_option("--arrival-tolerance", o.arrival_tolerance,
    "An action ends when every measured joint is this close to its last waypoint, rad")->capture_default_str()
    ->check(CLI::Range(0.001, 0.5));
  app.add_option("--arrival-timeout", o.arrival_timeout,
    "Time after a motion's planned end for the arm to arrive before the action is cut short, s")->capture_default_str()
    ->check(CLI::Range(0.1, 60.0));
  bool open_loop = false;
  app.add_flag("--open-loop", open_loop,
    "Ignore joint states: motions start from the last commanded pose (for a setup without a robot; never with one)");
  std::string recognizer_file;
  std::vector<std::string> recognizer_params;
  auto * recognizer_opt = app.add_option("--recognizer", recognizer_file,
    "Run the recogniser in this process, from a fabl_dds_node parameter file (e.g. config/fabl_dds_node.yaml):\n"
    "its behaviours reach the bridge by a function call (as ROS 2's intra-process communication), one DDS hop\n"
    "less than a separate fabl_dds_node; they are still published on its behavior_topic for others")
    ->check(CLI::ExistingFile);
  app.add_option("--recognizer-param", recognizer_params, "Override a recogniser parameter: key:=value (repeatable)")
    ->needs(recognizer_opt);
  app.get_option("--behavior-topic")->excludes(recognizer_opt);
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());

  o.require_joint_states = !open_loop;
  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  try {
    auto task = fabl_baxter_bridge::load_task(task_file);
    const double rate = task.settings.command_rate_hz;
    // Composed: the recogniser in this process hands its behaviours to the bridge by a call. Declared after
    // the bridge, so that it (and its calls into the bridge) stops first.
    std::optional<fabl_dds_node::NodeConfig> composed;
    if (!recognizer_file.empty()) {
      composed = fabl_dds_node::resolve_node_config(recognizer_file, recognizer_params);
      o.behavior_topic = composed->behavior_topic;
      o.subscribe_behaviors = false;
    }
    for (auto * topic : {&o.behavior_topic, &o.command_topic, &o.status_topic, &o.joint_state_topic}) {
      *topic = ros.resolve_topic(*topic);
    }
    auto participant = fabl_dds_node::participant_options_from_environment("fabl_baxter_bridge");
    participant.node = ros.node;
    if (!ros.enclave.empty()) {participant.enclave = ros.enclave;}
    fabl_baxter_bridge::BridgeNode node(std::move(task), o, participant);
    std::unique_ptr<fabl_dds_node::RecognizerNode> recognizer;
    if (composed) {
      auto model = std::make_shared<const fabl_core::FablModel>(fabl_core::load_model(composed->model));
      recognizer = std::make_unique<fabl_dds_node::RecognizerNode>(*composed, model,
        fabl_dds_node::participant_options_from_environment("fabl_baxter_bridge_recognizer"));
      recognizer->set_behavior_sink([&node](const fabl_idl::msg::Behavior & b) {node.deliver(b);});
      std::cerr << "[fabl_baxter_bridge] recogniser in this process: " << composed->skeleton_topic << " -> "
                << composed->behavior_topic << " (and to the bridge directly), model " << composed->model << std::endl;
    }
    std::cerr << "[fabl_baxter_bridge] task " << task_file << ", following "
              << (composed ? "the recogniser in this process" : o.behavior_topic) << std::endl;
    while (!shutdown.wait(1.0 / rate)) {
      node.tick();
      if (recognizer) {recognizer->tick();}
    }
    if (recognizer) {std::cerr << "[fabl_baxter_bridge] recogniser: " << recognizer->counters().summary() << std::endl;}
    const auto s = node.status();
    std::cerr << "[fabl_baxter_bridge] shutting down at step " << s.step << "/" << s.steps << " ("
              << fabl_baxter_bridge::to_string(s.phase) << "), wrong triggers " << s.wrong_triggers << std::endl;
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_baxter_bridge: error: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception & e) {   // a defect of ours: still one line and an exit code, not an abort
    std::cerr << "fabl_baxter_bridge: unexpected error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
