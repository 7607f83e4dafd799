// fabl_replay: publishes recorded skeleton sequences as fabl_idl/msg/SkeletonArray, one person per file.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_replay", "/"});
  } catch (const fabl_core::FablError & e) {
    std::fprintf(stderr, "fabl_replay: error: %s\n", e.what());
    return 2;
  }
  CLI::App app{"fabl_replay - publish recorded skeleton sequences on a DDS topic, one person per file, "
    "all persons at once.\nDomain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1.\n"
    "ROS 2 arguments after --ros-args: -r __node:=NAME, -r __ns:=/NS, -r /topic:=/other, -e ENCLAVE."};
  std::vector<std::string> files;
  std::string format{"baxter"}, layout, topic{"/fabl/skeletons"}, frame_id{"camera"};
  double rate = 30.0, speed = 1.0, wait_timeout = 10.0;
  int loops = 1, wait_for = 1, joints = 15;
  bool fast = false;
  app.add_option("persons", files,
    "One argument per person (person i+1): a recording, or several joined by commas, played one after another")
  ->required();
  app.add_option("--format", format, "baxter (frame joint x y z) or msr (x y z c, 20 joints)")
  ->check(CLI::IsMember({"baxter", "msr"}))->capture_default_str();
  app.add_option("--layout", layout, "Layout name put in the messages (default: openni15 for baxter, kinect_v1_20 for msr)");
  app.add_option("--joints", joints, "Joints per frame of baxter-format files")->capture_default_str();
  app.add_option("--rate", rate, "Recorded frame rate, Hz")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--speed", speed, "Playback speed factor (2 = twice as fast)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--fast", fast, "As fast as possible (stamps still advance by 1/rate per frame)");
  app.add_option("--loops", loops, "Play each file this many times; 0 = until interrupted")->capture_default_str();
  app.add_option("--topic", topic, "ROS topic")->capture_default_str();
  app.add_option("--frame-id", frame_id, "header.frame_id of the messages")->capture_default_str();
  app.add_option("--wait-for-subscribers", wait_for, "Wait until this many readers match before publishing")
  ->capture_default_str();
  app.add_option("--wait-timeout", wait_timeout, "Give up waiting after this many seconds")->capture_default_str();
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());
  topic = ros.resolve_topic(topic);
  if (layout.empty()) {layout = format == "msr" ? "kinect_v1_20" : "openni15";}

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  auto interrupted = [&shutdown] {return shutdown.wait(0.0);};

  try {
    std::vector<fabl_core::SkeletonSequence> persons;
    for (const auto & arg : files) {
      std::vector<Eigen::RowVectorXd> rows;
      std::stringstream list(arg);
      for (std::string f; std::getline(list, f, ','); ) {
        const auto s = format == "msr" ? fabl_core::read_msr_sequence(f) : fabl_core::read_baxter_sequence(f, joints);
        for (int t = 0; t < s.frames(); ++t) {rows.push_back(s.positions.row(t));}
      }
      if (rows.empty()) {throw fabl_core::FablError("no frames in '" + arg + "'");}
      fabl_core::SkeletonSequence joined;
      joined.joint_count = static_cast<int>(rows.front().size() / 3);
      joined.positions.resize(static_cast<Eigen::Index>(rows.size()), rows.front().size());
      for (std::size_t t = 0; t < rows.size(); ++t) {joined.positions.row(static_cast<Eigen::Index>(t)) = rows[t];}
      persons.push_back(std::move(joined));
    }
    auto options = fabl_dds_node::participant_options_from_environment("fabl_replay");
    options.node = ros.node;
    if (!ros.enclave.empty()) {options.enclave = ros.enclave;}
    fabl_dds_node::DdsParticipant dds(options, "fabl_replay");
    const fabl_dds_node::TopicQos sensor_data{"best_effort", "volatile", 5};
    auto * writer = &dds.writer(topic, fabl_dds_node::type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), sensor_data);

    const auto wait_start = std::chrono::steady_clock::now();
    fdds::PublicationMatchedStatus matched;
    while (writer->get_publication_matched_status(matched), matched.current_count < wait_for) {
      if (interrupted()) {throw fabl_core::FablError("interrupted while waiting for subscribers");}
      if (std::chrono::steady_clock::now() - wait_start > std::chrono::duration<double>(wait_timeout)) {
        throw fabl_core::FablError("no subscriber on " + topic + " after " + std::to_string(wait_timeout) + " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The writer has matched the readers, but a reader may not have matched the writer yet (each side
    // learns of the other on its own), and a best-effort reader drops the samples of a writer it has not
    // matched: without this pause a composed demo run lost its first 2 of 838 frames.
    if (wait_for > 0) {std::this_thread::sleep_for(std::chrono::milliseconds(250));}

    std::size_t longest = 0;
    for (const auto & p : persons) {longest = std::max<std::size_t>(longest, static_cast<std::size_t>(p.frames()));}
    const double t0 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::fprintf(stderr, "[fabl_replay] first frame stamp %.6f, %.1f Hz\n", t0, rate);
    const auto wall0 = std::chrono::steady_clock::now();
    fabl_idl::msg::SkeletonArray msg;
    msg.header().frame_id(frame_id);
    std::size_t published = 0;
    for (long loop = 0; loops == 0 || loop < loops; ++loop) {
      for (std::size_t f = 0; f < longest; ++f) {
        if (interrupted()) {loops = -1; break;}
        const long tick = loop * static_cast<long>(longest) + static_cast<long>(f);
        const double stamp = t0 + tick / rate;
        if (!fast) {std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(tick / rate / speed));}
        msg.header().stamp(fabl_dds_node::to_time(stamp));
        msg.skeletons().clear();
        for (std::size_t i = 0; i < persons.size(); ++i) {
          const auto & p = persons[i];
          if (static_cast<int>(f) >= p.frames()) {continue;}
          fabl_idl::msg::Skeleton s;
          s.header(msg.header());
          s.person_id(static_cast<uint32_t>(i + 1));
          s.layout(layout);
          s.positions().assign(p.positions.row(static_cast<Eigen::Index>(f)).data(),
            p.positions.row(static_cast<Eigen::Index>(f)).data() + p.positions.cols());
          msg.skeletons().push_back(std::move(s));
        }
        writer->write(&msg);
        ++published;
      }
      if (loops < 0) {break;}
    }
    std::cerr << "[fabl_replay] published " << published << " frames of " << persons.size() << " person(s) on " << topic
              << std::endl;
    // Best-effort samples still in the send queue would be lost by an immediate teardown.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } catch (const std::exception & e) {
    const bool ours = dynamic_cast<const fabl_core::FablError *>(&e) != nullptr;
    std::cerr << "fabl_replay: " << (ours ? "error: " : "unexpected error: ") << e.what() << std::endl;
    return 1;
  }
  return 0;
}
