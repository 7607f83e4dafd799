// Faults survived, process by process: fabl_dds_node killed (SIGKILL) and restarted in the middle of the
// serving-drinks task, fabl_baxter_bridge killed and restarted, a skeleton source killed beside another.
// The test is the camera (a person of `fabl synth` performing the task's gestures, 30 Hz, stamped by the
// wall clock) and the robot's side of the wire (it reads every joint command and the bridge's status). The
// node, the bridge and fabl_replay are the installed executables. All traffic on 127.0.0.1, a domain of
// the test's own.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"
#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "fabl_baxter_bridge/baxter_limits.hpp"
#include "fabl_core/synthetic/synthetic_gestures.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/BridgeStatusPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"


namespace
{

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using fabl_core::SyntheticGesture;
using fabl_workspace_test::Process;

const std::string kRoot = FABL_INSTALL_ROOT;

/// Every joint command the bridge writes, checked against Baxter's limits as it arrives.
class JointCommands : public eprosima::fastdds::dds::DataReaderListener
{
public:
  void on_data_available(eprosima::fastdds::dds::DataReader * reader) override
  {
    baxter_core_msgs::msg::JointCommand m;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {continue;}
      ++count_;
      fabl_baxter_bridge::ArmPose pose{};
      if (m.command().size() != pose.size()) {
        ++out_of_limits_;
        continue;
      }
      std::copy(m.command().begin(), m.command().end(), pose.begin());
      if (fabl_baxter_bridge::first_joint_out_of_limits(pose) >= 0) {++out_of_limits_;}
    }
  }
  std::uint64_t count() const {return count_;}
  std::uint64_t out_of_limits() const {return out_of_limits_;}

private:
  std::atomic<std::uint64_t> count_{0}, out_of_limits_{0};
};

/// How long a freshly started bridge may take to be seen (process start and DDS discovery).
constexpr std::chrono::seconds kBridgeAppears{60};

class FaultTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    dir_ = fs::temp_directory_path() / ("fabl_faults_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string fabl = FABL_EXECUTABLE;
    const std::string d = dir_.string();
    ASSERT_EQ(std::system((fabl + " -q synth --out " + d + "/train --subjects 1,2,3,4 --repetitions 10 --idle-class").c_str()), 0);
    ASSERT_EQ(std::system((fabl + " -q train --data " + d + "/train -o " + d + "/model.yaml").c_str()), 0);
    // The task as it ships, its motions at full speed so that the test does not wait for them.
    std::ifstream in(kRoot + "/fabl_baxter_bridge/share/fabl_baxter_bridge/config/serving_drinks.yaml");
    std::stringstream task;
    task << in.rdbuf();
    std::string text = task.str();
    const auto at = text.find("speed_fraction: 0.3");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, std::string("speed_fraction: 0.3").size(), "speed_fraction: 1.0");
    std::ofstream(d + "/task.yaml") << text;
  }
  static void TearDownTestSuite() {fs::remove_all(dir_);}

  void SetUp() override
  {
    ::setenv("ROS_DOMAIN_ID", std::to_string(fabl_dds_node::testing::reserve_test_domain()).c_str(), 1);
    ::setenv("ROS_LOCALHOST_ONLY", "1", 1);
    using fabl_dds_node::type_support;
    auto options = fabl_dds_node::participant_options_from_environment("fault_test");
    peer_ = std::make_unique<fabl_dds_node::DdsParticipant>(options, "fault test", fabl_dds_node::DdsParticipant::Graph::hidden);
    const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 1000};
    skeletons_ = &peer_->writer("/fabl/skeletons", type_support<fabl_idl::msg::SkeletonArrayPubSubType>(),
        {"best_effort", "volatile", 5});
    peer_->reader("/fabl/bridge/status", type_support<fabl_idl::msg::BridgeStatusPubSubType>(), reliable, &status_);
    peer_->reader("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), reliable, &behaviors_);
    peer_->reader("/fabl/statistics", type_support<fabl_idl::msg::RecognizerStatisticsPubSubType>(), reliable,
      &statistics_);
    for (const char * arm : {"left", "right"}) {
      peer_->reader(std::string("/robot/limb/") + arm + "/joint_command",
        type_support<baxter_core_msgs::msg::JointCommandPubSubType>(), reliable, &joints_);
    }
    subject_ = fabl_core::synthetic_subject(9);
  }

  void TearDown() override {peer_.reset();}

  std::unique_ptr<Process> start_node()
  {
    return std::make_unique<Process>(std::vector<std::string>{kRoot + "/fabl_dds_node/bin/fabl_dds_node", "--config",
        kRoot + "/fabl_dds_node/share/fabl_dds_node/config/fabl_dds_node.yaml", "-p", "model:=" + (dir_ / "model.yaml").string(),
        "-p", "statistics_period:=0.2"}, (dir_ / "node.log").string());
  }
  std::unique_ptr<Process> start_sim()
  {
    return std::make_unique<Process>(std::vector<std::string>{kRoot + "/fabl_baxter_bridge/bin/fabl_baxter_sim"},
        (dir_ / "sim.log").string());
  }
  std::unique_ptr<Process> start_bridge()
  {
    return std::make_unique<Process>(std::vector<std::string>{kRoot + "/fabl_baxter_bridge/bin/fabl_baxter_bridge",
        "--task", (dir_ / "task.yaml").string()}, (dir_ / "bridge.log").string());
  }

  /// Person @p person performs @p gesture in front of the camera: its frames at 30 Hz, stamped now.
  void perform(SyntheticGesture gesture, std::uint32_t person = 1)
  {
    const auto s = fabl_core::synthesize_gesture(gesture, subject_, seed_++);
    for (int t = 0; t < s.frames(); ++t) {
      fabl_idl::msg::SkeletonArray m;
      fabl_idl::msg::Skeleton k;
      const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      k.header().stamp(fabl_dds_node::to_time(now));
      k.header().frame_id("camera");
      k.person_id(person);
      k.layout("openni15");
      k.positions().assign(s.positions.row(t).data(), s.positions.row(t).data() + s.positions.cols());
      m.header(k.header());
      m.skeletons().push_back(k);
      skeletons_->write(&m);
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
    }
  }

  /// Performs @p gesture, with idle motion after each performance, until @p done or @p timeout.
  bool perform_until(SyntheticGesture gesture, const std::function<bool()> & done, std::chrono::seconds timeout = 60s)
  {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      perform(gesture);
      if (done()) {return true;}
      perform(SyntheticGesture::idle);
      if (done()) {return true;}
    }
    return false;
  }

  fabl_idl::msg::BridgeStatus last_status()
  {
    const auto m = status_.messages();
    return m.empty() ? fabl_idl::msg::BridgeStatus() : m.back();
  }
  bool step_done(std::uint32_t step)
  {
    const auto s = last_status();
    return s.step() >= step && s.phase() != "running";
  }
  bool wait_status(const std::function<bool(const fabl_idl::msg::BridgeStatus &)> & done, std::chrono::seconds timeout = 15s)
  {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!status_.messages().empty() && done(last_status())) {return true;}
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

  /// The task's triggers, step by step.
  static constexpr SyntheticGesture kTriggers[] = {SyntheticGesture::right_arm_up, SyntheticGesture::left_arm_up,
    SyntheticGesture::right_pour, SyntheticGesture::right_arm_down, SyntheticGesture::left_serve,
    SyntheticGesture::left_arm_down};

  static fs::path dir_;
  std::unique_ptr<fabl_dds_node::DdsParticipant> peer_;
  eprosima::fastdds::dds::DataWriter * skeletons_{nullptr};
  fabl_dds_node::testing::Inbox<fabl_idl::msg::BridgeStatus> status_;
  fabl_dds_node::testing::Inbox<fabl_idl::msg::Behavior> behaviors_;
  fabl_dds_node::testing::Inbox<fabl_idl::msg::RecognizerStatistics> statistics_;
  JointCommands joints_;
  fabl_core::SyntheticSubject subject_;
  std::uint32_t seed_{1000};
};

fs::path FaultTest::dir_;

TEST_F(FaultTest, the_node_killed_mid_task_stops_the_arm_and_the_task_goes_on_after_its_restart)
{
  auto sim = start_sim();
  auto node = start_node();
  auto bridge = start_bridge();
  ASSERT_TRUE(sim->started() && node->started() && bridge->started());
  ASSERT_TRUE(wait_status([](const auto & s) {return s.phase() == "waiting";})) << bridge->log();
  ASSERT_TRUE(perform_until(kTriggers[0], [&] {return step_done(1);})) << node->log() << bridge->log();
  // Killed while the second action runs: no behaviour comes any more, and the bridge's watchdog stops
  // the arm within stale_seconds (1 s); the task pauses at that step.
  ASSERT_TRUE(perform_until(kTriggers[1], [&] {
      const auto st = last_status();
      return st.step() >= 2 || (st.step() == 1 && st.phase() == "running");
    }));
  node->kill(SIGKILL);
  ASSERT_TRUE(wait_status([](const auto & s) {return s.phase() == "paused";}, 20s))
    << "phase " << last_status().phase() << ", step " << last_status().step() << "\n" << bridge->log();
  const auto paused_step = last_status().step();
  std::this_thread::sleep_for(300ms);   // what was written before the pause has arrived
  const auto commands_when_paused = joints_.count();
  perform(SyntheticGesture::idle);   // the camera goes on; nothing recognises it
  EXPECT_EQ(joints_.count(), commands_when_paused) << "the arm moved while the task was paused";
  EXPECT_EQ(last_status().phase(), "paused");

  node = start_node();
  for (std::uint32_t step = paused_step; step < 6; ++step) {
    ASSERT_TRUE(perform_until(kTriggers[step], [&] {return step_done(step + 1);}))
      << "step " << step + 1 << ": phase " << last_status().phase() << "\n" << bridge->log();
  }
  EXPECT_TRUE(wait_status([](const auto & s) {return s.phase() == "done";}));
  EXPECT_GT(joints_.count(), 0u);
  EXPECT_EQ(joints_.out_of_limits(), 0u);
}

TEST_F(FaultTest, a_restarted_bridge_starts_the_task_afresh_and_commands_nothing_until_its_first_trigger)
{
  auto sim = start_sim();
  auto node = start_node();
  auto bridge = start_bridge();
  // A new participant can take long to be discovered on a loaded machine: the waits for a bridge to
  // appear allow for it (kBridgeAppears); what it does once there is what is tested.
  ASSERT_TRUE(wait_status([](const auto & s) {return s.phase() == "waiting";}, kBridgeAppears)) << bridge->log();
  ASSERT_TRUE(perform_until(kTriggers[0], [&] {return step_done(1);}));
  bridge->kill(SIGKILL);
  // The person moves on while no bridge runs: the trigger decisions still in flight (the node's queue and
  // window) are delivered before the new bridge exists, which must not inherit them.
  perform(SyntheticGesture::idle);
  // Once the node has let the person go, every decision of those frames has been made and sent: a node
  // that lags behind its frames (a loaded machine) would otherwise still be deciding, with windows that
  // hold the trigger, when the new bridge comes.
  ASSERT_TRUE(statistics_.wait_for([](const auto & m) {return !m.empty() && m.back().persons_tracked() == 0;}, 20s));
  status_.clear();
  const auto commands_before = joints_.count();
  bridge = start_bridge();
  // The documented policy: a new bridge knows nothing of the old one's task; it starts at step 1, waiting,
  // and its first motion starts from where the arm is measured to be.
  ASSERT_TRUE(wait_status([](const auto & s) {return s.step() == 0 && s.phase() == "waiting";}, kBridgeAppears))
    << bridge->log();
  perform(SyntheticGesture::idle);
  perform(kTriggers[1]);   // not step 1's trigger: a wrong trigger, no motion
  perform(SyntheticGesture::idle);
  EXPECT_EQ(joints_.count(), commands_before) << "the restarted bridge moved an arm without its trigger";
  ASSERT_TRUE(perform_until(kTriggers[0], [&] {return step_done(1);}));
  EXPECT_GT(joints_.count(), commands_before);
  EXPECT_EQ(joints_.out_of_limits(), 0u);
}

TEST_F(FaultTest, a_killed_skeleton_source_times_its_person_out_and_the_other_goes_on)
{
  auto node = start_node();
  // Source 1: fabl_replay playing person 1 in a loop. Source 2: this test, performing as person 2.
  const auto recording = (dir_ / "person1.txt").string();
  fabl_core::SkeletonSequence s = fabl_core::synthesize_gesture(SyntheticGesture::right_arm_up, subject_, 1);
  fabl_core::append_sequence(s, fabl_core::synthesize_gesture(SyntheticGesture::idle, subject_, 2));
  fabl_core::write_baxter_sequence(s, recording);
  Process replay({kRoot + "/fabl_dds_node/bin/fabl_replay", "--format", "baxter", "--loops", "0",
      "--wait-for-subscribers", "1", recording}, (dir_ / "replay.log").string());
  const auto decisions_of = [&](std::uint32_t person) {
      std::size_t n = 0;
      for (const auto & b : behaviors_.messages()) {n += b.person_id() == person;}
      return n;
    };
  ASSERT_TRUE(statistics_.wait_for([&](const auto &) {return decisions_of(1) > 0;}, 20s)) << replay.log();
  std::thread person2([&] {for (int i = 0; i < 6; ++i) {perform(i % 2 ? SyntheticGesture::idle : SyntheticGesture::left_arm_up, 2);}});
  ASSERT_TRUE(statistics_.wait_for([](const auto & m) {return !m.empty() && m.back().persons_tracked() == 2;}, 20s));
  replay.kill(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_TRUE(statistics_.wait_for([&](const auto & m) {return !m.empty() && m.back().persons_tracked() == 1 &&
      m.back().persons_timed_out() >= 1;}, 10s));
  const auto person1_decisions = decisions_of(1), person2_decisions = decisions_of(2);
  person2.join();
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, 60s);
  EXPECT_EQ(decisions_of(1), person1_decisions) << "decisions for a person whose source is gone";
  EXPECT_GT(decisions_of(2), person2_decisions) << "person 2 was not served after person 1's source died";
  const auto last = statistics_.messages().back();
  EXPECT_EQ(last.skeletons_received(), last.frames_accepted() + last.dropped_wrong_joint_count() +
    last.dropped_unknown_layout() + last.dropped_non_finite() + last.dropped_timestamp_backwards() +
    last.dropped_duplicate() + last.dropped_deserialization() + last.dropped_invalid_stamp() +
    last.dropped_stamp_out_of_range() + last.dropped_frame_id_too_long() + last.dropped_too_many_persons() +
    last.dropped_queue_full() + last.dropped_bad_marker_id() + last.dropped_incomplete_skeleton());
}

}  // namespace
