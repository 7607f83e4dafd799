#include "fabl_dds_node/recognizer_node.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace fabl_dds_node
{

namespace dds = eprosima::fastdds::dds;

/// Fast DDS's side: takes samples and hands them over; nothing else runs here with the worker.
class RecognizerNode::SkeletonListener : public dds::DataReaderListener
{
public:
  explicit SkeletonListener(RecognizerNode & node) : node_(node) {}
  void on_data_available(dds::DataReader * reader) override {node_.take_samples(*reader);}
  void on_sample_lost(dds::DataReader *, const dds::SampleLostStatus & status) override
  {
    if (status.total_count_change > 0) {node_.count_lost(static_cast<std::uint64_t>(status.total_count_change));}
  }

private:
  RecognizerNode & node_;
};

RecognizerNode::RecognizerNode(
  const NodeConfig & config, std::shared_ptr<const fabl_core::FablModel> model,
  const ParticipantOptions & participant, Log log)
: config_(config), model_(std::move(model)), log_(std::move(log)),
  use_worker_((config.validate(), config.processing_thread == "worker")),
  recognizer_(model_, config.streaming), warnings_(config.warning_period)
{
  if (!log_) {log_ = [](const std::string & line) {std::cerr << line << std::endl;};}
  input_kind_ = parse_input_kind(config_.input);
  tf_assembler_ = OpenniTfAssembler(static_cast<std::size_t>(config_.max_persons));
  if (input_kind_ != InputKind::skeletons) {
    const auto tracker = fabl_core::find_joint_layout(tracker_layout_name(input_kind_), tracker_layout_dirs());
    try {
      tracker_mapping_ = fabl_core::layout_mapping(tracker, model_->layout);
    } catch (const fabl_core::InvalidInput & e) {
      throw fabl_core::ConfigError(std::string("input: ") + to_string(input_kind_) + " gives skeletons in layout " +
              tracker.name + ", which the model's layout " + model_->layout.name + " cannot be reached from: " + e.what());
    }
    tracker_layout_ = tracker.name;
    tracker_joints_ = tracker.size();
    mapped_.resize(3 * model_->layout.size());
  }
  joint_importance_ = joint_importance(*model_);
  marker_style_.lifetime = config_.marker_lifetime;
  next_statistics_ = steady_now() + config_.statistics_period;
  if (use_worker_) {
    ring_.resize(static_cast<std::size_t>(config_.input_queue_depth));
    worker_ = std::thread([this] {run_worker();});
  }
  try {
    dds_ = std::make_unique<DdsParticipant>(participant, "fabl_dds_node");
    behavior_writer_ = &dds_->writer(config_.behavior_topic, type_support<fabl_idl::msg::BehaviorPubSubType>(),
        config_.behavior_qos);
    statistics_writer_ = &dds_->writer(config_.statistics_topic,
        type_support<fabl_idl::msg::RecognizerStatisticsPubSubType>(), config_.behavior_qos);
    if (config_.publish_markers) {
      markers_writer_ = &dds_->writer(config_.markers_topic,
          type_support<visualization_msgs::msg::MarkerArrayPubSubType>(), config_.behavior_qos);
    }
    // The reader last: its listener may fire as soon as it exists.
    listener_ = std::make_unique<SkeletonListener>(*this);
    const auto topic = config_.effective_input_topic();
    switch (input_kind_) {
      case InputKind::skeletons:
        dds_->reader(topic, counted_type_support<fabl_idl::msg::SkeletonArrayPubSubType>(undecodable_),
          config_.skeleton_qos, listener_.get());
        break;
      case InputKind::azure_kinect_markers:
        dds_->reader(topic, counted_type_support<visualization_msgs::msg::MarkerArrayPubSubType>(undecodable_),
          config_.skeleton_qos, listener_.get());
        break;
      case InputKind::openni_tf:
        dds_->reader(topic, counted_type_support<tf2_msgs::msg::TFMessagePubSubType>(undecodable_),
          config_.skeleton_qos, listener_.get());
        break;
    }
  } catch (...) {
    dds_.reset();
    if (worker_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(queue_mutex_);
        stopping_ = true;
      }
      queue_ready_.notify_one();
      worker_.join();
    }
    throw;
  }
}

RecognizerNode::~RecognizerNode() {stop();}

void RecognizerNode::stop()
{
  dds_->delete_readers();   // no callback runs after this: nothing more is taken
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stopping_ = true;
    }
    queue_ready_.notify_one();
    worker_.join();         // after the queue is drained
  }
}

double RecognizerNode::steady_now() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RecognizerNode::take_samples(dds::DataReader & reader)
{
  if (use_worker_) {
    take_into_queue(reader);
  } else {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    dds::SampleInfo info;
    for (;;) {
      const auto rc = take_one(reader, listener_msg_, info);
      if (rc != ReturnCode_t::RETCODE_OK) {break;}
      if (!info.valid_data) {continue;}
      process(listener_msg_, listener_out_);
      publish(listener_out_);
    }
  }
  account_undecodable();
  account_input_drops();
}

ReturnCode_t RecognizerNode::take_one(dds::DataReader & reader, fabl_idl::msg::SkeletonArray & slot, dds::SampleInfo & info)
{
  switch (input_kind_) {
    case InputKind::skeletons:
      return reader.take_next_sample(&slot, &info);
    case InputKind::azure_kinect_markers: {
        const auto rc = reader.take_next_sample(&input_markers_, &info);
        if (rc == ReturnCode_t::RETCODE_OK && info.valid_data) {markers_to_skeletons(input_markers_, slot, input_drops_);}
        return rc;
      }
    case InputKind::openni_tf: {
        const auto rc = reader.take_next_sample(&input_tf_, &info);
        if (rc == ReturnCode_t::RETCODE_OK && info.valid_data) {tf_assembler_.add(input_tf_, slot, input_drops_);}
        return rc;
      }
  }
  return ReturnCode_t::RETCODE_ERROR;
}

void RecognizerNode::account_input_drops()
{
  if (input_drops_.empty()) {return;}
  std::vector<std::string> lines;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    const double now = steady_now();
    for (const auto & d : input_drops_) {
      ++counters_.received;
      drop(d.reason, d.what + " on " + config_.effective_input_topic(), now, lines);
    }
  }
  input_drops_.clear();
  for (const auto & l : lines) {log_(l);}
}

void RecognizerNode::take_into_queue(dds::DataReader & reader)
{
  dds::SampleInfo info;
  for (;;) {
    fabl_idl::msg::SkeletonArray * slot = &overflow_msg_;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (count_ < ring_.size()) {slot = &ring_[(head_ + count_) % ring_.size()];}
    }
    // Deserialised straight into the slot, outside the lock: the worker never touches slots past its count.
    const auto rc = take_one(reader, *slot, info);
    if (rc != ReturnCode_t::RETCODE_OK) {break;}
    if (!info.valid_data) {continue;}
    // A tracker's message that completed no skeleton (a TF frame of a user still incomplete) has nothing
    // for the worker.
    if (input_kind_ != InputKind::skeletons && slot->skeletons().empty()) {continue;}
    if (slot == &overflow_msg_) {
      std::vector<std::string> lines;
      {
        std::lock_guard<std::mutex> lock(state_mutex_);
        const auto n = static_cast<std::uint64_t>(overflow_msg_.skeletons().size());
        counters_.received += n;
        drop(DropReason::queue_full, "a message of " + std::to_string(n) + " skeletons", steady_now(), lines, n);
      }
      for (const auto & l : lines) {log_(l);}
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      ++count_;
    }
    queue_ready_.notify_one();
  }
}

void RecognizerNode::account_undecodable()
{
  const auto n = undecodable_->exchange(0, std::memory_order_relaxed);
  if (n == 0) {return;}
  std::vector<std::string> lines;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    counters_.received += n;
    drop(DropReason::deserialization, "a sample that could not be decoded", steady_now(), lines, n);
  }
  for (const auto & l : lines) {log_(l);}
}

void RecognizerNode::count_lost(std::uint64_t n)
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  counters_.lost += n;
}

void RecognizerNode::run_worker()
{
  std::unique_lock<std::mutex> lock(queue_mutex_);
  for (;;) {
    queue_ready_.wait(lock, [this] {return count_ > 0 || stopping_;});
    if (count_ == 0) {return;}   // stopping, and drained
    auto & message = ring_[head_];
    lock.unlock();
    try {
      process(message, worker_out_);
      publish(worker_out_);
    } catch (const std::exception & e) {
      // Not reached by any input the tests know; kept so that one failure cannot end the worker.
      log_(std::string("[fabl_dds_node] error: a skeleton message could not be processed: ") + e.what());
    }
    lock.lock();
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
}

void RecognizerNode::process(const fabl_idl::msg::SkeletonArray & frame, Outbox & out)
{
  out.size = 0;
  out.lines.clear();
  out.markers.markers().clear();
  std::lock_guard<std::mutex> lock(state_mutex_);
  const double now = steady_now();
  for (const auto & s : frame.skeletons()) {
    ++counters_.received;
    const std::uint32_t person = s.person_id();
    const auto dropped = [&](DropReason r) {drop(r, "a skeleton of person " + std::to_string(person), now, out.lines);};
    DropReason reason{};
    if (!valid_stamp(s.header().stamp())) {
      dropped(DropReason::invalid_stamp);
      continue;
    }
    if (s.header().frame_id().size() > static_cast<std::size_t>(config_.max_frame_id_length)) {
      dropped(DropReason::frame_id_too_long);
      continue;
    }
    // A tracker's skeleton, in its own layout, is mapped onto the model's.
    const bool tracker = !tracker_layout_.empty() && s.layout() == tracker_layout_;
    if (tracker) {
      if (s.positions().size() != static_cast<std::size_t>(3 * tracker_joints_)) {
        dropped(DropReason::wrong_joint_count);
        continue;
      }
      fabl_core::apply_layout_mapping(tracker_mapping_, s.positions().data(), mapped_.data());
    } else if (!fits_layout(s, model_->layout, reason)) {
      dropped(reason);
      continue;
    }
    const double stamp = to_seconds(s.header().stamp());
    auto clock = clocks_.find(person);
    if (clock == clocks_.end()) {
      if (clocks_.size() >= static_cast<std::size_t>(config_.max_persons)) {
        dropped(DropReason::too_many_persons);
        continue;
      }
      clock = clocks_.emplace(person, PersonClock{stamp - now, now}).first;
    } else if (config_.max_stamp_skew > 0.0 &&
      std::abs(stamp - clock->second.stamp_minus_receive - now) > config_.max_stamp_skew)
    {
      dropped(DropReason::stamp_out_of_range);
      continue;
    }
    const auto outcome = tracker ? recognizer_.push(person, stamp, mapped_, decision_) :
      recognizer_.push(person, stamp, positions_of(s), decision_);
    if (outcome.status != fabl_core::FrameStatus::accepted) {
      dropped(drop_reason(outcome.status));
      continue;
    }
    ++counters_.accepted;
    clock->second.last_accepted = now;
    if (outcome.decided && (config_.publish_rejected || !decision_.rejected())) {
      if (out.size == out.behaviors.size()) {out.behaviors.emplace_back();}
      to_behavior(decision_, model_->class_names, s.header(), out.behaviors[out.size++]);
      log_decision(decision_, out.lines);
    }
    if (outcome.decided && markers_writer_) {
      if (tracker) {
        append_person_markers(*model_, joint_importance_, s.header(), mapped_, decision_, marker_style_, out.markers);
      } else {
        append_person_markers(*model_, joint_importance_, s.header(), positions_of(s), decision_, marker_style_, out.markers);
      }
    }
  }
}

void RecognizerNode::publish(Outbox & out)
{
  for (std::size_t i = 0; i < out.size; ++i) {
    call_sink(out.behaviors[i]);
    if (behavior_writer_->write(&out.behaviors[i])) {
      std::lock_guard<std::mutex> lock(state_mutex_);
      ++counters_.published;
    }
  }
  if (markers_writer_ && !out.markers.markers().empty()) {markers_writer_->write(&out.markers);}
  for (const auto & l : out.lines) {log_(l);}
}

void RecognizerNode::log_decision(const fabl_core::Decision & d, std::vector<std::string> & lines)
{
  if (config_.log_behaviors == "none") {return;}
  auto [it, fresh] = last_logged_.try_emplace(d.person, d.class_index);
  if (config_.log_behaviors == "changes" && !fresh && it->second == d.class_index) {return;}
  it->second = d.class_index;
  char line[256];
  std::snprintf(line, sizeof(line), "[fabl_dds_node] person %u: %s (score %.2f, margin %.2f, %d frames)", d.person,
    d.rejected() ? kNoBehavior : model_->class_names[static_cast<std::size_t>(d.class_index)].c_str(), d.score,
    d.margin, d.frames);
  lines.emplace_back(line);
}

void RecognizerNode::drop(DropReason reason, const std::string & what, double now, std::vector<std::string> & lines,
  std::uint64_t n)
{
  auto & count = counters_.dropped[static_cast<std::size_t>(reason)];
  count += n;
  if (warnings_.should_warn(reason, now)) {
    lines.push_back("[fabl_dds_node] warning: dropped " + what + " on " + config_.skeleton_topic + ": " +
      to_string(reason) + " (" + std::to_string(count) + " so far)");
  }
}

void RecognizerNode::reload_model(std::shared_ptr<const fabl_core::FablModel> model)
{
  if (!model) {throw fabl_core::ConfigError("model reload: no model");}
  if (model->layout.name != model_->layout.name || model->layout.size() != model_->layout.size()) {
    throw fabl_core::ConfigError("model reload: the new model's layout " + model->layout.name +
            " is not the running model's " + model_->layout.name + " (the tracker's mapping and the windows are "
            "of that layout; restart the node for another)");
  }
  auto importance = joint_importance(*model);
  std::size_t persons = 0;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    try {
      recognizer_.replace_model(model);
    } catch (const fabl_core::InvalidInput & e) {
      throw fabl_core::ConfigError(std::string("model reload: ") + e.what());
    }
    model_ = std::move(model);
    joint_importance_ = std::move(importance);
    last_logged_.clear();   // class indices name other classes now: the next decision of each is printed
    ++counters_.model_reloads;
    persons = recognizer_.person_count();
  }
  std::string classes;
  for (const auto & c : model_->class_names) {classes += (classes.empty() ? "" : ", ") + c;}
  log_("[fabl_dds_node] model reloaded: " + std::to_string(model_->class_count()) + " classes (" + classes + "), " +
    std::to_string(persons) + " tracked person(s) kept");
}

void RecognizerNode::check_model_file()
{
  if (!(config_.model_check_period > 0.0)) {return;}
  const double now = steady_now();
  if (now < next_model_check_) {return;}
  next_model_check_ = now + config_.model_check_period;
  std::error_code ec;
  const auto time = std::filesystem::last_write_time(config_.model, ec);
  if (ec) {return;}   // not a file (a model given in memory), or gone for the moment: keep the running one
  const auto size = std::filesystem::file_size(config_.model, ec);
  if (ec) {return;}
  const ModelFileState seen{time.time_since_epoch().count(), size};
  if (!model_file_known_) {
    model_file_ = seen;
    model_file_known_ = true;
    return;
  }
  // Loaded once it has changed and then stayed the same for one period (not while it is being written).
  if (seen != model_file_) {
    model_file_ = seen;
    model_file_pending_ = true;
    return;
  }
  if (!model_file_pending_) {return;}
  model_file_pending_ = false;
  try {
    reload_model(std::make_shared<const fabl_core::FablModel>(fabl_core::load_model(config_.model)));
  } catch (const std::exception & e) {
    log_(std::string("[fabl_dds_node] error: ") + config_.model + " changed but was not loaded, the running model "
      "stays: " + e.what());
  }
}

void RecognizerNode::tick()
{
  check_model_file();
  std::vector<std::string> lines;
  bool statistics_due = false;
  fabl_idl::msg::RecognizerStatistics statistics;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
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
      if (config_.log_behaviors != "none") {lines.push_back("[fabl_dds_node] person " + std::to_string(person) + ": gone (timed out)");}
    }
    if (now >= next_statistics_) {
      statistics_due = true;
      const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      to_statistics(counters_, model_->class_names, recognizer_.person_count(), wall, statistics);
      next_statistics_ = now + config_.statistics_period;
    }
  }
  if (statistics_due) {statistics_writer_->write(&statistics);}
  for (const auto & l : lines) {log_(l);}
}

void RecognizerNode::call_sink(const fabl_idl::msg::Behavior & behavior)
{
  // The sink is the host's code on the processing thread: an exception must not end it. Reported at the
  // 1st, 2nd, 4th, 8th ... failure, so that a sink failing on every frame cannot flood the log.
  std::lock_guard<std::mutex> lock(sink_mutex_);
  if (!sink_) {return;}
  try {
    sink_(behavior);
  } catch (const std::exception & e) {
    const auto failures = ++sink_failures_;
    if ((failures & (failures - 1)) == 0) {
      log_("[fabl_dds_node] warning: the behaviour sink failed (" + std::to_string(failures) + " so far): " + e.what());
    }
  }
}

void RecognizerNode::set_behavior_sink(BehaviorSink sink)
{
  std::lock_guard<std::mutex> lock(sink_mutex_);
  sink_ = std::move(sink);
}

InputCounters RecognizerNode::counters() const
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  return counters_;
}

std::size_t RecognizerNode::person_count() const
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  return recognizer_.person_count();
}

std::size_t RecognizerNode::queued() const
{
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return count_;
}

std::size_t RecognizerNode::behavior_subscription_count() const
{
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  behavior_writer_->get_publication_matched_status(status);
  return static_cast<std::size_t>(std::max(0, status.current_count));
}

}  // namespace fabl_dds_node
