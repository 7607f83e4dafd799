#include "fabl_dds_node/rosbag2/bag_reader.hpp"

#include <algorithm>

#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{
namespace
{

std::unique_ptr<StorageReader> open_reader(Storage storage, const std::filesystem::path & file)
{
  return storage == Storage::mcap ? open_mcap_reader(file) : open_sqlite3_reader(file);
}

}  // namespace

BagReader::BagReader(const std::filesystem::path & bag)
{
  if (std::filesystem::is_regular_file(bag)) {
    // A lone storage file: its kind from its extension, its topics from itself.
    const auto ext = bag.extension().string();
    if (ext != ".db3" && ext != ".mcap") {
      throw BagError(bag.string() + ": not a bag (a folder with metadata.yaml, or a .db3 or .mcap file)");
    }
    folder_ = bag.parent_path();
    metadata_.storage = ext == ".mcap" ? Storage::mcap : Storage::sqlite3;
    metadata_.relative_file_paths = {bag.filename().string()};
    open_file(0);
    metadata_.topics = storage_->topics();
    for (const auto & t : metadata_.topics) {metadata_.message_count += t.message_count;}
    return;
  }
  if (!std::filesystem::is_directory(bag)) {throw BagError(bag.string() + ": no such bag (folder or file)");}
  folder_ = bag;
  metadata_ = read_metadata_yaml(bag / "metadata.yaml");
  if (!metadata_.compression_format.empty()) {
    throw BagError((bag / "metadata.yaml").string() + ": compression_format '" + metadata_.compression_format +
            "' (whole-file compression) is not supported; decompress the bag first (ros2 bag convert)");
  }
  open_file(0);
  // metadata.yaml has no definitions; the storage file has them.
  for (const auto & stored : storage_->topics()) {
    for (auto & t : metadata_.topics) {
      if (t.name == stored.name && t.type == stored.type) {t.message_definition = stored.message_definition;}
    }
  }
}

BagReader::~BagReader() = default;

const TopicInfo * BagReader::topic(const std::string & name) const
{
  const auto it = std::find_if(metadata_.topics.begin(), metadata_.topics.end(),
      [&](const TopicInfo & t) {return t.name == name;});
  return it == metadata_.topics.end() ? nullptr : &*it;
}

void BagReader::open_file(std::size_t index)
{
  file_ = index;
  storage_.reset();
  if (index < metadata_.relative_file_paths.size()) {
    storage_ = open_reader(metadata_.storage, folder_ / metadata_.relative_file_paths[index]);
  }
}

bool BagReader::next(BagMessage & message)
{
  while (storage_) {
    if (storage_->next(message)) {return true;}
    open_file(file_ + 1);
  }
  return false;
}

}  // namespace fabl_dds_node::rosbag2
