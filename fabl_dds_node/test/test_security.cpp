// DDS-Security as ROS 2 configures it, on a keystore of scripts/create_keystore.sh made for the test: the
// secure chain (a tracker, the node, an observer) works; a participant without credentials matches none
// of its endpoints; an authenticated one without the permission cannot publish behaviours; a tampered or
// foreign-signed permissions document, or a missing enclave file under Enforce, stops a participant from
// starting with a clear error; Permissive runs without security and says so. All on 127.0.0.1.

#include "recognizer_node_fixture.hpp"

#include "fabl_core/errors.hpp"
#include "fabl_idl/msg/BridgeCommandPubSubTypes.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{

using namespace recognizer_node_test;
namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;

class Security : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    root_ = fs::temp_directory_path() / ("fabl_security_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    for (const char * k : {"keystore", "other"}) {
      const std::string cmd = std::string("bash ") + FABL_CREATE_KEYSTORE + " " + (root_ / k).string() + " > /dev/null";
      if (std::system(cmd.c_str()) != 0) {made_ = false;}
    }
  }
  static void TearDownTestSuite() {fs::remove_all(root_);}

  void SetUp() override
  {
    if (!made_) {GTEST_SKIP() << "scripts/create_keystore.sh failed (is openssl installed?)";}
    domain_ = next_domain();
  }

  fabl_dds_node::ParticipantOptions options(const std::string & enclave, const fs::path & keystore = root_ / "keystore") const
  {
    fabl_dds_node::ParticipantOptions o;
    o.domain_id = domain_;
    o.localhost_only = true;
    o.security = true;
    o.security_enforce = true;
    o.keystore = keystore.string();
    o.enclave = enclave;
    o.name = "test" + enclave;
    return o;
  }
  fabl_dds_node::ParticipantOptions plain() const
  {
    fabl_dds_node::ParticipantOptions o;
    o.domain_id = domain_;
    o.localhost_only = true;
    return o;
  }
  static fabl_dds_node::NodeConfig config()
  {
    fabl_dds_node::NodeConfig c;
    c.model = "in-memory";
    c.streaming.window_frames = 20;
    c.skeleton_qos = {"reliable", "volatile", 1000};
    c.behavior_qos = {"reliable", "volatile", 1000};
    c.log_behaviors = "none";
    return c;
  }

  static fs::path root_;
  static bool made_;
  int domain_{0};
};

fs::path Security::root_;
bool Security::made_ = true;

int matched(fdds::DataWriter & w)
{
  fdds::PublicationMatchedStatus s;
  w.get_publication_matched_status(s);
  return s.current_count;
}

int matched(fdds::DataReader & r)
{
  fdds::SubscriptionMatchedStatus s;
  r.get_subscription_matched_status(s);
  return s.current_count;
}

TEST_F(Security, the_secure_chain_works_and_a_participant_without_credentials_matches_nothing)
{
  using fabl_dds_node::type_support;
  Inbox<fabl_idl::msg::Behavior> seen, stolen;   // before the participants whose readers call them
  fabl_dds_node::RecognizerNode node(config(), model(), options("/fabl/fabl_dds_node"), [](const std::string &) {});
  fabl_dds_node::DdsParticipant tracker(options("/fabl/tracker"), "tracker", fabl_dds_node::DdsParticipant::Graph::hidden);
  fabl_dds_node::DdsParticipant observer(options("/fabl/observer"), "observer", fabl_dds_node::DdsParticipant::Graph::hidden);
  fabl_dds_node::DdsParticipant intruder(plain(), "intruder", fabl_dds_node::DdsParticipant::Graph::hidden);
  const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 1000};
  auto & skeletons = tracker.writer("/fabl/skeletons", type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), reliable);
  auto & behaviors = observer.reader("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), reliable, &seen);
  auto & forged = intruder.writer("/fabl/skeletons", type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), reliable);
  auto & eavesdrop = intruder.reader("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), reliable, &stolen);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while ((matched(skeletons) < 1 ||
    matched(behaviors) < 1) && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(matched(skeletons), 1) << "the tracker did not authenticate";
  ASSERT_GE(matched(behaviors), 1) << "the observer did not authenticate";
  std::this_thread::sleep_for(300ms);   // both sides of each match
  const auto s = fabl_core::testing::synthetic_skeleton(0, 4, 3);
  for (int t = 0; t < s.frames(); ++t) {
    fabl_idl::msg::SkeletonArray real, fake;
    real.skeletons().push_back(skeleton(1, 100.0 + t / 30.0, s.positions.row(t).transpose(), "three_joints"));
    fake.skeletons().push_back(skeleton(66, 100.0 + t / 30.0, s.positions.row(t).transpose(), "three_joints"));
    skeletons.write(&real);
    forged.write(&fake);
  }
  const std::size_t expected = static_cast<std::size_t>(s.frames() - 20 + 1);
  ASSERT_TRUE(seen.wait_for_count(expected, kMessageTimeout)) << seen.size() << " behaviours through the secure chain";
  for (const auto & b : seen.messages()) {EXPECT_EQ(b.person_id(), 1u) << "a behaviour of the intruder's person";}
  EXPECT_EQ(node.counters().received, static_cast<std::uint64_t>(s.frames()));
  EXPECT_EQ(matched(forged), 0);
  EXPECT_EQ(matched(eavesdrop), 0);
  EXPECT_EQ(stolen.size(), 0u) << "behaviours reached a participant without credentials";
}

TEST_F(Security, an_authenticated_participant_without_the_permission_cannot_publish_behaviours_or_commands)
{
  using fabl_dds_node::type_support;
  const fabl_dds_node::TopicQos qos{"reliable", "volatile", 10};
  const auto behavior = type_support<fabl_idl::msg::BehaviorPubSubType>();
  fabl_dds_node::DdsParticipant observer(options("/fabl/observer"), "observer", fabl_dds_node::DdsParticipant::Graph::hidden);
  EXPECT_THROW(observer.writer("/fabl/behaviors", behavior, qos), fabl_core::FablError);
  fabl_dds_node::DdsParticipant tracker(options("/fabl/tracker"), "tracker", fabl_dds_node::DdsParticipant::Graph::hidden);
  EXPECT_THROW(tracker.writer("/fabl/behaviors", behavior, qos), fabl_core::FablError);
  const auto command = type_support<fabl_idl::msg::BridgeCommandPubSubType>();
  EXPECT_THROW(tracker.writer("/fabl/bridge/command", command, qos), fabl_core::FablError);
  EXPECT_THROW(observer.writer("/fabl/bridge/command", command, qos), fabl_core::FablError);
  fabl_dds_node::DdsParticipant panel(options("/fabl/panel"), "panel", fabl_dds_node::DdsParticipant::Graph::hidden);
  EXPECT_NO_THROW(panel.writer("/fabl/bridge/command", command, qos));
  // What it may do, it can.
  EXPECT_NO_THROW(observer.reader("/fabl/behaviors", behavior, qos));
}

/// A copy of the test keystore to spoil.
fs::path copy_keystore(const fs::path & from, const fs::path & to)
{
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  return to;
}

void expect_refused(const fabl_dds_node::ParticipantOptions & o, const std::string & fragment)
{
  try {
    auto * p = fabl_dds_node::create_participant(o);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    ADD_FAILURE() << "the participant started; expected an error mentioning " << fragment;
  } catch (const fabl_core::FablError & e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST_F(Security, a_tampered_or_foreign_signed_permissions_document_stops_the_start)
{
  const auto edited = copy_keystore(root_ / "keystore", root_ / "edited");
  const auto p7s = edited / "enclaves/fabl/fabl_dds_node/permissions.p7s";
  std::stringstream text;
  text << std::ifstream(p7s).rdbuf();
  std::string doc = text.str();
  const auto at = doc.find("rt/fabl/skeletons");
  ASSERT_NE(at, std::string::npos);
  doc.replace(at, std::string("rt/fabl/skeletons").size(), "rt/fabl/bridge/command");   // grant itself the arm
  std::ofstream(p7s, std::ios::trunc) << doc;
  expect_refused(options("/fabl/fabl_dds_node", edited), "refused the security files of enclave /fabl/fabl_dds_node");

  // Signed by another keystore's CA: a valid signature, by the wrong authority.
  const auto foreign = copy_keystore(root_ / "keystore", root_ / "foreign");
  fs::copy_file(root_ / "other/enclaves/fabl/fabl_dds_node/permissions.p7s",
    foreign / "enclaves/fabl/fabl_dds_node/permissions.p7s", fs::copy_options::overwrite_existing);
  expect_refused(options("/fabl/fabl_dds_node", foreign), "refused the security files");
}

TEST_F(Security, a_missing_enclave_file_is_an_error_under_enforce_and_runs_unprotected_under_permissive)
{
  const auto partial = copy_keystore(root_ / "keystore", root_ / "partial");
  fs::remove(partial / "enclaves/fabl/fabl_dds_node/key.pem");
  expect_refused(options("/fabl/fabl_dds_node", partial), "the enclave /fabl/fabl_dds_node has no key.pem");
  expect_refused(options("/fabl/no_such_enclave"), "the enclave /fabl/no_such_enclave has no identity_ca.cert.pem");
  auto permissive = options("/fabl/fabl_dds_node", partial);
  permissive.security_enforce = false;
  testing::internal::CaptureStderr();
  auto * p = fabl_dds_node::create_participant(permissive);
  const auto said = testing::internal::GetCapturedStderr();
  ASSERT_NE(p, nullptr);
  EXPECT_NE(said.find("running WITHOUT security"), std::string::npos) << said;
  EXPECT_NE(said.find("key.pem is missing"), std::string::npos) << said;
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

}  // namespace
