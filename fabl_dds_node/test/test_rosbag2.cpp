// rosbag2 bags both ways: the real bags ROS 2 wrote (../shared/ros2_bags) read to their metadata.yaml;
// bags written here read back and carry the same schema and metadata fields as theirs; bad bags are clear
// errors.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/bag_skeletons.hpp"
#include "fabl_dds_node/rosbag2/bag_reader.hpp"
#include "fabl_dds_node/rosbag2/bag_writer.hpp"
#include "std_msgs/msg/StringPubSubTypes.h"

namespace fs = std::filesystem;
using fabl_dds_node::rosbag2::BagError;
using fabl_dds_node::rosbag2::BagMessage;
using fabl_dds_node::rosbag2::BagReader;
using fabl_dds_node::rosbag2::BagWriter;
using fabl_dds_node::rosbag2::Storage;
using fabl_dds_node::rosbag2::TopicInfo;

namespace
{

const fs::path kBags = FABL_ROS2_BAGS_DIR;

#define SKIP_WITHOUT_SHARED_BAGS() \
  if (!fs::is_directory(kBags)) {GTEST_SKIP() << "no " << kBags << " (the shared rosbag2 bags); skipped";}

std::string decode_string(const std::vector<std::uint8_t> & data)
{
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(data.size()));
  std::copy(data.begin(), data.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(data.size());
  std_msgs::msg::String s;
  if (!std_msgs::msg::StringPubSubType().deserialize(&payload, &s)) {throw std::runtime_error("not a String");}
  return s.data();
}

std::vector<std::uint8_t> encode_string(const std::string & text)
{
  std_msgs::msg::String s;
  s.data(text);
  std_msgs::msg::StringPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&s)());
  EXPECT_TRUE(type.serialize(&s, &payload));
  return {payload.data, payload.data + payload.length};
}

// Each topic's count from reading every message, to compare with metadata.yaml's.
std::map<std::string, std::uint64_t> count_messages(BagReader & reader, std::vector<BagMessage> * all = nullptr)
{
  std::map<std::string, std::uint64_t> counts;
  BagMessage m;
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  bool ordered = true;
  while (reader.next(m)) {
    ++counts[m.topic];
    ordered = ordered && m.timestamp_ns >= last;
    last = m.timestamp_ns;
    if (all) {all->push_back(m);}
  }
  EXPECT_TRUE(ordered) << "messages out of time order";
  return counts;
}

void expect_counts_match_metadata(const fs::path & bag)
{
  BagReader reader(bag);
  const auto counts = count_messages(reader);
  std::uint64_t total = 0;
  for (const auto & t : reader.metadata().topics) {
    const auto it = counts.find(t.name);
    EXPECT_EQ(it == counts.end() ? 0u : it->second, t.message_count) << bag << " topic " << t.name;
    total += t.message_count;
  }
  EXPECT_EQ(total, reader.metadata().message_count) << bag;
  for (const auto & [name, n] : counts) {EXPECT_NE(reader.topic(name), nullptr) << bag << ": " << name << " not in metadata";}
}

}  // namespace

TEST(Rosbag2Read, every_shared_bag_reads_to_the_counts_of_its_metadata)
{
  SKIP_WITHOUT_SHARED_BAGS();
  int bags = 0;
  for (const auto & entry : fs::directory_iterator(kBags)) {
    if (!fs::exists(entry.path() / "metadata.yaml")) {continue;}
    SCOPED_TRACE(entry.path().string());
    expect_counts_match_metadata(entry.path());
    ++bags;
  }
  EXPECT_EQ(bags, 5);
}

TEST(Rosbag2Read, the_talker_bags_hold_hello_world_in_order_in_both_storages)
{
  SKIP_WITHOUT_SHARED_BAGS();
  for (const auto * folder : {"sqlite3_talker", "mcap_talker"}) {
    SCOPED_TRACE(folder);
    BagReader reader(kBags / folder);
    const auto * topic = reader.topic("/topic");
    ASSERT_NE(topic, nullptr);
    EXPECT_EQ(topic->type, "std_msgs/msg/String");
    EXPECT_EQ(topic->serialization_format, "cdr");
    EXPECT_NE(topic->offered_qos_profiles.find("durability: 2"), std::string::npos);
    // The definitions ROS 2 stored with the types (MCAP schemas, sqlite3's message_definitions).
    EXPECT_NE(topic->message_definition.find("string data"), std::string::npos) << topic->message_definition;
    if (std::string(folder) == "mcap_talker") {
      EXPECT_NE(reader.topic("/rosout")->message_definition.find(std::string(80, '=') + "\nMSG: builtin_interfaces/Time\n"),
        std::string::npos);
    }
    std::vector<BagMessage> all;
    count_messages(reader, &all);
    int next = 0;
    for (const auto & m : all) {
      if (m.topic != "/topic") {continue;}
      EXPECT_EQ(decode_string(m.data), "Hello, world! " + std::to_string(next++));
    }
    EXPECT_EQ(next, 10);
    EXPECT_EQ(all.front().timestamp_ns, reader.metadata().starting_time_ns);
  }
}

TEST(Rosbag2Read, the_split_mcap_bag_decodes_as_strings_across_its_five_files)
{
  SKIP_WITHOUT_SHARED_BAGS();
  BagReader reader(kBags / "mcap_wbag");
  EXPECT_EQ(reader.metadata().relative_file_paths.size(), 5u);
  BagMessage m;
  std::uint64_t n = 0;
  while (reader.next(m)) {
    const auto * t = reader.topic(m.topic);
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->type, "std_msgs/msg/String");
    EXPECT_NO_THROW(decode_string(m.data)) << "message " << n << " of " << m.topic;
    ++n;
  }
  EXPECT_EQ(n, 6074u);
}

TEST(Rosbag2Read, a_lone_storage_file_reads_with_its_own_topics)
{
  SKIP_WITHOUT_SHARED_BAGS();
  for (const auto * file : {"sqlite3_cdr_test/cdr_test_0.db3", "mcap_cdr_test/cdr_test_0.mcap"}) {
    BagReader reader(kBags / file);
    ASSERT_NE(reader.topic("/array_topic"), nullptr) << file;
    EXPECT_EQ(reader.topic("/array_topic")->type, "test_msgs/msg/Arrays");
    EXPECT_EQ(reader.topic("/array_topic")->message_count, 4u);
    EXPECT_EQ(reader.metadata().message_count, 7u) << file;
  }
}

class Rosbag2Write : public ::testing::TestWithParam<Storage>
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fabl_rosbag2_" + std::to_string(::getpid()) + "_" +
      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}

  // Two topics interleaved, one of them large enough to span several MCAP chunks.
  fs::path write_bag(const std::string & name, int messages)
  {
    const auto bag = dir_ / name;
    BagWriter w(bag, GetParam());
    TopicInfo a{"/fabl/skeletons", "std_msgs/msg/String", "cdr", "- history: 1\n  depth: 10", "", 0, "string data\n"};
    TopicInfo b{"/fabl/behaviors", "std_msgs/msg/String", "cdr", "", "", 0, "string data\n"};
    w.add_topic(a);
    w.add_topic(b);
    for (int i = 0; i < messages; ++i) {
      w.write(a.name, 1'000'000'000LL + i * 33'000'000LL, encode_string("skeleton " + std::to_string(i) + std::string(2000, 'x')));
      if (i % 3 == 0) {w.write(b.name, 1'000'000'000LL + i * 33'000'000LL + 1, encode_string("behavior " + std::to_string(i)));}
    }
    w.close();
    return bag;
  }

  fs::path dir_;
};

TEST_P(Rosbag2Write, a_written_bag_reads_back_message_for_message)
{
  const int n = 900;   // ~1.8 MB of skeletons: three chunks in MCAP
  const auto bag = write_bag("recording", n);
  const auto ext = GetParam() == Storage::mcap ? ".mcap" : ".db3";
  EXPECT_TRUE(fs::exists(bag / (std::string("recording_0") + ext)));
  BagReader reader(bag);
  EXPECT_EQ(reader.metadata().storage, GetParam());
  EXPECT_EQ(reader.metadata().message_count, static_cast<std::uint64_t>(n + (n + 2) / 3));
  EXPECT_EQ(reader.metadata().starting_time_ns, 1'000'000'000LL);
  EXPECT_EQ(reader.metadata().duration_ns, (n - 1) * 33'000'000LL);
  std::vector<BagMessage> all;
  const auto counts = count_messages(reader, &all);
  EXPECT_EQ(counts.at("/fabl/skeletons"), static_cast<std::uint64_t>(n));
  EXPECT_EQ(counts.at("/fabl/behaviors"), static_cast<std::uint64_t>((n + 2) / 3));
  int skeleton = 0;
  for (const auto & m : all) {
    if (m.topic == "/fabl/skeletons") {
      EXPECT_EQ(decode_string(m.data), "skeleton " + std::to_string(skeleton) + std::string(2000, 'x'));
      EXPECT_EQ(m.timestamp_ns, 1'000'000'000LL + skeleton * 33'000'000LL);
      ++skeleton;
    }
  }
  EXPECT_EQ(reader.topic("/fabl/skeletons")->offered_qos_profiles, "- history: 1\n  depth: 10");
  EXPECT_EQ(reader.topic("/fabl/skeletons")->message_definition, "string data\n");
  // The storage file alone reads the same (its own tables or channels).
  BagReader lone(bag / (std::string("recording_0") + ext));
  EXPECT_EQ(lone.metadata().message_count, reader.metadata().message_count);
}

namespace
{

// The keys of a YAML tree, as paths; sequences by their first element.
void key_paths(const YAML::Node & n, const std::string & prefix, std::set<std::string> & out)
{
  if (n.IsMap()) {
    for (const auto & kv : n) {
      const auto k = prefix + "/" + kv.first.as<std::string>();
      out.insert(k);
      key_paths(kv.second, k, out);
    }
  } else if (n.IsSequence() && n.size() > 0) {
    key_paths(n[0], prefix + "[]", out);
  }
}

std::map<std::string, std::string> sqlite_tables(const fs::path & file)
{
  sqlite3 * db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::map<std::string, std::string> columns;
  sqlite3_stmt * s = nullptr;
  sqlite3_prepare_v2(db, "SELECT m.name, p.name, p.type, p.\"notnull\" FROM sqlite_master m, pragma_table_info(m.name) p "
    "WHERE m.type = 'table' ORDER BY m.name, p.cid", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    auto & c = columns[reinterpret_cast<const char *>(sqlite3_column_text(s, 0))];
    c += std::string(reinterpret_cast<const char *>(sqlite3_column_text(s, 1))) + " " +
      reinterpret_cast<const char *>(sqlite3_column_text(s, 2)) + (sqlite3_column_int(s, 3) ? " NOT NULL" : "") + ", ";
  }
  sqlite3_finalize(s);
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type = 'index'", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {columns["index " + std::string(reinterpret_cast<const char *>(sqlite3_column_text(s, 0)))] = "";}
  sqlite3_finalize(s);
  sqlite3_close(db);
  return columns;
}

}  // namespace

TEST_P(Rosbag2Write, a_written_bag_has_the_metadata_fields_and_schema_of_a_ros2_bag)
{
  SKIP_WITHOUT_SHARED_BAGS();
  const auto bag = write_bag("schema_check", 10);
  const auto reference = kBags / (GetParam() == Storage::mcap ? "mcap_cdr_test" : "sqlite3_cdr_test");
  std::set<std::string> theirs, ours;
  key_paths(YAML::LoadFile((reference / "metadata.yaml").string()), "", theirs);
  key_paths(YAML::LoadFile((bag / "metadata.yaml").string()), "", ours);
  EXPECT_EQ(ours, theirs);
  if (GetParam() == Storage::sqlite3) {
    EXPECT_EQ(sqlite_tables(bag / "schema_check_0.db3"), sqlite_tables(reference / "cdr_test_0.db3"));
  }
}

TEST_P(Rosbag2Write, a_folder_that_exists_is_not_overwritten)
{
  fs::create_directories(dir_ / "taken");
  try {
    BagWriter w(dir_ / "taken", GetParam());
    FAIL() << "no error";
  } catch (const BagError & e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(BothStorages, Rosbag2Write, ::testing::Values(Storage::sqlite3, Storage::mcap),
  [](const auto & info) {return std::string(fabl_dds_node::rosbag2::storage_name(info.param));});

namespace
{

class Rosbag2Bad : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fabl_rosbag2_bad_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}

  // A copy of a shared bag, to damage.
  fs::path copy_of(const std::string & folder)
  {
    const auto to = dir_ / folder;
    fs::copy(kBags / folder, to, fs::copy_options::recursive);
    return to;
  }

  static std::string error_reading(const fs::path & bag)
  {
    try {
      BagReader r(bag);
      BagMessage m;
      while (r.next(m)) {}
    } catch (const BagError & e) {
      return e.what();
    }
    return "";
  }

  static void replace_in(const fs::path & file, const std::string & from, const std::string & to)
  {
    std::ifstream in(file);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = s.find(from);
    ASSERT_NE(at, std::string::npos);
    s.replace(at, from.size(), to);
    std::ofstream(file) << s;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(Rosbag2Bad, an_unknown_storage_names_itself)
{
  SKIP_WITHOUT_SHARED_BAGS();
  const auto bag = copy_of("sqlite3_talker");
  replace_in(bag / "metadata.yaml", "storage_identifier: sqlite3", "storage_identifier: leveldb");
  const auto e = error_reading(bag);
  EXPECT_NE(e.find("metadata.yaml: storage_identifier 'leveldb' is not supported"), std::string::npos) << e;
}

TEST_F(Rosbag2Bad, a_missing_metadata_key_and_a_missing_bag_are_named)
{
  SKIP_WITHOUT_SHARED_BAGS();
  const auto bag = copy_of("mcap_talker");
  replace_in(bag / "metadata.yaml", "message_count: 20", "messages: 20");
  EXPECT_NE(error_reading(bag).find("key 'message_count' is missing"), std::string::npos) << error_reading(bag);
  EXPECT_NE(error_reading(dir_ / "nowhere").find("no such bag"), std::string::npos);
}

TEST_F(Rosbag2Bad, a_corrupt_db3_is_an_error_naming_the_file)
{
  SKIP_WITHOUT_SHARED_BAGS();
  const auto bag = copy_of("sqlite3_talker");
  std::ofstream(bag / "talker.db3", std::ios::trunc) << std::string(4096, 'Z');
  const auto e = error_reading(bag);
  EXPECT_NE(e.find("talker.db3"), std::string::npos) << e;
}

TEST_F(Rosbag2Bad, a_truncated_mcap_and_a_damaged_chunk_are_errors_with_the_offset)
{
  SKIP_WITHOUT_SHARED_BAGS();
  const auto bag = copy_of("mcap_talker");
  const auto file = bag / "talker.mcap";
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // Cut inside the first chunk (which starts right after the 45-byte header record).
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), 2000);
  auto e = error_reading(bag);
  EXPECT_NE(e.find("talker.mcap: record at offset"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // A flipped byte inside the compressed chunk: zstd refuses it or its CRC does not match.
  auto damaged = bytes;
  damaged[1000] = static_cast<char>(damaged[1000] ^ 0x55);
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(damaged.data(), static_cast<std::streamsize>(damaged.size()));
  e = error_reading(bag);
  EXPECT_NE(e.find("talker.mcap"), std::string::npos) << e;
  EXPECT_TRUE(e.find("zstd") != std::string::npos || e.find("CRC") != std::string::npos) << e;
  // Not MCAP at all.
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "hello";
  EXPECT_NE(error_reading(bag).find("not an MCAP file"), std::string::npos);
}

TEST_F(Rosbag2Bad, a_topic_of_the_wrong_type_is_named_and_undecodable_messages_are_counted)
{
  const auto bag = dir_ / "wrong_types";
  {
    BagWriter w(bag, Storage::sqlite3);
    w.add_topic({"/fabl/behaviors", "fabl_idl/msg/Behavior", "cdr", "", "", 0});
    w.add_topic({"/fabl/skeletons", "fabl_idl/msg/SkeletonArray", "cdr", "", "", 0});   // but holding Strings
    for (int i = 0; i < 4; ++i) {w.write("/fabl/skeletons", 100 + i, encode_string("not a skeleton array, far from it " + std::to_string(i)));}
  }
  BagReader reader(bag);
  try {
    fabl_dds_node::choose_skeleton_topic(reader, "/fabl/behaviors", "wrong_types");
    FAIL() << "a Behavior topic was taken for skeletons";
  } catch (const fabl_core::FablError & e) {
    EXPECT_NE(std::string(e.what()).find("/fabl/behaviors is fabl_idl/msg/Behavior, not SkeletonArray"), std::string::npos) << e.what();
  }
  try {
    fabl_dds_node::choose_skeleton_topic(reader, "/nowhere", "wrong_types");
    FAIL();
  } catch (const fabl_core::FablError & e) {
    EXPECT_NE(std::string(e.what()).find("no topic /nowhere; it has:"), std::string::npos) << e.what();
  }
  const auto topic = fabl_dds_node::choose_skeleton_topic(reader, "", "wrong_types");
  std::size_t undecodable = 0, dropped = 0, frames = 0;
  fabl_dds_node::for_each_skeleton_frame(reader, topic, [&](std::int64_t, const auto &) {++frames;}, undecodable, dropped);
  EXPECT_EQ(frames, 0u);
  EXPECT_EQ(undecodable, 4u);
}

namespace
{

// MCAP's bytes by hand (mcap.dev/spec): little-endian integers, uint32-prefixed strings, records as
// <opcode u8><length u64><content>.
struct McapBytes
{
  std::string out{"\x89MCAP0\r\n", 8};
  template<typename T>
  static void put(std::string & s, T v) {s.append(reinterpret_cast<const char *>(&v), sizeof(v));}
  static void put_string(std::string & s, const std::string & v) {put(s, static_cast<std::uint32_t>(v.size())); s += v;}
  void record(std::uint8_t op, const std::string & content)
  {
    out += static_cast<char>(op);
    put(out, static_cast<std::uint64_t>(content.size()));
    out += content;
  }
  void channel(std::uint16_t id, const std::string & topic)
  {
    std::string c;
    put(c, id);
    put(c, std::uint16_t{1});   // schema
    put_string(c, topic);
    put_string(c, "cdr");
    put(c, std::uint32_t{0});   // no metadata
    record(0x04, c);
  }
  void message(std::uint16_t channel, std::uint64_t time)
  {
    std::string c;
    put(c, channel);
    put(c, std::uint32_t{0});
    put(c, time);
    put(c, time);
    c += "payload";
    record(0x05, c);
  }
};

}  // namespace

// Found by fuzzing: a file without its DataEnd record, whose summary (read as data) gave channel 1 a second
// topic, read a message under a topic that was not in the bag's list.
TEST_F(Rosbag2Bad, an_mcap_channel_redefined_as_another_topic_is_an_error)
{
  McapBytes b;
  std::string header;
  McapBytes::put_string(header, "ros2");
  McapBytes::put_string(header, "test");
  b.record(0x01, header);
  std::string schema;
  McapBytes::put(schema, std::uint16_t{1});
  McapBytes::put_string(schema, "std_msgs/msg/String");
  McapBytes::put_string(schema, "ros2msg");
  McapBytes::put_string(schema, "");
  b.record(0x03, schema);
  b.channel(1, "/tf");
  b.message(1, 1000);
  b.channel(1, "/tf");   // a repeat, as writers do: fine
  b.message(1, 1001);
  std::string data_end;
  McapBytes::put(data_end, std::uint32_t{0});
  const auto file = dir_ / "redefined.mcap";
  {
    McapBytes ok = b;
    ok.record(0x0F, data_end);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << ok.out;
    BagReader reader(file);
    EXPECT_EQ(count_messages(reader).at("/tf"), 2u);
    EXPECT_EQ(reader.metadata().message_count, 2u);
  }
  b.channel(1, "/ft");
  b.message(1, 1002);
  b.record(0x0F, data_end);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << b.out;
  const auto e = error_reading(file);
  EXPECT_NE(e.find("redefined.mcap"), std::string::npos) << e;
  EXPECT_NE(e.find("channel 1 is redefined as /ft"), std::string::npos) << e;
}
