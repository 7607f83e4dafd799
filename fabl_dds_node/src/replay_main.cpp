// fabl_replay: publishes recorded skeleton sequences (one person per file) or a topic of a rosbag2 bag, as
// fabl_idl/msg/SkeletonArray or in the form a tracker publishes (--as markers | tf).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_dds_node/bag_skeletons.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/message_types.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/replay_output.hpp"
#include "fabl_dds_node/ros_arguments.hpp"
#include "fabl_dds_node/rosbag2/bag_reader.hpp"
#include "fabl_dds_node/shutdown_signals.hpp"

namespace fdds = eprosima::fastdds::dds;
using fabl_core::FablError;

namespace
{

struct Options
{
  std::vector<std::string> files;
  std::string bag, bag_topic, form{"skeletons"}, format{"baxter"}, layout, topic, frame_id{"camera"}, camera_frame;
  std::string reliability{"best_effort"};
  double rate = 30.0, speed = 1.0, wait_timeout = 10.0, hold = 0.0;
  bool rate_given = false;
  int loops = 1, wait_for = 1, joints = 15;
  bool fast = false;
};

std::vector<fabl_core::SkeletonSequence> read_persons(const Options & o)
{
  std::vector<fabl_core::SkeletonSequence> persons;
  for (const auto & arg : o.files) {
    std::vector<Eigen::RowVectorXd> rows;
    std::stringstream list(arg);
    const auto held = static_cast<std::size_t>(std::lround(o.hold * o.rate));
    for (std::string f; std::getline(list, f, ','); ) {
      // --hold: the person stands still in the last pose before the next recording, as one waiting for the robot.
      if (!rows.empty()) {rows.insert(rows.end(), held, rows.back());}
      const auto s = o.format == "msr" ? fabl_core::read_msr_sequence(f) : fabl_core::read_baxter_sequence(f, o.joints);
      for (int t = 0; t < s.frames(); ++t) {rows.push_back(s.positions.row(t));}
    }
    if (rows.empty()) {throw FablError("no frames in '" + arg + "'");}
    fabl_core::SkeletonSequence joined;
    joined.joint_count = static_cast<int>(rows.front().size() / 3);
    joined.positions.resize(static_cast<Eigen::Index>(rows.size()), rows.front().size());
    for (std::size_t t = 0; t < rows.size(); ++t) {joined.positions.row(static_cast<Eigen::Index>(t)) = rows[t];}
    persons.push_back(std::move(joined));
  }
  return persons;
}

void wait_for_subscribers(fdds::DataWriter & writer, const Options & o, const std::string & topic,
  const std::function<bool()> & interrupted)
{
  const auto start = std::chrono::steady_clock::now();
  fdds::PublicationMatchedStatus matched;
  while (writer.get_publication_matched_status(matched), matched.current_count < o.wait_for) {
    if (interrupted()) {throw FablError("interrupted while waiting for subscribers");}
    if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.wait_timeout)) {
      throw FablError("no subscriber on " + topic + " after " + std::to_string(o.wait_timeout) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The writer has matched the readers, but a reader may not have matched the writer yet (each side learns
  // of the other on its own), and a best-effort reader drops the samples of a writer it has not matched:
  // without this pause a composed demo run lost its first 2 of 838 frames.
  if (o.wait_for > 0) {std::this_thread::sleep_for(std::chrono::milliseconds(250));}
}

/// Files: all persons at once, frame by frame at --rate, stamped from now.
std::size_t play_files(const Options & o, fabl_dds_node::DdsParticipant & dds, const fabl_dds_node::TopicQos & qos,
  const std::function<bool()> & interrupted)
{
  const auto persons = read_persons(o);
  const std::string layout_name = o.layout.empty() ? (o.format == "msr" ? "kinect_v1_20" : "openni15") : o.layout;
  const auto layout = o.form == "skeletons" ? fabl_core::JointLayout{layout_name} :
    fabl_core::find_joint_layout(layout_name, fabl_dds_node::tracker_layout_dirs());
  fabl_dds_node::ReplayOutput out(dds, o.form, o.topic, layout, qos, o.camera_frame);
  wait_for_subscribers(out.writer(), o, out.topic(), interrupted);
  std::size_t longest = 0;
  for (const auto & p : persons) {longest = std::max<std::size_t>(longest, static_cast<std::size_t>(p.frames()));}
  const double t0 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::fprintf(stderr, "[fabl_replay] %zu person(s) as %s on %s, first frame stamp %.6f, %.1f Hz\n", persons.size(),
    o.form.c_str(), out.topic().c_str(), t0, o.rate);
  const auto wall0 = std::chrono::steady_clock::now();
  fabl_idl::msg::SkeletonArray msg;
  msg.header().frame_id(o.frame_id);
  std::size_t published = 0;
  for (long loop = 0; o.loops == 0 || loop < o.loops; ++loop) {
    for (std::size_t f = 0; f < longest; ++f) {
      if (interrupted()) {return published;}
      const long tick = loop * static_cast<long>(longest) + static_cast<long>(f);
      if (!o.fast) {std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(tick / o.rate / o.speed));}
      msg.header().stamp(fabl_dds_node::to_time(t0 + tick / o.rate));
      msg.skeletons().clear();
      for (std::size_t i = 0; i < persons.size(); ++i) {
        const auto & p = persons[i];
        if (static_cast<int>(f) >= p.frames()) {continue;}
        fabl_idl::msg::Skeleton s;
        s.header(msg.header());
        s.person_id(static_cast<uint32_t>(i + 1));
        s.layout(layout_name);
        const auto row = p.positions.row(static_cast<Eigen::Index>(f));
        s.positions().assign(row.data(), row.data() + row.size());
        msg.skeletons().push_back(std::move(s));
      }
      out.write(msg);
      ++published;
    }
  }
  std::cerr << "[fabl_replay] published " << published << " frames of " << persons.size() << " person(s) on "
            << out.topic() << std::endl;
  return published;
}

/// A bag: one topic with its recorded timing (and stamps), converted with --as when it holds SkeletonArray.
std::size_t play_bag(const Options & o, fabl_dds_node::DdsParticipant & dds, const fabl_dds_node::TopicQos & qos,
  const std::function<bool()> & interrupted)
{
  const auto & types = fabl_dds_node::skeleton_topic_types();
  // One look at the bag before playing: the topic, and for --as markers the recording's layout.
  fabl_dds_node::rosbag2::BagReader probe(o.bag);
  const auto info = fabl_dds_node::choose_skeleton_topic(probe, o.bag_topic, o.bag);
  const bool skeletons = info.type == types[0];
  const std::string as_is = info.type == types[1] ? "markers" : "tf";
  if (!skeletons && o.form != "skeletons" && o.form != as_is) {
    throw FablError("--as " + o.form + ": only a SkeletonArray topic can be converted; " + info.name + " is " + info.type);
  }
  const std::string out_topic = o.topic.empty() ? info.name : o.topic;
  std::unique_ptr<fabl_dds_node::ReplayOutput> converted;
  fdds::DataWriter * raw = nullptr;
  auto type = fabl_dds_node::message_type(info.type);
  fabl_dds_node::Sample sample(type);
  fabl_dds_node::rosbag2::BagMessage m;
  if (skeletons) {
    std::string layout_name;
    while (layout_name.empty() && probe.next(m)) {
      if (m.topic == info.name && sample.deserialize(m.data)) {
        const auto & f = *static_cast<fabl_idl::msg::SkeletonArray *>(sample.get());
        if (!f.skeletons().empty()) {layout_name = f.skeletons()[0].layout();}
      }
    }
    const auto layout = o.form == "skeletons" || layout_name.empty() ? fabl_core::JointLayout{layout_name} :
      fabl_core::find_joint_layout(layout_name, fabl_dds_node::tracker_layout_dirs());
    converted = std::make_unique<fabl_dds_node::ReplayOutput>(dds, o.form, out_topic, layout, qos, o.camera_frame);
    wait_for_subscribers(converted->writer(), o, out_topic, interrupted);
  } else {
    raw = &dds.writer(out_topic, type, qos);
    wait_for_subscribers(*raw, o, out_topic, interrupted);
  }
  const double factor = o.rate_given ? o.rate * o.speed : o.speed;
  std::fprintf(stderr, "[fabl_replay] %s: %s (%s, %llu messages) on %s at %.2fx\n", o.bag.c_str(), info.name.c_str(),
    info.type.c_str(), static_cast<unsigned long long>(info.message_count), out_topic.c_str(), factor);
  std::size_t published = 0, undecodable = 0;
  for (long loop = 0; o.loops == 0 || loop < o.loops; ++loop) {
    fabl_dds_node::rosbag2::BagReader reader(o.bag);
    std::int64_t first = -1;
    const auto wall0 = std::chrono::steady_clock::now();
    while (reader.next(m)) {
      if (interrupted()) {return published;}
      if (m.topic != info.name) {continue;}
      if (first < 0) {first = m.timestamp_ns;}
      if (!o.fast) {
        std::this_thread::sleep_until(wall0 + std::chrono::duration<double>((m.timestamp_ns - first) * 1e-9 / factor));
      }
      if (!sample.deserialize(m.data)) {
        ++undecodable;
        continue;
      }
      if (converted) {
        converted->write(*static_cast<fabl_idl::msg::SkeletonArray *>(sample.get()));
      } else {
        raw->write(sample.get());
      }
      ++published;
    }
  }
  std::cerr << "[fabl_replay] published " << published << " messages on " << out_topic << std::endl;
  if (undecodable > 0) {
    std::fprintf(stderr, "[fabl_replay] warning: %zu messages of %s could not be decoded as %s and were skipped\n",
      undecodable, info.name.c_str(), info.type.c_str());
  }
  return published;
}

}  // namespace

int main(int argc, char ** argv)
{
  fabl_dds_node::RosArguments ros;
  try {
    ros = fabl_dds_node::parse_ros_arguments(argc, argv, {"fabl_replay", "/"});
  } catch (const fabl_core::FablError & e) {
    std::fprintf(stderr, "fabl_replay: error: %s\n", e.what());
    return 2;
  }
  CLI::App app{"fabl_replay - publish recorded skeleton sequences (one person per file, all persons at once) or a "
    "skeleton topic of a rosbag2 bag, as fabl_idl/msg/SkeletonArray or as a tracker publishes them.\n"
    "Domain from ROS_DOMAIN_ID; ROS_LOCALHOST_ONLY=1 keeps all traffic on 127.0.0.1.\n"
    "ROS 2 arguments after --ros-args: -r __node:=NAME, -r __ns:=/NS, -r /topic:=/other, -e ENCLAVE."};
  Options o;
  app.add_option("persons", o.files,
    "One argument per person (person i+1): a recording, or several joined by commas, played one after another");
  app.add_option("--bag", o.bag, "Play a rosbag2 bag (folder, or a .db3/.mcap file) instead of files, with its recorded "
    "timing: a SkeletonArray, MarkerArray or TFMessage topic");
  app.add_option("--bag-topic", o.bag_topic, "The bag's topic to play (default: its only skeleton topic)");
  app.add_option("--as", o.form, "Publish as: skeletons (fabl_idl/SkeletonArray), markers (the Azure Kinect ROS "
    "driver's MarkerArray, 32 joints) or tf (an OpenNI tracker's frames, openni15 recordings)")
  ->check(CLI::IsMember({"skeletons", "markers", "tf"}))->capture_default_str();
  app.add_option("--format", o.format, "Files: baxter (frame joint x y z) or msr (x y z c, 20 joints)")
  ->check(CLI::IsMember({"baxter", "msr"}))->capture_default_str();
  app.add_option("--layout", o.layout, "Files: layout name put in the messages (default: openni15 for baxter, "
    "kinect_v1_20 for msr)");
  app.add_option("--hold", o.hold, "Files: seconds a person holds the last pose of one recording before the next "
    "of the comma-joined list (standing still, as a person waiting for the robot)")->check(CLI::Range(0.0, 3600.0))
  ->capture_default_str();
  app.add_option("--joints", o.joints, "Joints per frame of baxter-format files")->capture_default_str();
  auto * rate = app.add_option("--rate", o.rate, "Files: recorded frame rate, Hz. Bags: playback rate factor, as in "
    "ros2 bag play (default 1)")->check(CLI::PositiveNumber);
  app.add_option("--speed", o.speed, "Playback speed factor (2 = twice as fast)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--fast", o.fast, "As fast as possible (stamps still advance by 1/rate per frame)");
  app.add_option("--loops", o.loops, "Play this many times; 0 = until interrupted")->capture_default_str();
  app.add_option("--topic", o.topic, "ROS topic (default: /fabl/skeletons, /body_tracking_data or /tf by --as; a bag's "
    "own topic name)");
  app.add_option("--frame-id", o.frame_id, "Files: header.frame_id of the messages")->capture_default_str();
  app.add_option("--camera-frame", o.camera_frame, "--as markers|tf: the camera frame the joints are given in "
    "(default: the messages' frame_id)");
  app.add_option("--reliability", o.reliability, "QoS of the writer: best_effort (sensor data) or reliable")
  ->check(CLI::IsMember({"best_effort", "reliable"}))->capture_default_str();
  app.add_option("--wait-for-subscribers", o.wait_for, "Wait until this many readers match before publishing")
  ->capture_default_str();
  app.add_option("--wait-timeout", o.wait_timeout, "Give up waiting after this many seconds")->capture_default_str();
  const auto program_argv = ros.program_argv();
  CLI11_PARSE(app, static_cast<int>(program_argv.size()), program_argv.data());
  o.rate_given = rate->count() > 0;
  if (o.files.empty() == o.bag.empty()) {
    std::fprintf(stderr, "fabl_replay: error: give recordings (one per person) or --bag DIR, not both or neither\n");
    return 2;
  }
  if (!o.topic.empty()) {o.topic = ros.resolve_topic(o.topic);}

  const fabl_dds_node::ShutdownSignals shutdown;   // before Fast DDS starts its threads
  const std::function<bool()> interrupted = [&shutdown] {return shutdown.wait(0.0);};
  try {
    if (o.topic.empty() && o.bag.empty()) {
      o.topic = ros.resolve_topic(fabl_dds_node::conventional_topic(fabl_dds_node::replay_form(o.form)));
    }
    auto options = fabl_dds_node::participant_options_from_environment("fabl_replay");
    options.node = ros.node;
    if (!ros.enclave.empty()) {options.enclave = ros.enclave;}
    fabl_dds_node::DdsParticipant dds(options, "fabl_replay");
    const fabl_dds_node::TopicQos qos{o.reliability, "volatile", o.reliability == "reliable" ? 1000 : 5};
    if (o.bag.empty()) {
      play_files(o, dds, qos, interrupted);
    } else {
      play_bag(o, dds, qos, interrupted);
    }
    // Best-effort samples still in the send queue would be lost by an immediate teardown.
    std::this_thread::sleep_for(std::chrono::milliseconds(o.reliability == "reliable" ? 500 : 100));
  } catch (const std::exception & e) {
    const bool ours = dynamic_cast<const fabl_core::FablError *>(&e) != nullptr ||
      dynamic_cast<const fabl_dds_node::rosbag2::BagError *>(&e) != nullptr;
    std::cerr << "fabl_replay: " << (ours ? "error: " : "unexpected error: ") << e.what() << std::endl;
    return 1;
  }
  return 0;
}
