#pragma once
// The two storages behind BagReader and BagWriter: one file each.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fabl_dds_node/rosbag2/bag_types.hpp"

namespace fabl_dds_node::rosbag2
{

class StorageReader
{
public:
  virtual ~StorageReader() = default;
  /// The file's own topics, with the number of messages it holds of each.
  virtual std::vector<TopicInfo> topics() const = 0;
  /// The next message by timestamp; false at the end.
  virtual bool next(BagMessage & message) = 0;
};

class StorageWriter
{
public:
  virtual ~StorageWriter() = default;
  virtual void add_topic(const TopicInfo & topic) = 0;   ///< with its message_definition
  virtual void write(std::size_t topic_index, const BagMessage & message) = 0;
  /// Finishes the file; `metadata` is the bag's, for the copy each storage keeps.
  virtual void close(const BagMetadata & metadata) = 0;
};

std::unique_ptr<StorageReader> open_sqlite3_reader(const std::filesystem::path & file);
std::unique_ptr<StorageReader> open_mcap_reader(const std::filesystem::path & file);
std::unique_ptr<StorageWriter> open_sqlite3_writer(const std::filesystem::path & file);
std::unique_ptr<StorageWriter> open_mcap_writer(const std::filesystem::path & file);

/// metadata.yaml of the folder; throws BagError naming the file and the key.
BagMetadata read_metadata_yaml(const std::filesystem::path & file);
/// metadata.yaml's text as rosbag2 writes it (version 7 fields); without the top-level
/// rosbag2_bagfile_information key when not `top_level` (the copy inside a storage file).
std::string metadata_yaml(const BagMetadata & m, bool top_level = true);

}  // namespace fabl_dds_node::rosbag2
