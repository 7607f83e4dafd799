#include "bench_dds_support.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_dds_node/conversions.hpp"

extern char ** environ;

namespace fabl_dds_bench
{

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

void stop(pid_t pid)
{
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

bool load_data(Data & d, const std::string & recipe)
{
  const char * env = std::getenv("FABL_DATASETS");
  const std::string dir = std::string(env ? env : FABL_DATASETS_DIR) + "/baxter_fabl";
  if (!std::filesystem::is_directory(dir)) {
    std::printf("bench_dds: skipped: no Baxter data in %s\n", dir.c_str());
    return false;
  }
  const auto layout = fabl_core::load_joint_layout(std::string(FABL_LAYOUTS_DIR) + "/openni15.yaml");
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

}  // namespace fabl_dds_bench
