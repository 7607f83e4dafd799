// bench_dds secure: the secure chain against the plain one, in one run. Two fabl_dds_node processes on the
// same domain, one under DDS-Security (enclave /fabl/fabl_dds_node of a fresh keystore, Enforce), one
// without; the benchmark writes each frame to both in turn (a secure tracker and observer of its own, and
// a plain participant, which the secure ones ignore) and times skeleton written -> behaviour received.

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unordered_map>

#include "bench_dds_support.hpp"
#include "fabl_dds_node/conversions.hpp"

namespace fabl_dds_bench
{

using namespace std::chrono_literals;

namespace
{

fabl_dds_node::ParticipantOptions secure_options(const std::string & keystore, const char * enclave)
{
  auto o = fabl_dds_node::participant_options_from_environment("bench_dds_secure");
  o.localhost_only = true;
  o.security = true;
  o.security_enforce = true;
  o.keystore = keystore;
  o.enclave = enclave;
  return o;
}

long key(const fabl_idl::msg::SkeletonArray & m) {return m.header().stamp().sec() * 1000000L + m.header().stamp().nanosec() / 1000;}

}  // namespace

int run_secure(const Data & d, int frames, double rate)
{
  use_private_domain(110);
  const auto keystore = std::filesystem::temp_directory_path() / ("bench_dds_keystore_" + std::to_string(::getpid()));
  std::filesystem::remove_all(keystore);
  if (std::system(("bash " FABL_CREATE_KEYSTORE " " + keystore.string() + " > /dev/null").c_str()) != 0) {
    std::fprintf(stderr, "bench_dds secure: scripts/create_keystore.sh failed (openssl?)\n");
    return 1;
  }
  const std::vector<std::string> args{FABL_DDS_NODE_EXECUTABLE, "--model", d.model_path, "-p", "window_frames:=20",
    "-p", "log_behaviors:=none", "-p", "min_score:=-1e9"};
  const pid_t plain = spawn(args);
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", keystore.c_str(), 1);
  const pid_t secure = spawn(args);   // enclave /fabl/fabl_dds_node, its default
  for (const char * v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE"}) {unsetenv(v);}
  int rc = 0;
  {
    const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 10};
    Endpoints e("bench_dds_plain");
    fabl_dds_node::DdsParticipant tracker(secure_options(keystore.string(), "/fabl/tracker"), "bench_dds tracker",
      fabl_dds_node::DdsParticipant::Graph::hidden);
    fabl_dds_node::DdsParticipant observer(secure_options(keystore.string(), "/fabl/observer"), "bench_dds observer",
      fabl_dds_node::DdsParticipant::Graph::hidden);
    Stamps<fabl_idl::msg::Behavior> plain_behaviors, secure_behaviors;
    auto * sk = e.writer("/fabl/skeletons", e.skeletons, kSensorData);
    auto * br = e.reader("/fabl/behaviors", e.behaviors, reliable, &plain_behaviors);
    auto * ssk = &tracker.writer("/fabl/skeletons", e.skeletons, kSensorData);
    auto * sbr = &observer.reader("/fabl/behaviors", e.behaviors, reliable, &secure_behaviors);
    if (!wait_matched(sk, 1, 30s) || !wait_matched(br, 1, 30s) || !wait_matched(ssk, 1, 30s) || !wait_matched(sbr, 1, 30s)) {
      std::fprintf(stderr, "bench_dds secure: endpoints did not match\n");
      rc = 1;
    } else {
      std::this_thread::sleep_for(500ms);
      const auto & seq = d.sequences.front();
      std::unordered_map<long, double> sent_plain, sent_secure;
      const double cpu0 = cpu_seconds(plain), cpu0_secure = cpu_seconds(secure);
      const auto start = Clock::now();
      for (int f = 0; f < frames; ++f) {
        fabl_idl::msg::SkeletonArray m;
        const double stamp = 1000.0 + f / rate;
        m.header().stamp(fabl_dds_node::to_time(stamp));
        m.skeletons().push_back(skeleton(1, stamp, seq.positions.row(f % seq.frames())));
        // Halves of the frame period, the two chains in turn first.
        const auto order = f % 2 == 0 ? std::array<fdds::DataWriter *, 2>{sk, ssk} : std::array<fdds::DataWriter *, 2>{ssk, sk};
        for (int i = 0; i < 2; ++i) {
          std::this_thread::sleep_until(start + std::chrono::duration<double>((f + i / 2.0) / rate));
          const double t = mono_now();
          order[static_cast<std::size_t>(i)]->write(&m);
          (order[static_cast<std::size_t>(i)] == sk ? sent_plain : sent_secure)[key(m)] = t;
        }
      }
      std::this_thread::sleep_for(1s);
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      const double cpu = cpu_seconds(plain) - cpu0, cpu_secure = cpu_seconds(secure) - cpu0_secure;
      std::vector<double> a, b;
      for (const auto & [k, t] : plain_behaviors.received()) {
        if (auto it = sent_plain.find(k); it != sent_plain.end()) {a.push_back(t - it->second);}
      }
      for (const auto & [k, t] : secure_behaviors.received()) {
        if (auto it = sent_secure.find(k); it != sent_secure.end()) {b.push_back(t - it->second);}
      }
      std::printf("frames %d at %.0f Hz, 15 joints, one person; behaviours reliable\n", frames, rate);
      print_latency("plain   skeleton written -> behaviour received (2 hops + recognition):", a);
      print_latency("secure  the same under DDS-Security (authenticated, encrypted):       ", b);
      print_ratio("ratio   secure / plain:", b, a);
      std::printf("cpu     node process, %% of one core over %.1f s: plain %.1f%%, secure %.1f%%\n", seconds,
        100.0 * cpu / seconds, 100.0 * cpu_secure / seconds);
    }
  }
  stop(plain);
  stop(secure);
  std::filesystem::remove_all(keystore);
  return rc;
}

}  // namespace fabl_dds_bench
