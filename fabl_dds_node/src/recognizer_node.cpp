#include "fabl_dds_node/recognizer_node.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <utility>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

namespace fabl_dds_node
{

namespace dds = eprosima::fastdds::dds;

namespace
{

template<typename T>
T * check(T * entity, const std::string & what)
{
  if (!entity) {throw fabl_core::FablError("fabl_dds_node: could not create the " + what);}
  return entity;
}

dds::Topic * make_topic(dds::DomainParticipant * p, const std::string & ros_name, dds::TypeSupport type)
{
  if (type.register_type(p) != ReturnCode_t::RETCODE_OK) {
    throw fabl_core::FablError("fabl_dds_node: could not register type " + type.get_type_name());
  }
  return check(p->create_topic(dds_topic_name(ros_name), type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
           "topic " + ros_name);
}

}  // namespace

RecognizerNode::RecognizerNode(
  const NodeConfig & config, std::shared_ptr<const fabl_core::FablModel> model,
  const ParticipantOptions & participant, Log log)
: config_(config), model_(std::move(model)), log_(std::move(log)),
  recognizer_((config.validate(), model_), config.streaming), warnings_(config.warning_period)
{
  if (!log_) {log_ = [](const std::string & line) {std::cerr << line << std::endl;};}
  participant_ = create_participant(participant);
  try {
    auto * subscriber = check(participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT), "subscriber");
    auto * publisher = check(participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT), "publisher");
    auto * skeletons = make_topic(participant_, config_.skeleton_topic,
        dds::TypeSupport(new fabl_idl::msg::SkeletonArrayPubSubType()));
    auto * behaviors = make_topic(participant_, config_.behavior_topic,
        dds::TypeSupport(new fabl_idl::msg::BehaviorPubSubType()));
    auto * statistics = make_topic(participant_, config_.statistics_topic,
        dds::TypeSupport(new fabl_idl::msg::RecognizerStatisticsPubSubType()));
    behavior_writer_ = check(publisher->create_datawriter(behaviors, writer_qos(*publisher, config_.behavior_qos)),
        "behaviour writer");
    statistics_writer_ = check(publisher->create_datawriter(statistics, writer_qos(*publisher, config_.behavior_qos)),
        "statistics writer");
    // The reader last: its listener may fire as soon as it exists.
    reader_ = check(subscriber->create_datareader(skeletons, reader_qos(*subscriber, config_.skeleton_qos), this),
        "skeleton reader");
    graph_ = std::make_unique<RosGraphNode>(participant_, participant.node);
    graph_->add(behavior_writer_);
    graph_->add(statistics_writer_);
    graph_->add(reader_);
  } catch (...) {
    graph_.reset();
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw;
  }
  next_statistics_ = steady_now() + config_.statistics_period;
}

RecognizerNode::~RecognizerNode()
{
  if (participant_) {
    // Stop callbacks before the members they use go away.
    if (reader_) {reader_->set_listener(nullptr);}
    graph_.reset();   // leaves the graph while its writer still exists
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

double RecognizerNode::steady_now() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RecognizerNode::on_data_available(dds::DataReader * reader)
{
  dds::SampleInfo info;
  for (;;) {
    const auto rc = reader->take_next_sample(&frame_msg_, &info);
    if (rc == ReturnCode_t::RETCODE_NO_DATA) {break;}
    if (rc != ReturnCode_t::RETCODE_OK) {
      std::lock_guard<std::mutex> lock(mutex_);
      drop(DropReason::deserialization, 0, steady_now());
      break;
    }
    if (info.valid_data) {handle(frame_msg_);}
  }
}

void RecognizerNode::handle(const fabl_idl::msg::SkeletonArray & frame)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = steady_now();
  for (const auto & s : frame.skeletons()) {
    ++counters_.received;
    const std::uint32_t person = s.person_id();
    DropReason reason{};
    if (!valid_stamp(s.header().stamp())) {
      drop(DropReason::invalid_stamp, person, now);
      continue;
    }
    if (s.header().frame_id().size() > static_cast<std::size_t>(config_.max_frame_id_length)) {
      drop(DropReason::frame_id_too_long, person, now);
      continue;
    }
    if (!fits_layout(s, model_->layout, reason)) {
      drop(reason, person, now);
      continue;
    }
    const double stamp = to_seconds(s.header().stamp());
    auto clock = clocks_.find(person);
    if (clock == clocks_.end()) {
      if (clocks_.size() >= static_cast<std::size_t>(config_.max_persons)) {
        drop(DropReason::too_many_persons, person, now);
        continue;
      }
      clock = clocks_.emplace(person, PersonClock{stamp - now, now}).first;
    } else if (config_.max_stamp_skew > 0.0 &&
      std::abs(stamp - clock->second.stamp_minus_receive - now) > config_.max_stamp_skew)
    {
      drop(DropReason::stamp_out_of_range, person, now);
      continue;
    }
    const auto outcome = recognizer_.push(person, stamp, positions_of(s), decision_);
    if (outcome.status != fabl_core::FrameStatus::accepted) {
      drop(drop_reason(outcome.status), person, now);
      continue;
    }
    ++counters_.accepted;
    clock->second.last_accepted = now;
    if (outcome.decided && (config_.publish_rejected || !decision_.rejected())) {
      to_behavior(decision_, model_->class_names, s.header(), behavior_msg_);
      if (sink_) {call_sink();}
      if (behavior_writer_->write(&behavior_msg_)) {++counters_.published;}
      log_decision(decision_);
    }
  }
}

void RecognizerNode::log_decision(const fabl_core::Decision & d)
{
  if (config_.log_behaviors == "none") {return;}
  auto [it, fresh] = last_logged_.try_emplace(d.person, d.class_index);
  if (config_.log_behaviors == "changes" && !fresh && it->second == d.class_index) {return;}
  it->second = d.class_index;
  char line[256];
  std::snprintf(line, sizeof(line), "[fabl_dds_node] person %u: %s (score %.2f, margin %.2f, %d frames)", d.person,
    d.rejected() ? kNoBehavior : model_->class_names[static_cast<std::size_t>(d.class_index)].c_str(), d.score,
    d.margin, d.frames);
  log_(line);
}

void RecognizerNode::drop(DropReason reason, std::uint32_t person, double now)
{
  auto & n = counters_.dropped[static_cast<std::size_t>(reason)];
  ++n;
  if (warnings_.should_warn(reason, now)) {
    log_("[fabl_dds_node] warning: dropped a skeleton of person " + std::to_string(person) + " on " +
      config_.skeleton_topic + ": " + to_string(reason) + " (" + std::to_string(n) + " so far)");
  }
}

void RecognizerNode::tick()
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = steady_now();
  // On the receive clock: a person goes when its frames stop arriving, whatever its stamps say.
  for (auto it = clocks_.begin(); it != clocks_.end(); ) {
    if (it->second.last_accepted >= now - config_.streaming.person_timeout) {
      ++it;
      continue;
    }
    const auto person = it->first;
    it = clocks_.erase(it);
    recognizer_.forget(person);
    ++counters_.timed_out;
    last_logged_.erase(person);
    if (config_.log_behaviors != "none") {log_("[fabl_dds_node] person " + std::to_string(person) + ": gone (timed out)");}
  }
  if (now >= next_statistics_) {
    publish_statistics(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
    next_statistics_ = now + config_.statistics_period;
  }
}

void RecognizerNode::publish_statistics(double stamp)
{
  fabl_idl::msg::RecognizerStatistics msg;
  to_statistics(counters_, model_->class_names, recognizer_.person_count(), stamp, msg);
  statistics_writer_->write(&msg);
}

void RecognizerNode::call_sink()
{
  // The sink is the host's code on Fast DDS's thread: an exception must not end the process. Reported at
  // the 1st, 2nd, 4th, 8th ... failure, so that a sink failing on every frame cannot flood the log.
  try {
    sink_(behavior_msg_);
  } catch (const std::exception & e) {
    const auto failures = ++sink_failures_;
    if ((failures & (failures - 1)) == 0) {
      log_("[fabl_dds_node] warning: the behaviour sink failed (" + std::to_string(sink_failures_) + " so far): " + e.what());
    }
  }
}

void RecognizerNode::set_behavior_sink(BehaviorSink sink)
{
  std::lock_guard<std::mutex> lock(mutex_);
  sink_ = std::move(sink);
}

InputCounters RecognizerNode::counters() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::size_t RecognizerNode::person_count() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return recognizer_.person_count();
}

}  // namespace fabl_dds_node
