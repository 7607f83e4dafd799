// fabl_dds_node in-process against faulty senders: skewed clocks, jumps, invalid stamps, oversized
// fields, too many persons. Each is counted for its sender only; everyone else is served as before.

#include "recognizer_node_fixture.hpp"

#include <algorithm>
#include <condition_variable>
#include <map>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace
{

using namespace recognizer_node_test;

/// The behaviours of @p person among @p received: label and scores, in order.
std::vector<std::pair<std::string, std::vector<double>>> decisions_of(const std::vector<fabl_idl::msg::Behavior> & received,
  std::uint32_t person)
{
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const auto & b : received) {
    if (b.person_id() == person) {out.emplace_back(b.label(), b.scores());}
  }
  return out;
}

TEST_F(RecognizerNodeTest, a_tracker_with_a_skewed_clock_changes_no_one_elses_decisions)
{
  // Person 1 alone; then person 3, the same motion, interleaved frame by frame with person 2 of a second
  // tracker whose clock is 5 s ahead and then one 5 s behind. Each person's stamps map onto the receive
  // clock by its own first frame, and time-outs run on the receive clock: person 3 decides exactly as 1.
  stream({{1, 0}}, 4);
  const int frames = fabl_core::testing::synthetic_skeleton(0, 4, 3).frames();
  const std::size_t per_person = static_cast<std::size_t>(frames - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return m.size() >= per_person;}, kMessageTimeout));
  const auto alone = decisions_of(peer_->behaviors.messages(), 1);
  ASSERT_EQ(alone.size(), per_person);
  const auto a = fabl_core::testing::synthetic_skeleton(0, 4, 3), b = fabl_core::testing::synthetic_skeleton(1, 4, 3);
  for (const double skew : {5.0, -5.0}) {
    const std::uint32_t good = skew > 0 ? 3 : 5, skewed = skew > 0 ? 2 : 4;
    for (int t = 0; t < frames; ++t) {
      fabl_idl::msg::SkeletonArray m;
      m.skeletons().push_back(skeleton(good, 100.0 + t / 30.0, a.positions.row(t).transpose(), "three_joints"));
      m.skeletons().push_back(skeleton(skewed, 100.0 + skew + t / 30.0, b.positions.row(t).transpose(), "three_joints"));
      peer_->send(m);
      node_->tick();   // time-outs checked throughout, as the node's loop does
    }
    ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return decisions_of(m, good).size() >= per_person &&
        decisions_of(m, skewed).size() >= per_person;}, kMessageTimeout)) << "skew " << skew;
    EXPECT_EQ(decisions_of(peer_->behaviors.messages(), good), alone) << "skew " << skew;
  }
  EXPECT_EQ(node_->counters().timed_out, 0u);
  EXPECT_EQ(node_->counters().dropped_total(), 0u);
}

TEST_F(RecognizerNodeTest, a_frame_far_from_its_persons_clock_is_dropped_for_that_person_only)
{
  // One frame of person 1 stamped 100 s ahead (a tracker's clock jump, or a --fast replay). Before, one
  // process-wide offset followed it and every person then timed out at once.
  const auto a = fabl_core::testing::synthetic_skeleton(0, 4, 3), b = fabl_core::testing::synthetic_skeleton(1, 4, 3);
  const int frames = a.frames();
  for (int t = 0; t < frames; ++t) {
    fabl_idl::msg::SkeletonArray m;
    const double jump = t == 25 ? 100.0 : 0.0;
    m.skeletons().push_back(skeleton(1, 100.0 + jump + t / 30.0, a.positions.row(t).transpose(), "three_joints"));
    m.skeletons().push_back(skeleton(2, 100.0 + t / 30.0, b.positions.row(t).transpose(), "three_joints"));
    peer_->send(m);
    node_->tick();
  }
  using fabl_dds_node::DropReason;
  ASSERT_TRUE(tick_until([&] {return node_->counters().received == static_cast<std::uint64_t>(2 * frames);}));
  const auto c = node_->counters();
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::stamp_out_of_range)], 1u);
  EXPECT_EQ(c.accepted, static_cast<std::uint64_t>(2 * frames - 1));
  EXPECT_EQ(c.timed_out, 0u);
  EXPECT_EQ(c.received, c.accepted + c.dropped_total());
  // Both go on deciding: person 2 every frame once its window is full, person 1 all but the dropped frame.
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return decisions_of(m, 2).size() >=
      static_cast<std::size_t>(frames - 20 + 1);}, kMessageTimeout));
  EXPECT_EQ(decisions_of(peer_->behaviors.messages(), 1).size(), static_cast<std::size_t>(frames - 20));
}

TEST_F(RecognizerNodeTest, invalid_stamps_long_frame_ids_and_one_person_too_many_are_counted)
{
  node_.reset();
  config_.max_persons = 2;
  node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, model(), options_);
  ASSERT_TRUE(matched());
  const Eigen::VectorXd x = fabl_core::testing::synthetic_skeleton(0, 1, 1).positions.row(0).transpose();
  fabl_idl::msg::SkeletonArray m;
  auto bad_ns = skeleton(1, 10.0, x, "three_joints");
  bad_ns.header().stamp().nanosec(1000000000u);                                   // invalid: read as +1 s before
  auto negative = skeleton(1, 10.0, x, "three_joints");
  negative.header().stamp().sec(-5);                                              // invalid
  auto long_id = skeleton(1, 10.0, x, "three_joints");
  long_id.header().frame_id(std::string(1 << 20, 'f'));                           // 1 MB: copied into behaviours before
  m.skeletons() = {bad_ns, negative, long_id, skeleton(1, 10.0, x, "three_joints"), skeleton(2, 10.0, x, "three_joints"),
    skeleton(3, 10.0, x, "three_joints")};                                        // 1, 2 tracked; 3 one too many
  peer_->send(m);
  using fabl_dds_node::DropReason;
  ASSERT_TRUE(tick_until([&] {return node_->counters().received == 6;}));
  const auto c = node_->counters();
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::invalid_stamp)], 2u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::frame_id_too_long)], 1u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::too_many_persons)], 1u);
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.received, c.accepted + c.dropped_total());
  EXPECT_EQ(node_->person_count(), 2u);   // the tracked persons stay; the newcomer is not let in
  ASSERT_TRUE(tick_until([&] {
      return peer_->statistics.wait_for([](const auto & s) {return !s.empty() && s.back().dropped_too_many_persons() == 1;}, 0s);
    }));
  const auto st = peer_->statistics.messages().back();
  EXPECT_EQ(st.dropped_invalid_stamp(), 2u);
  EXPECT_EQ(st.dropped_frame_id_too_long(), 1u);
}

TEST_F(RecognizerNodeTest, a_behaviour_carries_exactly_the_stamp_of_the_frame_that_completed_its_window)
{
  const auto seq = fabl_core::testing::synthetic_skeleton(0, 4, 3);
  std::vector<std::pair<int32_t, uint32_t>> sent;
  for (int t = 0; t < seq.frames(); ++t) {
    auto s = skeleton(1, 0.0, seq.positions.row(t).transpose(), "three_joints");
    // Stamps a round trip through double seconds would not keep: ~1.8e9 s, odd nanoseconds.
    s.header().stamp().sec(1797137971 + t / 30);
    s.header().stamp().nanosec(static_cast<uint32_t>(1 + 33333333 * (t % 30)));
    sent.emplace_back(s.header().stamp().sec(), s.header().stamp().nanosec());
    fabl_idl::msg::SkeletonArray m;
    m.skeletons().push_back(s);
    peer_->send(m);
  }
  const std::size_t expected = static_cast<std::size_t>(seq.frames() - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return m.size() >= expected;}, kMessageTimeout));
  const auto got = peer_->behaviors.messages();
  for (std::size_t k = 0; k < expected; ++k) {
    // Decision k completes the window at frame 19 + k.
    EXPECT_EQ(got[k].header().stamp().sec(), sent[19 + k].first) << k;
    EXPECT_EQ(got[k].header().stamp().nanosec(), sent[19 + k].second) << k;
  }
}


namespace raw
{

/// A sample as bytes: the encapsulation (4 bytes) and the CDR body, written as they are.
using Bytes = std::vector<unsigned char>;

/// A type of the test's own under SkeletonArray's type name: whatever bytes the test gives go on the wire.
class RawSkeletonArrayType : public eprosima::fastdds::dds::TopicDataType
{
public:
  RawSkeletonArrayType()
  {
    setName(fabl_idl::msg::SkeletonArrayPubSubType().getName());
    m_typeSize = 65000;
    m_isGetKeyDefined = false;
  }
  bool serialize(void * data, eprosima::fastrtps::rtps::SerializedPayload_t * payload) override
  {
    const auto & b = *static_cast<Bytes *>(data);
    if (b.size() < 4 || b.size() > payload->max_size) {return false;}
    std::copy(b.begin(), b.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = b[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t *, void *) override {return false;}
  std::function<std::uint32_t()> getSerializedSizeProvider(void * data) override
  {
    return [data] {return static_cast<std::uint32_t>(static_cast<Bytes *>(data)->size());};
  }
  void * createData() override {return new Bytes();}
  void deleteData(void * data) override {delete static_cast<Bytes *>(data);}
  bool getKey(void *, eprosima::fastrtps::rtps::InstanceHandle_t *, bool) override {return false;}
};

Bytes serialized(fabl_idl::msg::SkeletonArray & m)
{
  fabl_idl::msg::SkeletonArrayPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) {throw std::runtime_error("could not serialize the test's message");}
  return Bytes(payload.data, payload.data + payload.length);
}

}  // namespace raw

TEST_F(RecognizerNodeTest, undecodable_samples_on_the_wire_are_counted_and_the_good_stream_goes_on)
{
  // A second participant writes raw bytes under SkeletonArray's type name: truncated CDR, a skeleton count
  // that lies, a positions length that lies, garbage. Before, Fast DDS dropped them inside take() and
  // neither received nor dropped_deserialization moved.
  fabl_dds_node::DdsParticipant bad(options_, "raw peer", fabl_dds_node::DdsParticipant::Graph::hidden);
  auto & raw_writer = bad.writer("/fabl/skeletons", eprosima::fastdds::dds::TypeSupport(new raw::RawSkeletonArrayType()),
      {"reliable", "volatile", 1000});
  ASSERT_TRUE([&] {
      eprosima::fastdds::dds::PublicationMatchedStatus s;
      const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
      while (std::chrono::steady_clock::now() < deadline) {
        raw_writer.get_publication_matched_status(s);
        if (s.current_count > 0) {return true;}
        std::this_thread::sleep_for(10ms);
      }
      return false;
    }()) << "the raw writer did not match the node";

  const auto a = fabl_core::testing::synthetic_skeleton(0, 4, 3);
  const int frames = a.frames();
  fabl_idl::msg::SkeletonArray one;
  one.skeletons().push_back(skeleton(9, 1.0, a.positions.row(0).transpose(), "three_joints"));
  const raw::Bytes valid = raw::serialized(one);
  ASSERT_GT(valid.size(), 40u);
  std::vector<raw::Bytes> undecodable;
  undecodable.emplace_back(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2));   // truncated
  {
    // After the encapsulation (4): the array's header, stamp (8) and an empty frame_id (length 4, "\0"),
    // padded to 4; then the skeleton count.
    raw::Bytes lie = valid;
    const std::size_t count_at = 4 + 8 + 4 + 1 + 3;
    ASSERT_EQ(lie[count_at], 1u) << "the test's idea of the CDR layout is off";
    lie[count_at] = 0xff; lie[count_at + 1] = 0xff; lie[count_at + 2] = 0xff; lie[count_at + 3] = 0x7f;
    undecodable.push_back(lie);
  }
  {
    raw::Bytes garbage(96);
    for (std::size_t i = 0; i < garbage.size(); ++i) {garbage[i] = static_cast<unsigned char>(0x5a ^ (i * 37));}
    garbage[0] = 0; garbage[1] = 1; garbage[2] = 0; garbage[3] = 0;   // CDR_LE, then nonsense
    undecodable.push_back(garbage);
  }
  undecodable.push_back(raw::Bytes{0, 1, 0, 0});   // an encapsulation and nothing after it
  for (std::size_t i = 0; i < undecodable.size(); ++i) {
    auto & b = undecodable[i];
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(b.size()));
    std::copy(b.begin(), b.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(b.size());
    fabl_idl::msg::SkeletonArray out;
    ASSERT_FALSE(fabl_idl::msg::SkeletonArrayPubSubType().deserialize(&payload, &out)) << "bad sample " << i << " decodes";
  }

  int written_bad = 0;
  for (int t = 0; t < frames; ++t) {
    fabl_idl::msg::SkeletonArray m;
    m.skeletons().push_back(skeleton(1, 100.0 + t / 30.0, a.positions.row(t).transpose(), "three_joints"));
    peer_->send(m);
    if (t % 4 == 0) {
      auto & b = undecodable[static_cast<std::size_t>(t / 4) % undecodable.size()];
      ASSERT_TRUE(raw_writer.write(&b));
      ++written_bad;
    }
  }
  using fabl_dds_node::DropReason;
  ASSERT_TRUE(tick_until([&] {return node_->counters().received == static_cast<std::uint64_t>(frames + written_bad);}))
    << node_->counters().summary();
  const auto c = node_->counters();
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::deserialization)], static_cast<std::uint64_t>(written_bad)) << c.summary();
  EXPECT_EQ(c.accepted, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(c.received, c.accepted + c.dropped_total());
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return decisions_of(m, 1).size() >=
      static_cast<std::size_t>(frames - 20 + 1);}, kMessageTimeout));
  // The statistics topic says the same.
  ASSERT_TRUE(peer_->statistics.wait_for([&](const auto & m) {return !m.empty() &&
      m.back().dropped_deserialization() == static_cast<std::uint64_t>(written_bad);}, kMessageTimeout));
  std::lock_guard<std::mutex> l(log_mutex_);
  EXPECT_TRUE(std::any_of(log_.begin(), log_.end(), [](const std::string & line) {
      return line.find("could not be decoded") != std::string::npos;}));
}

TEST_F(RecognizerNodeTest, a_held_up_worker_never_holds_up_the_listener_and_a_full_queue_is_counted)
{
  // A worker held up (here by a sink that blocks) must not hold up Fast DDS's thread: the listener keeps
  // taking, and what finds the queue full is counted, not lost unseen.
  node_.reset();
  config_.input_queue_depth = 1;
  node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, model(), options_);
  ASSERT_TRUE(matched());
  std::mutex m;
  std::condition_variable cv;
  bool entered = false, release = false;
  node_->set_behavior_sink([&](const fabl_idl::msg::Behavior &) {
      std::unique_lock<std::mutex> l(m);
      entered = true;
      cv.notify_all();
      cv.wait(l, [&] {return release;});
    });
  const auto a = fabl_core::testing::synthetic_skeleton(0, 4, 3);
  const auto send = [&](int t) {
      fabl_idl::msg::SkeletonArray msg;
      msg.skeletons().push_back(skeleton(1, 100.0 + t / 30.0, a.positions.row(t).transpose(), "three_joints"));
      peer_->send(msg);
    };
  for (int t = 0; t < 20; ++t) {   // one at a time, each processed; the 20th fills the window and blocks
    send(t);
    if (t < 19) {
      // Accepted is counted before the worker gives its slot back: wait for both, or the next message can
      // find the one-slot queue still taken.
      ASSERT_TRUE(tick_until([&] {
          return node_->counters().accepted == static_cast<std::uint64_t>(t + 1) && node_->queued() == 0;
        })) << node_->counters().summary();
    }
  }
  {
    std::unique_lock<std::mutex> l(m);
    ASSERT_TRUE(cv.wait_for(l, kMessageTimeout, [&] {return entered;}));
  }
  for (int t = 20; t < 30; ++t) {send(t);}
  ASSERT_TRUE(tick_until([&] {return node_->counters().received == 30u;})) << node_->counters().summary();
  {
    std::lock_guard<std::mutex> l(m);
    release = true;
  }
  cv.notify_all();
  node_->stop();
  node_->set_behavior_sink(nullptr);
  const auto c = node_->counters();
  using fabl_dds_node::DropReason;
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::queue_full)], 10u) << c.summary();
  EXPECT_EQ(c.accepted, 20u);
  EXPECT_EQ(c.received, c.accepted + c.dropped_total());
}

}  // namespace
