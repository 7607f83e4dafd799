// fabl_record: records DDS topics into a rosbag2 bag (MCAP or sqlite3) that ros2 bag info/play accept.

#include <chrono>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/bag_recorder.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/message_types.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/rosbag2/bag_writer.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace bag = fabl_dds_node::rosbag2;

namespace
{

std::string known_types_text()
{
  std::string s;
  for (const auto & t : fabl_dds_node::known_message_types()) {s += (s.empty() ? "" : ", ") + t;}
  return s;
}

}  // namespace

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_record", "/"});
  } catch (const fabl_core::FablError & e) {
    std::fprintf(stderr, "fabl_record: error: %s\n", e.what());
    return 2;
  }
  CLI::App app{"fabl_record - record DDS topics into a rosbag2 bag (MCAP, as ROS 2 records by default since Iron, or "
    "sqlite3) until interrupted (Ctrl-C), --duration or --max-messages.\n"
    "Domain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1.\n"
    "ROS 2 arguments after --ros-args: -r __node:=NAME, -r /topic:=/other, -e ENCLAVE."};
  std::string output, storage{"mcap"}, reliability{"best_effort"};
  std::vector<std::string> topics{"/fabl/skeletons:fabl_idl/msg/SkeletonArray", "/fabl/behaviors:fabl_idl/msg/Behavior",
    "/fabl/statistics:fabl_idl/msg/RecognizerStatistics", "/fabl/markers:visualization_msgs/msg/MarkerArray"};
  double duration = 0.0;
  std::uint64_t max_messages = 0;
  app.add_option("-o,--output", output, "The bag's folder (must not exist)")->required();
  app.add_option("-s,--storage", storage, "mcap or sqlite3")->check(CLI::IsMember({"mcap", "sqlite3"}))->capture_default_str();
  app.add_option("-t,--topic", topics, "TOPIC:TYPE to record, repeatable; the default is the recogniser's input and "
    "outputs. Types: " + known_types_text())->capture_default_str();
  app.add_option("--reliability", reliability, "QoS of the readers: best_effort matches every publisher; reliable "
    "loses nothing but matches reliable publishers only")->check(CLI::IsMember({"best_effort", "reliable"}))
  ->capture_default_str();
  app.add_option("--duration", duration, "Stop after this many seconds (0: until interrupted)")->check(CLI::NonNegativeNumber);
  app.add_option("--max-messages", max_messages, "Stop after this many messages in all (0: no limit)");
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  try {
    std::vector<std::pair<std::string, std::string>> wanted;
    for (const auto & t : topics) {
      const auto colon = t.find(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == t.size()) {
        throw fabl_core::ConfigError("--topic '" + t + "': expected TOPIC:TYPE, e.g. /fabl/skeletons:fabl_idl/msg/SkeletonArray");
      }
      const auto type = t.substr(colon + 1);
      if (!fabl_dds_node::message_type(type)) {
        throw fabl_core::ConfigError("--topic '" + t + "': type " + type + " is not known here (known: " +
                known_types_text() + ")");
      }
      wanted.emplace_back(ros.resolve_topic(t.substr(0, colon)), type);
    }
    bag::BagWriter writer(output, storage == "mcap" ? bag::Storage::mcap : bag::Storage::sqlite3);
    auto options = fabl_dds_node::participant_options_from_environment("fabl_record");
    options.node = ros.node;
    if (!ros.enclave.empty()) {options.enclave = ros.enclave;}
    std::vector<fabl_dds_node::BagRecorder::TopicCounts> counts;
    {
      fabl_dds_node::DdsParticipant dds(options, "fabl_record");
      fabl_dds_node::BagRecorder recorder(dds, writer, wanted, {reliability, "volatile", 1000});
      std::fprintf(stderr, "[fabl_record] recording %zu topic(s) into %s (%s)\n", wanted.size(), output.c_str(),
        storage.c_str());
      const auto start = std::chrono::steady_clock::now();
      while (!shutdown.wait(0.1)) {
        if (max_messages > 0 && recorder.recorded() >= max_messages) {break;}
        if (duration > 0.0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration)) {break;}
      }
      dds.delete_readers();   // no callback writes after this
      counts = recorder.counts();
    }
    writer.close();
    int status = 0;
    for (const auto & c : counts) {
      std::fprintf(stderr, "[fabl_record] %s: %llu recorded, %llu lost before the reader, %llu not written\n",
        c.topic.c_str(), static_cast<unsigned long long>(c.recorded), static_cast<unsigned long long>(c.lost),
        static_cast<unsigned long long>(c.failed));
      if (!c.error.empty()) {
        std::fprintf(stderr, "fabl_record: error: %s\n", c.error.c_str());
        status = 1;
      }
    }
    return status;
  } catch (const std::exception & e) {
    std::cerr << "fabl_record: error: " << e.what() << std::endl;
    return 1;
  }
}
