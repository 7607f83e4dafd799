// DDS benchmarks of fabl_dds_node across processes on loopback (ROS_LOCALHOST_ONLY=1 is forced).
//
//   bench_dds latency [--frames N] [--rate HZ] [--reliability reliable|best_effort]
//       skeleton written -> behaviour received through a fabl_dds_node process, beside the raw Fast DDS
//       round trip of the same message through an echo process and its one-way latency, and beside a
//       plain UDP datagram of the same size through the same echo process (the operating system's floor),
//       all in the same run. Each raw hop has the QoS of the fabl hop it mirrors: skeletons best effort
//       (ROS 2's sensor-data profile), so the one-way figure is the floor of the first hop; behaviours and
//       the echo's reply --reliability (default reliable, ROS 2's default). In the same run the composed
//       path: a host process runs the recogniser and takes its behaviours by its behaviour sink (one hop),
//       beside the raw one-way hop of the same message into that process (they take turns).
//   bench_dds in-process [--frames N] [--rate HZ] [--reliability ...]   writer, recogniser and reader in one
//       process, no transport.
//   bench_dds soak [--persons P] [--seconds S]   P persons x 30 Hz through fabl_dds_node: behaviours
//       lost, the node's memory over time and its CPU use.
//   --recipe default|paper (both roles): the model's recipe, default as `fabl train` (temporal pyramid).
//   bench_dds echo                               (internal) the echo process of `latency`.
//
// Needs the Baxter data (../shared/datasets/baxter_fabl or $FABL_DATASETS/baxter_fabl); skips without it.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

extern char ** environ;

namespace
{

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double mono_now()
{
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);   // shared by all processes on the machine: one-way latency
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty()) {return 0.0;}
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

/// A domain of this run's own (@p base + pid % 40; children inherit it) on 127.0.0.1 only.
void use_private_domain(int base)
{
  setenv("ROS_DOMAIN_ID", std::to_string(base + ::getpid() % 40).c_str(), 1);
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
}

/// One latency line: "<what>  p50 ... us  p99 ... us  (n samples)".
void print_latency(const std::string & what, const std::vector<double> & v)
{
  std::printf("%s p50 %7.1f us  p99 %7.1f us  (%zu samples)\n", what.c_str(), 1e6 * percentile(v, 0.5),
    1e6 * percentile(v, 0.99), v.size());
}

/// The ratio line of two latency samples, at p50 and p99.
void print_ratio(const char * what, const std::vector<double> & a, const std::vector<double> & b)
{
  std::printf("%s p50 %.2f  p99 %.2f\n", what, percentile(a, 0.5) / percentile(b, 0.5),
    percentile(a, 0.99) / percentile(b, 0.99));
}

/// A participant with the writers and readers a benchmark role needs.
struct Endpoints
{
  fdds::DomainParticipant * participant{nullptr};
  fdds::Publisher * pub{nullptr};
  fdds::Subscriber * sub{nullptr};
  fdds::TypeSupport skeletons{new fabl_idl::msg::SkeletonArrayPubSubType()};
  fdds::TypeSupport behaviors{new fabl_idl::msg::BehaviorPubSubType()};
  std::map<std::string, fdds::Topic *> topics;

  explicit Endpoints(const char * name)
  {
    auto o = fabl_dds_node::participant_options_from_environment(name);
    o.localhost_only = true;
    participant = fabl_dds_node::create_participant(o);
    skeletons.register_type(participant);
    behaviors.register_type(participant);
    pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Endpoints()
  {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  fdds::Topic * topic(const std::string & name, const fdds::TypeSupport & t)
  {
    auto & topic = topics[name];
    if (!topic) {topic = participant->create_topic(name, t.get_type_name(), fdds::TOPIC_QOS_DEFAULT);}
    return topic;
  }
  fdds::DataWriter * writer(const std::string & name, const fdds::TypeSupport & t, const fabl_dds_node::TopicQos & q)
  {
    return pub->create_datawriter(topic(name, t), fabl_dds_node::writer_qos(*pub, q));
  }
  fdds::DataReader * reader(const std::string & name, const fdds::TypeSupport & t, const fabl_dds_node::TopicQos & q,
    fdds::DataReaderListener * l)
  {
    return sub->create_datareader(topic(name, t), fabl_dds_node::reader_qos(*sub, q), l);
  }
};

const fabl_dds_node::TopicQos kSensorData{"best_effort", "volatile", 5};

bool wait_matched(fdds::DataWriter * w, int n, std::chrono::seconds timeout)
{
  const auto end = Clock::now() + timeout;
  fdds::PublicationMatchedStatus s;
  while (Clock::now() < end) {
    w->get_publication_matched_status(s);
    if (s.current_count >= n) {return true;}
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool wait_matched(fdds::DataReader * r, int n, std::chrono::seconds timeout)
{
  const auto end = Clock::now() + timeout;
  fdds::SubscriptionMatchedStatus s;
  while (Clock::now() < end) {
    r->get_subscription_matched_status(s);
    if (s.current_count >= n) {return true;}
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

pid_t spawn(const std::vector<std::string> & args)
{
  std::vector<char *> argv;
  std::vector<std::string> a = args;
  for (auto & s : a) {argv.push_back(s.data());}
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "bench_dds: cannot start %s\n", argv[0]);
    std::exit(1);
  }
  return pid;
}

void stop(pid_t pid)
{
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

/// Baxter recordings of subject 2 and a model trained on subject 1, written to a temporary file.
struct Data
{
  std::vector<fabl_core::SkeletonSequence> sequences;
  std::string model_path;
};

bool load_data(Data & d, const std::string & recipe)
{
  const char * env = std::getenv("FABL_DATASETS");
  const std::string dir = std::string(env ? env : FABL_DATASETS_DIR) + "/baxter_fabl";
  if (!std::filesystem::is_directory(dir)) {
    std::printf("bench_dds: skipped: no Baxter data in %s\n", dir.c_str());
    return false;
  }
  const auto layout = fabl_core::load_joint_layout(std::string(FABL_CONFIG_DIR) + "/layouts/openni15.yaml");
  const auto ds = fabl_core::read_baxter_dataset(dir, layout);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {
    if (s.subject == 1) {train.push_back(&s);} else {d.sequences.push_back(s.skeleton);}
  }
  d.model_path = "/tmp/bench_dds_model_" + std::to_string(::getpid()) + ".yaml";
  fabl_core::TrainingOptions options;   // the authors' histograms ("paper")
  if (recipe == "default") {            // as `fabl train` by default: temporal pyramid, standardised
    options.kind = fabl_core::FeatureKind::pyramid;
    options.recipe.name = "pyramid";
    options.standardize = true;
  }
  fabl_core::save_model(fabl_core::train_model(train, layout, ds.class_names, options), d.model_path);
  return true;
}

fabl_idl::msg::Skeleton skeleton(std::uint32_t person, double stamp, const Eigen::RowVectorXd & x)
{
  fabl_idl::msg::Skeleton s;
  s.person_id(person);
  s.header().stamp(fabl_dds_node::to_time(stamp));
  s.layout("openni15");
  s.positions().assign(x.data(), x.data() + x.size());
  return s;
}

// ---------------------------------------------------------------------------------------------- echo
class Echo : public fdds::DataReaderListener
{
public:
  explicit Echo(fdds::DataWriter * w) : w_(w) {}
  void on_data_available(fdds::DataReader * r) override
  {
    fdds::SampleInfo info;
    while (r->take_next_sample(&m_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {continue;}
      one_way.push_back(mono_now() - fabl_dds_node::to_seconds(m_.header().stamp()));
      w_->write(&m_);
    }
  }
  std::vector<double> one_way;

private:
  fdds::DataWriter * w_;
  fabl_idl::msg::SkeletonArray m_;
};

/// The size of the UDP datagram that carries one skeleton message over RTPS (measured with strace): the
/// socket floor is measured with datagrams of the same size.
constexpr std::size_t kDatagramBytes = 564;

/// A UDP socket bound to 127.0.0.1 on an ephemeral port; -1 on failure.
int loopback_socket(sockaddr_in & address)
{
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {return -1;}
  address = sockaddr_in{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t len = sizeof(address);
  if (::bind(fd, reinterpret_cast<sockaddr *>(&address), sizeof(address)) != 0 ||
    ::getsockname(fd, reinterpret_cast<sockaddr *>(&address), &len) != 0)
  {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Echoes datagrams to @p peer_port on 127.0.0.1 and records their one-way latency (the sender's
/// CLOCK_MONOTONIC is in the first 8 bytes). The first datagram tells the peer where to send.
void socket_echo(int peer_port, std::vector<double> & one_way, std::atomic<bool> & running)
{
  sockaddr_in self{}, peer{};
  const int fd = loopback_socket(self);
  if (fd < 0) {return;}
  peer.sin_family = AF_INET;
  peer.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  peer.sin_port = htons(static_cast<std::uint16_t>(peer_port));
  timeval timeout{0, 200000};   // wake up now and then to see whether to stop
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  char buffer[kDatagramBytes] = {};
  ::sendto(fd, buffer, 1, 0, reinterpret_cast<sockaddr *>(&peer), sizeof(peer));
  while (running) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n < 8) {continue;}
    double sent;
    std::memcpy(&sent, buffer, sizeof(sent));
    one_way.push_back(mono_now() - sent);
    ::sendto(fd, buffer, static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr *>(&peer), sizeof(peer));
  }
  ::close(fd);
}

int run_echo(const fabl_dds_node::TopicQos & raw_qos, int socket_peer_port)
{
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &s, nullptr);   // before Fast DDS's threads exist: only sigwait() sees it
  Endpoints e("bench_dds_echo");
  // Each hop with the QoS of the fabl path's hop: in as skeletons (sensor data), out as behaviours.
  auto * w = e.writer("rt/bench/pong", e.skeletons, raw_qos);
  Echo echo(w);
  e.reader("rt/bench/ping", e.skeletons, kSensorData, &echo);
  std::vector<double> socket_one_way;
  std::atomic<bool> running{true};
  std::thread udp(socket_echo, socket_peer_port, std::ref(socket_one_way), std::ref(running));
  int sig = 0;
  sigwait(&s, &sig);
  running = false;
  udp.join();
  print_latency("raw    one-way (echo process, shared monotonic clock):                ", echo.one_way);
  print_latency("socket UDP datagram of " + std::to_string(kDatagramBytes) + " bytes, one-way (no DDS):                    ",
    socket_one_way);
  std::fflush(stdout);
  return 0;
}

// ---------------------------------------------------------------------------------------------- host
/// Records the one-way latency of every sample: its arrival on the shared monotonic clock minus the
/// header stamp, which the writer set to its send time (a behaviour carries its skeleton's stamp).
template<typename Msg>
class OneWay : public fdds::DataReaderListener
{
public:
  void on_data_available(fdds::DataReader * r) override
  {
    fdds::SampleInfo info;
    while (r->take_next_sample(&m_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {record(m_);}
    }
  }
  /// Also the behaviour sink of a recogniser in this process.
  void record(const Msg & m)
  {
    const double latency = mono_now() - fabl_dds_node::to_seconds(m.header().stamp());
    std::lock_guard<std::mutex> l(mutex_);
    samples_.push_back(latency);
  }
  std::vector<double> samples()
  {
    std::lock_guard<std::mutex> l(mutex_);
    return samples_;
  }

private:
  Msg m_;
  std::mutex mutex_;
  std::vector<double> samples_;
};

/// The recogniser as a library, on the composed path's topics, configured as the fabl path's node.
std::unique_ptr<fabl_dds_node::RecognizerNode> composed_node(const std::string & model_path, const std::string & reliability)
{
  fabl_dds_node::NodeConfig config;
  config.model = model_path;
  config.skeleton_topic = "/bench/composed/skeletons";
  config.behavior_topic = "/bench/composed/behaviors";
  config.statistics_topic = "/bench/composed/statistics";
  config.log_behaviors = "none";
  config.streaming.window_frames = 20;
  config.streaming.min_score = -1e9;
  config.behavior_qos.reliability = reliability;
  config.validate();
  auto participant = fabl_dds_node::participant_options_from_environment("bench_dds_composed_node");
  participant.localhost_only = true;
  return std::make_unique<fabl_dds_node::RecognizerNode>(config,
    std::make_shared<const fabl_core::FablModel>(fabl_core::load_model(model_path)), participant);
}

/// The composed path: the recogniser (RecognizerNode, as a library) runs in the process that consumes its
/// behaviours, one transport hop from the skeleton writer. The consumer takes them from the recogniser's
/// behaviour sink, as fabl_baxter_bridge --recognizer does; beside it, a reader of the published behaviours
/// in the same process (Fast DDS's intra-process delivery), and the raw one-way hop of the same message.
int run_host(const std::string & model_path, const std::string & reliability)
{
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &s, nullptr);   // before Fast DDS's threads exist: only sigwait() sees it
  OneWay<fabl_idl::msg::Behavior> composed, by_dds;
  OneWay<fabl_idl::msg::SkeletonArray> floor;
  const auto node = composed_node(model_path, reliability);
  node->set_behavior_sink([&composed](const fabl_idl::msg::Behavior & b) {composed.record(b);});
  const fabl_dds_node::TopicQos behavior_qos{reliability, "volatile", 10};
  Endpoints e("bench_dds_host");
  e.reader("rt/bench/composed/behaviors", e.behaviors, behavior_qos, &by_dds);
  e.reader("rt/bench/floor", e.skeletons, kSensorData, &floor);
  int sig = 0;
  sigwait(&s, &sig);
  node->set_behavior_sink(nullptr);
  const auto c = composed.samples(), d = by_dds.samples(), f = floor.samples();
  print_latency("composed  skeleton written -> behaviour received in the recogniser's process (1 hop + recognition\n"
    "          + behaviour sink, as fabl_baxter_bridge --recognizer): ", c);
  print_latency("          the same behaviours by a DDS reader in that process (intra-process delivery, " + reliability +
    "):\n                                                                 ", d);
  print_latency("floor     raw one-way of the same message into the same process: ", f);
  print_ratio("ratio     composed / floor:", c, f);
  std::fflush(stdout);
  return 0;
}

/// The node's own cost: skeleton writer, recogniser and behaviour reader all in this process, every hop by
/// intra-process delivery (no transport).
int run_in_process(const Data & d, int frames, double rate, const std::string & reliability)
{
  use_private_domain(150);
  OneWay<fabl_idl::msg::Behavior> behaviors, sunk;
  const auto node = composed_node(d.model_path, reliability);
  node->set_behavior_sink([&sunk](const fabl_idl::msg::Behavior & b) {sunk.record(b);});
  Endpoints e("bench_dds_in_process");
  auto * w = e.writer("rt/bench/composed/skeletons", e.skeletons, kSensorData);
  e.reader("rt/bench/composed/behaviors", e.behaviors, {reliability, "volatile", 10}, &behaviors);
  if (!wait_matched(w, 1, 20s)) {
    std::fprintf(stderr, "bench_dds: endpoints did not match\n");
    return 1;
  }
  std::this_thread::sleep_for(500ms);
  const auto & seq = d.sequences.front();
  const auto start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    std::this_thread::sleep_until(start + std::chrono::duration<double>(f / rate));
    fabl_idl::msg::SkeletonArray m;
    const double t = mono_now();
    m.header().stamp(fabl_dds_node::to_time(t));
    m.skeletons().push_back(skeleton(1, t, seq.positions.row(f % seq.frames())));
    w->write(&m);
  }
  std::this_thread::sleep_for(500ms);
  node->set_behavior_sink(nullptr);
  print_latency("in-process  skeleton written -> behaviour received, one process (intra-process delivery both ways,\n"
    "            behaviours " + reliability + "):                                ", behaviors.samples());
  print_latency("            skeleton written -> behaviour sink called:           ", sunk.samples());
  return 0;
}

// ------------------------------------------------------------------------------------------- latency
template<typename Msg>
class Stamps : public fdds::DataReaderListener
{
public:
  void on_data_available(fdds::DataReader * r) override
  {
    Msg m;
    fdds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {continue;}
      const double now = mono_now();
      std::lock_guard<std::mutex> l(mutex_);
      received_[key(m)] = now;
      ++count_;
    }
  }
  std::unordered_map<long, double> received()
  {
    std::lock_guard<std::mutex> l(mutex_);
    return received_;
  }
  long count() const {return count_;}

private:
  static long key(const Msg & m) {return m.header().stamp().sec() * 1000000L + m.header().stamp().nanosec() / 1000;}
  std::mutex mutex_;
  std::unordered_map<long, double> received_;
  std::atomic<long> count_{0};
};

long stamp_key(double stamp)
{
  const auto t = fabl_dds_node::to_time(stamp);
  return t.sec() * 1000000L + t.nanosec() / 1000;
}

/// Round trips of plain UDP datagrams through the echo process, at @p rate; empty if sockets fail.
std::vector<double> socket_round_trips(int fd, int frames, double rate)
{
  std::vector<double> rtt;
  char buffer[kDatagramBytes] = {};
  sockaddr_in echo{};
  socklen_t len = sizeof(echo);
  timeval timeout{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  if (::recvfrom(fd, buffer, sizeof(buffer), 0, reinterpret_cast<sockaddr *>(&echo), &len) < 0) {return rtt;}   // its hello
  const auto start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    std::this_thread::sleep_until(start + std::chrono::duration<double>(f / rate));
    const double t = mono_now();
    std::memcpy(buffer, &t, sizeof(t));
    ::sendto(fd, buffer, sizeof(buffer), 0, reinterpret_cast<sockaddr *>(&echo), sizeof(echo));
    if (::recv(fd, buffer, sizeof(buffer), 0) > 0) {rtt.push_back(mono_now() - t);}
  }
  return rtt;
}

int run_latency(const Data & d, int frames, double rate, const std::string & reliability, const char * self)
{
  const fabl_dds_node::TopicQos raw_qos{reliability, "volatile", 10};
  use_private_domain(150);
  const pid_t node = spawn({FABL_DDS_NODE_EXECUTABLE, "--model", d.model_path, "-p", "window_frames:=20",
      "-p", "log_behaviors:=none", "-p", "min_score:=-1e9", "-p", "qos.behaviors.reliability:=" + reliability});
  sockaddr_in socket_address{};
  const int socket_fd = loopback_socket(socket_address);
  const pid_t echo = spawn({self, "echo", reliability, std::to_string(ntohs(socket_address.sin_port))});
  const pid_t host = spawn({self, "host", d.model_path, reliability});
  {
    Endpoints e("bench_dds_latency");
    auto * sk = e.writer("rt/fabl/skeletons", e.skeletons, kSensorData);
    auto * ping = e.writer("rt/bench/ping", e.skeletons, kSensorData);
    auto * composed = e.writer("rt/bench/composed/skeletons", e.skeletons, kSensorData);
    auto * floor = e.writer("rt/bench/floor", e.skeletons, kSensorData);
    Stamps<fabl_idl::msg::Behavior> behaviors;
    Stamps<fabl_idl::msg::SkeletonArray> pongs;
    auto * br = e.reader("rt/fabl/behaviors", e.behaviors, raw_qos, &behaviors);
    auto * pr = e.reader("rt/bench/pong", e.skeletons, raw_qos, &pongs);
    if (!wait_matched(sk, 1, 20s) || !wait_matched(ping, 1, 20s) || !wait_matched(br, 1, 20s) ||
      !wait_matched(pr, 1, 20s) || !wait_matched(composed, 1, 20s) || !wait_matched(floor, 1, 20s))
    {
      std::fprintf(stderr, "bench_dds: endpoints did not match\n");
      stop(node);
      stop(echo);
      stop(host);
      return 1;
    }
    std::this_thread::sleep_for(500ms);   // let discovery settle on both sides
    std::unordered_map<long, double> sent_fabl, sent_raw;
    const auto & seq = d.sequences.front();
    const auto start = Clock::now();
    // Each frame period is cut in four: each path sends in its own quarter, so that no path's hops
    // compete with another's for the two cores (written back to back, each inflated the other's figures).
    const auto at = [&](int f, int quarter) {return start + std::chrono::duration<double>((f + quarter / 4.0) / rate);};
    for (int f = 0; f < frames; ++f) {
      // The same message on every path; all but the fabl path carry their send time as the stamp.
      fabl_idl::msg::SkeletonArray m;
      const double stamp = 1000.0 + f / 30.0;
      m.header().stamp(fabl_dds_node::to_time(stamp));
      m.skeletons().push_back(skeleton(1, stamp, seq.positions.row(f % seq.frames())));
      std::this_thread::sleep_until(at(f, 0));
      const double t_fabl = mono_now();
      sk->write(&m);
      sent_fabl[stamp_key(stamp)] = t_fabl;
      std::this_thread::sleep_until(at(f, 1));
      const double t_raw = mono_now();
      m.header().stamp(fabl_dds_node::to_time(t_raw));
      m.skeletons()[0].header().stamp(fabl_dds_node::to_time(t_raw));
      ping->write(&m);
      sent_raw[stamp_key(t_raw)] = t_raw;
      // The composed path and its floor (the host measures one-way), in turn first and second: whichever
      // comes second finds the host process woken 2.5 ms (at 100 Hz) before by the other, so a fixed order
      // would favour one of them.
      int quarter = 2;
      const auto turn = f % 2 == 0 ? std::array<fdds::DataWriter *, 2>{composed, floor} : std::array<fdds::DataWriter *, 2>{floor, composed};
      for (auto * w : turn) {
        std::this_thread::sleep_until(at(f, quarter++));
        const double t = mono_now();
        m.header().stamp(fabl_dds_node::to_time(t));
        m.skeletons()[0].header().stamp(fabl_dds_node::to_time(t));
        w->write(&m);
      }
    }
    std::this_thread::sleep_for(1s);
    std::vector<double> fabl, raw;
    for (const auto & [k, t] : behaviors.received()) {
      if (auto it = sent_fabl.find(k); it != sent_fabl.end()) {fabl.push_back(t - it->second);}
    }
    for (const auto & [k, t] : pongs.received()) {
      if (auto it = sent_raw.find(k); it != sent_raw.end()) {raw.push_back(t - it->second);}
    }
    std::printf("frames %d at %.0f Hz, 15 joints, one person; behaviours and raw path %s\n", frames, rate,
      reliability.c_str());
    print_latency("fabl   skeleton written -> behaviour received (2 hops + recognition):", fabl);
    print_latency("raw    same message, echo round trip (2 hops):                        ", raw);
    print_ratio("ratio  fabl / raw round trip:", fabl, raw);
    std::fflush(stdout);
  }
  stop(node);
  if (socket_fd >= 0) {
    const auto rtt = socket_round_trips(socket_fd, frames, rate);
    print_latency("socket UDP datagram of " + std::to_string(kDatagramBytes) + " bytes, echo round trip (no DDS):             ",
      rtt);
    ::close(socket_fd);
  }
  std::fflush(stdout);
  stop(echo);   // prints the one-way figures it recorded
  stop(host);   // prints the composed path and its floor
  return 0;
}

// ---------------------------------------------------------------------------------------------- soak
long rss_kib(pid_t pid)
{
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line); ) {
    if (line.rfind("VmRSS:", 0) == 0) {return std::stol(line.substr(6));}
  }
  return -1;
}

double cpu_seconds(pid_t pid)
{
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s;
  std::getline(in, s);
  std::istringstream ss(s.substr(s.rfind(')') + 2));
  std::vector<std::string> f;
  for (std::string t; ss >> t; ) {f.push_back(t);}
  return (std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));   // utime + stime
}

int run_soak(const Data & d, int persons, int seconds)
{
  use_private_domain(190);
  const int window = 45;
  const pid_t node = spawn({FABL_DDS_NODE_EXECUTABLE, "--model", d.model_path, "-p", "log_behaviors:=none",
      "-p", "min_score:=-1e9", "-p", "window_frames:=" + std::to_string(window), "-p", "person_timeout:=5"});
  Endpoints e("bench_dds_soak");
  auto * sk = e.writer("rt/fabl/skeletons", e.skeletons, {"reliable", "volatile", 100});
  Stamps<fabl_idl::msg::Behavior> behaviors;
  auto * br = e.reader("rt/fabl/behaviors", e.behaviors, {"reliable", "volatile", 10000}, &behaviors);
  if (!wait_matched(sk, 1, 20s) || !wait_matched(br, 1, 20s)) {
    std::fprintf(stderr, "bench_dds: endpoints did not match\n");
    stop(node);
    return 1;
  }
  std::this_thread::sleep_for(500ms);
  const int frames = 30 * seconds;
  const auto start = Clock::now();
  const double cpu0 = cpu_seconds(node);
  std::vector<std::pair<int, long>> memory;
  for (int f = 0; f < frames; ++f) {
    std::this_thread::sleep_until(start + std::chrono::duration<double>(f / 30.0));
    fabl_idl::msg::SkeletonArray m;
    const double stamp = 1000.0 + f / 30.0;
    m.header().stamp(fabl_dds_node::to_time(stamp));
    for (int p = 0; p < persons; ++p) {
      // Each person walks through the recordings from its own starting point.
      const auto & seq = d.sequences[static_cast<std::size_t>(p) % d.sequences.size()];
      m.skeletons().push_back(skeleton(static_cast<std::uint32_t>(p + 1), stamp, seq.positions.row((f + 7 * p) % seq.frames())));
    }
    sk->write(&m);
    if (f % (30 * 5) == 0) {memory.emplace_back(f / 30, rss_kib(node));}
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double cpu = cpu_seconds(node) - cpu0;
  const long expected = static_cast<long>(persons) * (frames - window + 1);
  const auto wait_end = Clock::now() + 10s;
  while (behaviors.count() < expected && Clock::now() < wait_end) {std::this_thread::sleep_for(50ms);}
  memory.emplace_back(seconds, rss_kib(node));
  std::printf("%d persons x 30 Hz for %d s (%d skeletons/s, %.1f s wall)\n", persons, seconds, 30 * persons, elapsed);
  std::printf("behaviours expected %ld, received %ld, lost %ld\n", expected, behaviors.count(), expected - behaviors.count());
  std::printf("node CPU %.1f %% of one core\n", 100.0 * cpu / elapsed);
  std::printf("node RSS (KiB) by second:");
  for (const auto & [s, kib] : memory) {std::printf(" %d:%ld", s, kib);}
  std::printf("\n");
  std::fflush(stdout);
  stop(node);
  return expected == behaviors.count() ? 0 : 2;
}

}  // namespace

int main(int argc, char ** argv)
{
  const std::string role = argc > 1 ? argv[1] : "";
  auto arg = [&](const char * name, double fallback) {
      for (int i = 2; i + 1 < argc; ++i) {
        if (std::string(argv[i]) == name) {return std::stod(argv[i + 1]);}
      }
      return fallback;
    };
  auto text = [&](const char * name, const char * fallback) {
      for (int i = 2; i + 1 < argc; ++i) {
        if (std::string(argv[i]) == name) {return std::string(argv[i + 1]);}
      }
      return std::string(fallback);
    };
  if (role == "echo") {
    if (argc < 4) {return 1;}
    return run_echo({argv[2], "volatile", 10}, std::atoi(argv[3]));
  }
  if (role == "host") {
    if (argc < 4) {return 1;}
    try {
      return run_host(argv[2], argv[3]);
    } catch (const std::exception & e) {
      std::fprintf(stderr, "bench_dds host: %s\n", e.what());
      return 1;
    }
  }
  if (role != "latency" && role != "soak" && role != "in-process") {
    std::fprintf(stderr,
      "usage: bench_dds latency [--frames N] [--rate HZ] [--reliability reliable|best_effort] [--recipe default|paper]\n"
      "       bench_dds soak [--persons P] [--seconds S] [--recipe default|paper]\n"
      "       bench_dds in-process [--frames N] [--rate HZ] [--reliability reliable|best_effort] [--recipe default|paper]\n");
    return 1;
  }
  const std::string reliability = text("--reliability", "reliable");
  if (reliability != "reliable" && reliability != "best_effort") {
    std::fprintf(stderr, "bench_dds: --reliability '%s': expected reliable or best_effort\n", reliability.c_str());
    return 1;
  }
  const std::string recipe = text("--recipe", "default");
  if (recipe != "default" && recipe != "paper") {
    std::fprintf(stderr, "bench_dds: --recipe '%s': expected default or paper\n", recipe.c_str());
    return 1;
  }
  Data d;
  if (!load_data(d, recipe)) {return 0;}
  std::printf("model: recipe %s, trained on Baxter subject 1\n", recipe.c_str());
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  self[n > 0 ? n : 0] = '\0';
  const int frames = static_cast<int>(arg("--frames", 2000));
  const int rc = role == "latency" ? run_latency(d, frames, arg("--rate", 100), reliability, self) :
    role == "in-process" ? run_in_process(d, frames, arg("--rate", 100), reliability) :
    run_soak(d, static_cast<int>(arg("--persons", 100)), static_cast<int>(arg("--seconds", 60)));
  std::remove(d.model_path.c_str());
  return rc;
}
