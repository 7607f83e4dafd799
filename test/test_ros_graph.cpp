// The workspace's executables on the ROS 2 graph, as an independent participant sees them: an Eclipse
// Cyclone DDS participant (types by idlc from the rmw_dds_common .msg files) reads ros_discovery_info and
// DDS's built-in publication and subscription topics while fabl_dds_node, fabl_replay and
// fabl_baxter_bridge run as processes. Each process's announcement must name its node and list the GIDs
// of exactly the readers and writers its participant has (ROS 2's own ros_discovery_info endpoints
// aside, as rmw lists them). Everything on 127.0.0.1, a domain of its own.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>

#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"   // Cyclone's C types (idlc)
#include "fabl_dds_node/testing/cyclone_loopback.hpp"
#include "fabl_dds_node/testing/test_domain.hpp"

extern char ** environ;

namespace
{

using namespace std::chrono_literals;
constexpr auto kGraphTimeout = 30s;
using Gid = std::array<unsigned char, 16>;   // a DDS GUID; the wire Gid is zero-padded to FABL_ROS_GID_SIZE
static_assert(sizeof(rmw_dds_common_msg_Gid::data) == FABL_ROS_GID_SIZE, "the Gid of the distribution fabl_idl was built for");

Gid gid_of(const unsigned char * bytes)
{
  Gid g;
  std::memcpy(g.data(), bytes, g.size());
  return g;
}

std::string hex(const Gid & g)
{
  static const char * digits = "0123456789abcdef";
  std::string s;
  for (unsigned char b : g) {s += digits[b >> 4]; s += digits[b & 15];}
  return s;
}

/// What the graph shows of one participant: its announcement and the endpoints DDS discovery found.
struct Participant
{
  std::string node_namespace, node_name;
  int nodes{0};
  std::set<Gid> announced_readers, announced_writers;
  std::set<Gid> readers, writers;   // from DCPSSubscription / DCPSPublication, ros_discovery_info's left out
};

class RosGraph : public ::testing::Test
{
protected:
  void SetUp() override
  {
    domain_ = fabl_dds_node::testing::reserve_test_domain();
    setenv("CYCLONEDDS_URI", fabl_dds_node::testing::kCycloneLoopbackUri, 1);
    dir_ = ::testing::TempDir() + "ros_graph_" + std::to_string(::getpid());
    ::mkdir(dir_.c_str(), 0755);
    // A recording of three frames of 15 joints (Baxter format) for fabl_replay, and a model for the node.
    std::ofstream rec(dir_ + "/s1_a1_e1.txt");
    for (int f = 1; f <= 3; ++f) {
      for (int j = 1; j <= 15; ++j) {rec << f << ' ' << j << ' ' << 0.1 * j << ' ' << 0.01 * f << " 2.0\n";}
    }
    model_ = dir_ + "/model.yaml";
    run({FABL_INSTALL_ROOT "/fabl_core/bin/fabl", "synth", "--out", dir_ + "/synth", "--subjects", "1", "--repetitions", "2"});
    run({FABL_INSTALL_ROOT "/fabl_core/bin/fabl", "-q", "train", "--data", dir_ + "/synth", "-o", model_});
  }

  void TearDown() override
  {
    for (pid_t p : pids_) {
      ::kill(p, SIGKILL);
      ::waitpid(p, nullptr, 0);
    }
    if (participant_ > 0) {dds_delete(participant_);}
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }

  static void run(const std::vector<std::string> & args)
  {
    const pid_t pid = spawn(args, {});
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args[0] << " " << args[1] << " failed";
  }

  static pid_t spawn(const std::vector<std::string> & args, const std::vector<std::string> & extra_env)
  {
    std::vector<std::string> env = extra_env;
    for (char ** e = environ; *e; ++e) {env.emplace_back(*e);}
    std::vector<std::string> a = args;
    std::vector<char *> argv, envp;
    for (auto & s : a) {argv.push_back(s.data());}
    argv.push_back(nullptr);
    for (auto & s : env) {envp.push_back(s.data());}
    envp.push_back(nullptr);
    pid_t pid = -1;
    // posix_spawn takes the first of duplicate variables: the test's own come first.
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data()) != 0) {return -1;}
    return pid;
  }

  void start(const std::vector<std::string> & args)
  {
    const pid_t pid = spawn(args, {"ROS_DOMAIN_ID=" + std::to_string(domain_), "ROS_LOCALHOST_ONLY=1"});
    ASSERT_GT(pid, 0) << "cannot start " << args[0];
    pids_.push_back(pid);
  }

  /// Reads the graph until @p done holds for what was seen, or the timeout passes.
  template<typename Done>
  std::map<Gid, Participant> watch(Done done)
  {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_), nullptr, nullptr);
    EXPECT_GT(participant_, 0) << dds_strretcode(participant_);
    static dds_topic_descriptor_t desc = rmw_dds_common_msg_ParticipantEntitiesInfo_desc;
    // ROS 2 names types pkg::msg::dds_::Type_; a copy of idlc's descriptor under that name, as rmw_cyclonedds does.
    desc.m_typename = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
    const dds_entity_t topic = dds_create_topic(participant_, &desc, "ros_discovery_info", nullptr, nullptr);
    dds_qos_t * qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);   // one instance for all writers: keep each one's
    const dds_entity_t info_reader = dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    const dds_entity_t pubs = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    const dds_entity_t subs = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
    EXPECT_GT(info_reader, 0);
    EXPECT_GT(pubs, 0);
    EXPECT_GT(subs, 0);

    std::map<Gid, Participant> graph;
    const auto endpoints = [&](dds_entity_t reader, bool writers) {
        void * samples[32] = {nullptr};
        dds_sample_info_t infos[32];
        const int n = dds_take(reader, samples, infos, 32, 32);
        for (int i = 0; i < n; ++i) {
          const auto * e = static_cast<const dds_builtintopic_endpoint_t *>(samples[i]);
          if (!infos[i].valid_data || std::string(e->topic_name) == "ros_discovery_info") {continue;}
          auto & p = graph[gid_of(e->participant_key.v)];
          (writers ? p.writers : p.readers).insert(gid_of(e->key.v));
        }
        if (n > 0) {dds_return_loan(reader, samples, n);}
        return n;
      };
    const auto deadline = std::chrono::steady_clock::now() + kGraphTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int n = endpoints(pubs, true) + endpoints(subs, false);
      void * samples[16] = {nullptr};
      dds_sample_info_t infos[16];
      const int k = dds_take(info_reader, samples, infos, 16, 16);
      for (int i = 0; i < k; ++i) {
        if (!infos[i].valid_data) {continue;}
        const auto * m = static_cast<const rmw_dds_common_msg_ParticipantEntitiesInfo *>(samples[i]);
        auto & p = graph[gid_of(m->gid.data)];   // the latest announcement of each participant counts
        p.nodes = static_cast<int>(m->node_entities_info_seq._length);
        p.announced_readers.clear();
        p.announced_writers.clear();
        if (p.nodes > 0) {
          const auto & node = m->node_entities_info_seq._buffer[0];
          p.node_namespace = node.node_namespace;
          p.node_name = node.node_name;
          for (uint32_t r = 0; r < node.reader_gid_seq._length; ++r) {p.announced_readers.insert(gid_of(node.reader_gid_seq._buffer[r].data));}
          for (uint32_t w = 0; w < node.writer_gid_seq._length; ++w) {p.announced_writers.insert(gid_of(node.writer_gid_seq._buffer[w].data));}
        }
      }
      if (k > 0) {dds_return_loan(info_reader, samples, k);}
      n += k;
      if (done(graph)) {break;}
      if (n == 0) {std::this_thread::sleep_for(20ms);}
    }
    return graph;
  }

  int domain_{0};
  std::string dir_, model_;
  std::vector<pid_t> pids_;
  dds_entity_t participant_{0};
};

/// The participant announcing node @p ns / @p name, or null.
const Participant * find(const std::map<Gid, Participant> & graph, const std::string & ns, const std::string & name)
{
  for (const auto & [gid, p] : graph) {
    if (p.nodes == 1 && p.node_name == name && p.node_namespace == ns) {return &p;}
  }
  return nullptr;
}

/// Node @p ns / @p name is there, announcing exactly the endpoints its participant has, and as many as expected.
bool complete(const std::map<Gid, Participant> & graph, const std::string & ns, const std::string & name,
  std::size_t readers, std::size_t writers)
{
  const auto * p = find(graph, ns, name);
  return p && p->readers.size() == readers && p->writers.size() == writers &&
         p->announced_readers == p->readers && p->announced_writers == p->writers;
}

TEST_F(RosGraph, each_executable_announces_its_node_and_exactly_its_endpoints)
{
  start({FABL_INSTALL_ROOT "/fabl_dds_node/bin/fabl_dds_node", "--model", model_,
         "--ros-args", "-r", "__node:=recognizer", "-r", "__ns:=/perception", "-r", "/fabl/skeletons:=/camera/skeletons"});
  start({FABL_INSTALL_ROOT "/fabl_dds_node/bin/fabl_replay", "--loops", "0", "--wait-for-subscribers", "0",
         "--topic", "/camera/skeletons", dir_ + "/s1_a1_e1.txt"});
  start({FABL_INSTALL_ROOT "/fabl_baxter_bridge/bin/fabl_baxter_bridge", "--task", FABL_TASK_FILE});
  // fabl_dds_node: skeletons in; behaviours, statistics and RViz markers out. fabl_replay: skeletons out.
  // fabl_baxter_bridge: behaviours, commands and the robot's joint states in; 4 Baxter command topics and its
  // status out.
  const auto done = [](const std::map<Gid, Participant> & g) {
      return complete(g, "/perception", "recognizer", 1, 3) && complete(g, "/", "fabl_replay", 0, 1) &&
             complete(g, "/", "fabl_baxter_bridge", 3, 5);
    };
  const auto graph = watch(done);
  for (const auto & [gid, p] : graph) {
    SCOPED_TRACE("participant " + hex(gid) + " node '" + p.node_namespace + "' '" + p.node_name + "'");
    std::printf("participant %s: node %s %s, %zu/%zu readers and %zu/%zu writers announced/discovered\n", hex(gid).c_str(),
      p.node_namespace.c_str(), p.node_name.c_str(), p.announced_readers.size(), p.readers.size(),
      p.announced_writers.size(), p.writers.size());
  }
  EXPECT_TRUE(complete(graph, "/perception", "recognizer", 1, 3)) << "fabl_dds_node, renamed by --ros-args";
  EXPECT_TRUE(complete(graph, "/", "fabl_replay", 0, 1)) << "fabl_replay";
  EXPECT_TRUE(complete(graph, "/", "fabl_baxter_bridge", 3, 5)) << "fabl_baxter_bridge";
}

}  // namespace
