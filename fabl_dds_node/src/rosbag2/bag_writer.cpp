#include "fabl_dds_node/rosbag2/bag_writer.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>

#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{

BagWriter::BagWriter(const std::filesystem::path & folder, Storage storage)
: folder_(folder)
{
  if (std::filesystem::exists(folder)) {
    throw BagError(folder.string() + ": already exists (a bag is written to a new folder)");
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) {throw BagError(folder.string() + ": cannot be created: " + ec.message());}
  metadata_.storage = storage;
  const auto name = std::filesystem::absolute(folder).lexically_normal().filename().string();
  const auto file = (name.empty() ? std::string("bag") : name) + (storage == Storage::mcap ? "_0.mcap" : "_0.db3");
  metadata_.relative_file_paths = {file};
  storage_ = storage == Storage::mcap ? open_mcap_writer(folder / file) : open_sqlite3_writer(folder / file);
}

BagWriter::~BagWriter()
{
  try {
    close();
  } catch (const std::exception & e) {
    std::cerr << "[rosbag2] error: " << e.what() << "\n";
  }
}

void BagWriter::add_topic(const TopicInfo & topic)
{
  if (closed_) {throw BagError(folder_.string() + ": the bag is closed");}
  if (topic_index_.count(topic.name)) {throw BagError(folder_.string() + ": topic " + topic.name + " added twice");}
  TopicInfo t = topic;
  t.message_count = 0;
  storage_->add_topic(t);
  topic_index_[t.name] = metadata_.topics.size();
  metadata_.topics.push_back(std::move(t));
}

void BagWriter::write(const std::string & topic, std::int64_t timestamp_ns, const std::vector<std::uint8_t> & data)
{
  if (closed_) {throw BagError(folder_.string() + ": the bag is closed");}
  const auto it = topic_index_.find(topic);
  if (it == topic_index_.end()) {throw BagError(folder_.string() + ": topic " + topic + " was not added");}
  BagMessage m;
  m.topic = topic;
  m.timestamp_ns = timestamp_ns;
  m.data = data;
  storage_->write(it->second, m);
  ++metadata_.topics[it->second].message_count;
  if (metadata_.message_count == 0) {
    metadata_.starting_time_ns = timestamp_ns;
    last_ns_ = timestamp_ns;
  }
  metadata_.starting_time_ns = std::min(metadata_.starting_time_ns, timestamp_ns);
  last_ns_ = std::max(last_ns_, timestamp_ns);
  metadata_.duration_ns = last_ns_ - metadata_.starting_time_ns;
  ++metadata_.message_count;
}

void BagWriter::close()
{
  if (closed_) {return;}
  closed_ = true;
  storage_->close(metadata_);
  storage_.reset();
  const auto path = folder_ / "metadata.yaml";
  std::ofstream out(path);
  out << metadata_yaml(metadata_);
  out.close();
  if (!out) {throw BagError(path.string() + ": cannot be written");}
}

}  // namespace fabl_dds_node::rosbag2
