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
//   bench_dds secure [--frames N] [--rate HZ]   the same path through a node under DDS-Security (a fresh
//       keystore of scripts/create_keystore.sh) and through a plain node, in turn, in one run; their CPU.
//   --recipe default|paper (both roles): the model's recipe, default as `fabl train` (temporal pyramid).
//   bench_dds echo                               (internal) the echo process of `latency`.
//
// Needs the Baxter data (../shared/datasets/baxter_fabl or $FABL_DATASETS/baxter_fabl); skips without it.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "bench_dds_support.hpp"

using namespace fabl_dds_bench;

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
  if (role != "latency" && role != "soak" && role != "in-process" && role != "secure") {
    std::fprintf(stderr,
      "usage: bench_dds latency [--frames N] [--rate HZ] [--reliability reliable|best_effort] [--recipe default|paper]\n"
      "       bench_dds soak [--persons P] [--seconds S] [--recipe default|paper]\n"
      "       bench_dds secure [--frames N] [--rate HZ] [--recipe default|paper]\n"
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
  try {
    if (!load_data(d, recipe)) {return 0;}
  } catch (const std::exception & e) {
    std::fprintf(stderr, "bench_dds: %s\n", e.what());
    return 1;
  }
  std::printf("model: recipe %s, trained on Baxter subject 1\n", recipe.c_str());
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  self[n > 0 ? n : 0] = '\0';
  const int frames = static_cast<int>(arg("--frames", 2000));
  const int rc = role == "latency" ? run_latency(d, frames, arg("--rate", 100), reliability, self) :
    role == "in-process" ? run_in_process(d, frames, arg("--rate", 100), reliability) :
    role == "secure" ? run_secure(d, frames, arg("--rate", 100)) :
    run_soak(d, static_cast<int>(arg("--persons", 100)), static_cast<int>(arg("--seconds", 60)));
  std::remove(d.model_path.c_str());
  return rc;
}
