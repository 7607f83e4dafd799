// bench_dds latency and in-process: skeleton written -> behaviour received, beside the raw hops of the
// same messages, in the same run.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>

#include "bench_dds_support.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/recognizer_node.hpp"

namespace fabl_dds_bench
{

using namespace std::chrono_literals;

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
  auto * w = e.writer("/bench/pong", e.skeletons, raw_qos);
  Echo echo(w);
  e.reader("/bench/ping", e.skeletons, kSensorData, &echo);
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
  e.reader("/bench/composed/behaviors", e.behaviors, behavior_qos, &by_dds);
  e.reader("/bench/floor", e.skeletons, kSensorData, &floor);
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
  auto * w = e.writer("/bench/composed/skeletons", e.skeletons, kSensorData);
  e.reader("/bench/composed/behaviors", e.behaviors, {reliability, "volatile", 10}, &behaviors);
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
  // The node as it ships (recognition on its worker thread) and, on topics of its own, the same node with
  // recognition on Fast DDS's receive thread (processing_thread: listener), the design before the worker.
  const auto node_args = [&](const std::string & design, const std::string & prefix) {
      return std::vector<std::string>{FABL_DDS_NODE_EXECUTABLE, "--model", d.model_path, "-p", "window_frames:=20",
        "-p", "log_behaviors:=none", "-p", "min_score:=-1e9", "-p", "qos.behaviors.reliability:=" + reliability,
        "-p", "processing_thread:=" + design, "-p", "skeleton_topic:=" + prefix + "/skeletons",
        "-p", "behavior_topic:=" + prefix + "/behaviors", "-p", "statistics_topic:=" + prefix + "/statistics",
        "--ros-args", "-r", "__node:=fabl_dds_node_" + design};
    };
  const pid_t node = spawn(node_args("worker", "/fabl"));
  const pid_t node_listener = spawn(node_args("listener", "/bench/listener"));
  sockaddr_in socket_address{};
  const int socket_fd = loopback_socket(socket_address);
  const pid_t echo = spawn({self, "echo", reliability, std::to_string(ntohs(socket_address.sin_port))});
  const pid_t host = spawn({self, "host", d.model_path, reliability});
  {
    Endpoints e("bench_dds_latency");
    auto * sk = e.writer("/fabl/skeletons", e.skeletons, kSensorData);
    auto * sk_listener = e.writer("/bench/listener/skeletons", e.skeletons, kSensorData);
    auto * ping = e.writer("/bench/ping", e.skeletons, kSensorData);
    auto * composed = e.writer("/bench/composed/skeletons", e.skeletons, kSensorData);
    auto * floor = e.writer("/bench/floor", e.skeletons, kSensorData);
    Stamps<fabl_idl::msg::Behavior> behaviors;
    Stamps<fabl_idl::msg::SkeletonArray> pongs;
    Stamps<fabl_idl::msg::Behavior> behaviors_listener;
    auto * br = e.reader("/fabl/behaviors", e.behaviors, raw_qos, &behaviors);
    auto * br_listener = e.reader("/bench/listener/behaviors", e.behaviors, raw_qos, &behaviors_listener);
    auto * pr = e.reader("/bench/pong", e.skeletons, raw_qos, &pongs);
    if (!wait_matched(sk, 1, 20s) || !wait_matched(ping, 1, 20s) || !wait_matched(br, 1, 20s) ||
      !wait_matched(pr, 1, 20s) || !wait_matched(composed, 1, 20s) || !wait_matched(floor, 1, 20s) ||
      !wait_matched(sk_listener, 1, 20s) || !wait_matched(br_listener, 1, 20s))
    {
      std::fprintf(stderr, "bench_dds: endpoints did not match\n");
      stop(node);
      stop(node_listener);
      stop(echo);
      stop(host);
      return 1;
    }
    std::this_thread::sleep_for(500ms);   // let discovery settle on both sides
    std::unordered_map<long, double> sent_fabl, sent_listener, sent_raw;
    const auto & seq = d.sequences.front();
    const double cpu0 = cpu_seconds(node), cpu0_listener = cpu_seconds(node_listener);
    const auto start = Clock::now();
    // Each frame period is cut in five: each path sends in its own fifth, so that no path's hops compete
    // with another's for the two cores (written back to back, each inflated the other's figures).
    const auto at = [&](int f, int fifth) {return start + std::chrono::duration<double>((f + fifth / 5.0) / rate);};
    for (int f = 0; f < frames; ++f) {
      // The same message on every path; all but the fabl path carry their send time as the stamp.
      fabl_idl::msg::SkeletonArray m;
      const double stamp = 1000.0 + f / rate;   // at the send rate: stamps keep pace with the receive clock
      m.header().stamp(fabl_dds_node::to_time(stamp));
      m.skeletons().push_back(skeleton(1, stamp, seq.positions.row(f % seq.frames())));
      // Fifths 0 and 1: the two designs, in turn first and second (the same stamp: each node has its own
      // topics). 2: the raw round trip. 3 and 4: the composed path and its floor, also in turn, since
      // whichever comes second finds its process woken a fifth before by the other.
      const auto designs = f % 2 == 0 ? std::array<fdds::DataWriter *, 2>{sk, sk_listener} :
        std::array<fdds::DataWriter *, 2>{sk_listener, sk};
      for (int i = 0; i < 2; ++i) {
        std::this_thread::sleep_until(at(f, i));
        const double t = mono_now();
        designs[static_cast<std::size_t>(i)]->write(&m);
        (designs[static_cast<std::size_t>(i)] == sk ? sent_fabl : sent_listener)[stamp_key(stamp)] = t;
      }
      std::this_thread::sleep_until(at(f, 2));
      const double t_raw = mono_now();
      m.header().stamp(fabl_dds_node::to_time(t_raw));
      m.skeletons()[0].header().stamp(fabl_dds_node::to_time(t_raw));
      ping->write(&m);
      sent_raw[stamp_key(t_raw)] = t_raw;
      const auto turn = f % 2 == 0 ? std::array<fdds::DataWriter *, 2>{composed, floor} : std::array<fdds::DataWriter *, 2>{floor, composed};
      for (int i = 0; i < 2; ++i) {
        std::this_thread::sleep_until(at(f, 3 + i));
        const double t = mono_now();
        m.header().stamp(fabl_dds_node::to_time(t));
        m.skeletons()[0].header().stamp(fabl_dds_node::to_time(t));
        turn[static_cast<std::size_t>(i)]->write(&m);
      }
    }
    std::this_thread::sleep_for(1s);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const double cpu = cpu_seconds(node) - cpu0, cpu_listener = cpu_seconds(node_listener) - cpu0_listener;
    std::vector<double> fabl, fabl_listener, raw;
    for (const auto & [k, t] : behaviors.received()) {
      if (auto it = sent_fabl.find(k); it != sent_fabl.end()) {fabl.push_back(t - it->second);}
    }
    for (const auto & [k, t] : behaviors_listener.received()) {
      if (auto it = sent_listener.find(k); it != sent_listener.end()) {fabl_listener.push_back(t - it->second);}
    }
    for (const auto & [k, t] : pongs.received()) {
      if (auto it = sent_raw.find(k); it != sent_raw.end()) {raw.push_back(t - it->second);}
    }
    std::printf("frames %d at %.0f Hz, 15 joints, one person; behaviours and raw path %s\n", frames, rate,
      reliability.c_str());
    print_latency("fabl   skeleton written -> behaviour received (2 hops + recognition):", fabl);
    print_latency("raw    same message, echo round trip (2 hops):                        ", raw);
    print_ratio("ratio  fabl / raw round trip:", fabl, raw);
    print_latency("fabl   the same, recognition on Fast DDS's listener thread (processing_thread: listener):",
      fabl_listener);
    print_ratio("ratio  worker / listener design:", fabl, fabl_listener);
    std::printf("cpu    node process, %% of one core over %.1f s: worker %.1f%%, listener %.1f%%\n", seconds,
      100.0 * cpu / seconds, 100.0 * cpu_listener / seconds);
    std::fflush(stdout);
  }
  stop(node);
  stop(node_listener);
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

}  // namespace fabl_dds_bench
