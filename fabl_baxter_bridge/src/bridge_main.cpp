// fabl_baxter_bridge: turns recognised behaviours into Baxter commands, step by step through a task.

#include <iostream>

#include <CLI/CLI.hpp>

#include "fabl_baxter_bridge/bridge_node.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

int main(int argc, char ** argv)
{
  CLI::App app{"fabl_baxter_bridge - recognised behaviours in (/fabl/behaviors), Baxter joint and gripper commands out.\n"
    "Domain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1."};
  std::string task_file;
  fabl_baxter_bridge::BridgeOptions o;
  app.add_option("-t,--task", task_file, "Task file (e.g. config/serving_drinks.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--behavior-topic", o.behavior_topic, "Behaviours to follow")->capture_default_str();
  app.add_option("--command-topic", o.command_topic, "stop / reset commands (fabl_idl/msg/BridgeCommand)")->capture_default_str();
  app.add_option("--status-topic", o.status_topic, "Status out (fabl_idl/msg/BridgeStatus)")->capture_default_str();
  app.add_option("--person-id", o.person_id, "Follow only this person; 0: any")->capture_default_str();
  app.add_option("--gripper-id", o.gripper_id, "Baxter gripper hardware id in EndEffectorCommand")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  try {
    auto task = fabl_baxter_bridge::load_task(task_file);
    const double rate = task.settings.command_rate_hz;
    fabl_baxter_bridge::BridgeNode node(std::move(task), o,
      fabl_dds_node::participant_options_from_environment("fabl_baxter_bridge"));
    std::cerr << "[fabl_baxter_bridge] task " << task_file << ", following " << o.behavior_topic << std::endl;
    while (!shutdown.wait(1.0 / rate)) {node.tick();}
    const auto s = node.status();
    std::cerr << "[fabl_baxter_bridge] shutting down at step " << s.step << "/" << s.steps << " ("
              << fabl_baxter_bridge::to_string(s.phase) << "), wrong triggers " << s.wrong_triggers << std::endl;
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_baxter_bridge: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
