// bench_dds soak: many persons at 30 Hz through a fabl_dds_node process; behaviours lost, memory, CPU.

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "bench_dds_support.hpp"
#include "fabl_dds_node/conversions.hpp"

namespace fabl_dds_bench
{

using namespace std::chrono_literals;

int run_soak(const Data & d, int persons, int seconds)
{
  use_private_domain(190);
  const int window = 45;
  const pid_t node = spawn({FABL_DDS_NODE_EXECUTABLE, "--model", d.model_path, "-p", "log_behaviors:=none",
      "-p", "min_score:=-1e9", "-p", "window_frames:=" + std::to_string(window), "-p", "person_timeout:=5"});
  Endpoints e("bench_dds_soak");
  auto * sk = e.writer("/fabl/skeletons", e.skeletons, {"reliable", "volatile", 100});
  Stamps<fabl_idl::msg::Behavior> behaviors;
  auto * br = e.reader("/fabl/behaviors", e.behaviors, {"reliable", "volatile", 10000}, &behaviors);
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

}  // namespace fabl_dds_bench
