#pragma once
// Shared by bench_dds's modes: clocks and percentiles, the benchmark's participant, its processes, the
// Baxter data and model it runs on.

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "fabl_core/skeleton/skeleton_sequence.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

namespace fabl_dds_bench
{

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

/// CLOCK_MONOTONIC in seconds: shared by all processes on the machine, so one-way latencies can be taken.
double mono_now();
double percentile(std::vector<double> v, double p);
/// A domain of this run's own (@p base + pid % 40; children inherit it) on 127.0.0.1 only.
void use_private_domain(int base);
/// One latency line: "<what>  p50 ... us  p99 ... us  (n samples)".
void print_latency(const std::string & what, const std::vector<double> & v);
/// The ratio line of two latency samples, at p50 and p99.
void print_ratio(const char * what, const std::vector<double> & a, const std::vector<double> & b);
bool wait_matched(fdds::DataWriter * w, int n, std::chrono::seconds timeout);
bool wait_matched(fdds::DataReader * r, int n, std::chrono::seconds timeout);
/// Starts @p args[0] with @p args; exits the benchmark when it cannot.
pid_t spawn(const std::vector<std::string> & args);
/// SIGTERM, then waits for it.
void stop(pid_t pid);
/// A process's resident memory (KiB) and the CPU time it has used (user + system, s), from /proc.
long rss_kib(pid_t pid);
double cpu_seconds(pid_t pid);

inline const fabl_dds_node::TopicQos kSensorData{"best_effort", "volatile", 5};

/// A participant with the writers and readers a benchmark role needs; topics by their ROS 2 names.
struct Endpoints
{
  fabl_dds_node::DdsParticipant dds;
  fdds::TypeSupport skeletons{fabl_dds_node::type_support<fabl_idl::msg::SkeletonArrayPubSubType>()};
  fdds::TypeSupport behaviors{fabl_dds_node::type_support<fabl_idl::msg::BehaviorPubSubType>()};

  explicit Endpoints(const char * name) : dds(options(name), name, fabl_dds_node::DdsParticipant::Graph::hidden) {}
  fdds::DataWriter * writer(const std::string & ros_name, const fdds::TypeSupport & t, const fabl_dds_node::TopicQos & q)
  {
    return &dds.writer(ros_name, t, q);
  }
  fdds::DataReader * reader(const std::string & ros_name, const fdds::TypeSupport & t, const fabl_dds_node::TopicQos & q,
    fdds::DataReaderListener * l)
  {
    return &dds.reader(ros_name, t, q, l);
  }

private:
  static fabl_dds_node::ParticipantOptions options(const char * name)
  {
    auto o = fabl_dds_node::participant_options_from_environment(name);
    o.localhost_only = true;
    return o;
  }
};

/// Baxter recordings of subject 2 and a model trained on subject 1, written to a temporary file.
struct Data
{
  std::vector<fabl_core::SkeletonSequence> sequences;
  std::string model_path;
};

/// Reads the Baxter data and trains the model (`recipe` default or paper); false (and a message) without the data.
bool load_data(Data & d, const std::string & recipe);
fabl_idl::msg::Skeleton skeleton(std::uint32_t person, double stamp, const Eigen::RowVectorXd & x);

/// Receive times (mono_now()) of a reader's samples, by their stamp in microseconds.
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

// The modes (bench_dds_latency.cpp, bench_dds_soak.cpp).
int run_echo(const fabl_dds_node::TopicQos & raw_qos, int socket_peer_port);
int run_host(const std::string & model_path, const std::string & reliability);
int run_in_process(const Data & d, int frames, double rate, const std::string & reliability);
int run_latency(const Data & d, int frames, double rate, const std::string & reliability, const char * self);
int run_soak(const Data & d, int persons, int seconds);
int run_secure(const Data & d, int frames, double rate);

}  // namespace fabl_dds_bench
