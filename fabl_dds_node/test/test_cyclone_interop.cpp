// Wire compatibility with a second DDS vendor, as ROS 2's Cyclone RMW would see it: an Eclipse Cyclone
// DDS participant, built from the same message definitions, publishes skeletons to a fabl_dds_node
// process (Fast DDS) and reads its behaviours. Everything on 127.0.0.1, a domain of its own.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>

#include "fabl_core/model/model_io.hpp"
#include "fabl_core/testing/synthetic_data.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_idl/msg/Behavior.h"        // Cyclone's C types (idlc), not Fast DDS's
#include "fabl_idl/msg/SkeletonArray.h"
#include "fabl_dds_node/testing/cyclone_loopback.hpp"
#include "fabl_dds_node/testing/test_domain.hpp"

extern char ** environ;

namespace
{

using namespace std::chrono_literals;
constexpr auto kMatchTimeout = 20s;
constexpr auto kBehaviorTimeout = 20s;

/// Cyclone names a type by its IDL module path; ROS 2 (and fastddsgen -typeros2) register
/// pkg::msg::dds_::Type_. A copy of idlc's descriptor with that name is what ROS 2's Cyclone layer uses.
dds_topic_descriptor_t ros2_named(const dds_topic_descriptor_t & d, const char * name)
{
  dds_topic_descriptor_t copy = d;
  copy.m_typename = name;
  return copy;
}

class CycloneInterop : public ::testing::Test
{
protected:
  void SetUp() override
  {
    domain_ = fabl_dds_node::testing::reserve_test_domain();
    setenv("CYCLONEDDS_URI", fabl_dds_node::testing::kCycloneLoopbackUri, 1);
    model_path_ = ::testing::TempDir() + "cyclone_interop_model_" + std::to_string(::getpid()) + ".yaml";
    fabl_core::save_model(fabl_core::testing::synthetic_model(), model_path_);
  }

  void TearDown() override
  {
    if (node_pid_ > 0) {
      ::kill(node_pid_, SIGKILL);
      ::waitpid(node_pid_, nullptr, 0);
    }
    if (participant_ > 0) {dds_delete(participant_);}
    std::remove(model_path_.c_str());
  }

  void start_node()
  {
    const std::string domain = "ROS_DOMAIN_ID=" + std::to_string(domain_);
    std::vector<std::string> env_strings = {domain, "ROS_LOCALHOST_ONLY=1"};
    for (char ** e = environ; *e; ++e) {
      const std::string s = *e;
      if (s.rfind("ROS_DOMAIN_ID=", 0) != 0 && s.rfind("ROS_LOCALHOST_ONLY=", 0) != 0) {env_strings.push_back(s);}
    }
    std::vector<std::string> args = {FABL_DDS_NODE_EXECUTABLE, "--model", model_path_, "-p", "window_frames:=20",
      "-p", "qos.skeletons.reliability:=reliable", "-p", "qos.skeletons.depth:=1000"};
    std::vector<char *> argv, envp;
    for (auto & a : args) {argv.push_back(a.data());}
    argv.push_back(nullptr);
    for (auto & e : env_strings) {envp.push_back(e.data());}
    envp.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&node_pid_, FABL_DDS_NODE_EXECUTABLE, nullptr, nullptr, argv.data(), envp.data()), 0);
  }

  int domain_{0};
  std::string model_path_;
  pid_t node_pid_{-1};
  dds_entity_t participant_{0};
};

TEST_F(CycloneInterop, cyclone_skeletons_in_fast_dds_behaviours_out)
{
  start_node();
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_), nullptr, nullptr);
  ASSERT_GT(participant_, 0) << dds_strretcode(participant_);
  static const auto skeleton_desc = ros2_named(fabl_idl_msg_SkeletonArray_desc, "fabl_idl::msg::dds_::SkeletonArray_");
  static const auto behavior_desc = ros2_named(fabl_idl_msg_Behavior_desc, "fabl_idl::msg::dds_::Behavior_");
  dds_qos_t * qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1000);
  const dds_entity_t sk_topic = dds_create_topic(participant_, &skeleton_desc, "rt/fabl/skeletons", nullptr, nullptr);
  const dds_entity_t be_topic = dds_create_topic(participant_, &behavior_desc, "rt/fabl/behaviors", nullptr, nullptr);
  ASSERT_GT(sk_topic, 0);
  ASSERT_GT(be_topic, 0);
  const dds_entity_t writer = dds_create_writer(participant_, sk_topic, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(participant_, be_topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(writer, 0);
  ASSERT_GT(reader, 0);

  const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
  dds_publication_matched_status_t pm{};
  dds_subscription_matched_status_t sm{};
  while (std::chrono::steady_clock::now() < deadline) {
    dds_get_publication_matched_status(writer, &pm);
    dds_get_subscription_matched_status(reader, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) {break;}
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(pm.current_count, 0u) << "fabl_dds_node's skeleton reader never matched the Cyclone writer";
  ASSERT_GT(sm.current_count, 0u) << "fabl_dds_node's behaviour writer never matched the Cyclone reader";

  // Class 2 ("foot swing") for person 7.
  const auto seq = fabl_core::testing::synthetic_skeleton(2, 3, 3);
  char frame_id[] = "camera";
  char layout[] = "three_joints";
  for (int t = 0; t < seq.frames(); ++t) {
    std::vector<double> pos(seq.positions.row(t).data(), seq.positions.row(t).data() + seq.positions.cols());
    fabl_idl_msg_Skeleton person{};
    const double stamp = 100.0 + t / 30.0;
    person.header.stamp.sec = static_cast<int32_t>(stamp);
    person.header.stamp.nanosec = static_cast<uint32_t>((stamp - static_cast<int32_t>(stamp)) * 1e9);
    person.header.frame_id = frame_id;
    person.person_id = 7;
    person.layout = layout;
    person.positions._buffer = pos.data();
    person.positions._length = person.positions._maximum = static_cast<uint32_t>(pos.size());
    fabl_idl_msg_SkeletonArray msg{};
    msg.header = person.header;
    msg.skeletons._buffer = &person;
    msg.skeletons._length = msg.skeletons._maximum = 1;
    ASSERT_EQ(dds_write(writer, &msg), DDS_RETCODE_OK);
  }

  bool got = false;
  std::string label;
  uint32_t frames = 0;
  const auto until = std::chrono::steady_clock::now() + kBehaviorTimeout;
  while (!got && std::chrono::steady_clock::now() < until) {
    void * samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(reader, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) {continue;}
      const auto * b = static_cast<const fabl_idl_msg_Behavior *>(samples[i]);
      if (b->person_id == 7) {
        label = b->label;
        frames = b->frames;
        got = got || label == "foot swing";
      }
    }
    if (n > 0) {dds_return_loan(reader, samples, n);} else {std::this_thread::sleep_for(10ms);}
  }
  EXPECT_TRUE(got) << "last behaviour label: '" << label << "'";
  EXPECT_EQ(frames, 20u);

  // SIGTERM shuts the node down cleanly.
  ASSERT_EQ(::kill(node_pid_, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(node_pid_, &status, 0), node_pid_);
  node_pid_ = -1;
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
