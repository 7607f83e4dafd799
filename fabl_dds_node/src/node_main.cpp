// fabl_dds_node: recognises the behaviour of every tracked person from a DDS skeleton stream.

#include <iostream>

#include <CLI/CLI.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_dds_node", "/"});
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_dds_node: error: " << e.what() << std::endl;
    return 2;
  }
  CLI::App app{"fabl_dds_node - real-time behaviour recognition of every person in a DDS skeleton stream.\n"
    "Domain from ROS_DOMAIN_ID (default 0); ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1.\n"
    "ROS 2 arguments after --ros-args: -r __node:=NAME, -r __ns:=/NS, -r /topic:=/other, -p key:=value,\n"
    "--params-file FILE, -e ENCLAVE."};
  std::string config_file, model;
  std::vector<std::string> overrides;
  bool list = false;
  app.add_option("-c,--config", config_file, "ROS 2 parameter file (fabl_dds_node: ros__parameters: ...)")
  ->check(CLI::ExistingFile);
  app.add_option("-m,--model", model, "Model file (overrides the parameter 'model')");
  app.add_option("-p,--param", overrides, "Override a parameter: key:=value (repeatable)");
  app.add_flag("--list-parameters", list, "Print every parameter with its meaning and exit");
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());
  if (list) {
    for (const auto & [key, text] : fabl_dds_node::node_config_keys()) {std::cout << key << "  " << text << "\n";}
    return 0;
  }

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads

  try {
    if (config_file.empty() && !ros.params_files.empty()) {config_file = ros.params_files.back();}
    overrides.insert(overrides.begin(), ros.params.begin(), ros.params.end());   // the program's own -p win
    auto config = fabl_dds_node::resolve_node_config(config_file, overrides, model, ros.node);
    config.input_topic = config.effective_input_topic();
    for (auto * topic : {&config.skeleton_topic, &config.input_topic, &config.behavior_topic, &config.statistics_topic,
        &config.markers_topic})
    {
      *topic = ros.resolve_topic(*topic);
    }
    auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::load_model(config.model));
    auto participant = fabl_dds_node::participant_options_from_environment("fabl_dds_node");
    participant.node = ros.node;
    if (!ros.enclave.empty()) {participant.enclave = ros.enclave;}
    fabl_dds_node::RecognizerNode node(config, m, participant);
    std::cerr << "[fabl_dds_node] node " << participant.node.fully_qualified() << ", domain " << participant.domain_id << (participant.localhost_only ? " (localhost only)" : "")
              << ": " << config.input_topic << " (" << config.input << ") -> " << config.behavior_topic << ", model " << config.model << " ("
              << m->class_count() << " classes, layout " << m->layout.name << ")" << std::endl;
    constexpr double kTickSeconds = 0.05;   // timeouts and statistics are checked this often
    while (!shutdown.wait(kTickSeconds)) {node.tick();}
    node.stop();   // what was queued is processed: the line below is final
    std::cerr << "[fabl_dds_node] shutting down: " << node.counters().summary() << std::endl;
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl_dds_node: error: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception & e) {
    std::cerr << "fabl_dds_node: unexpected error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
