#pragma once
// Writes a rosbag2 bag that ROS 2's `ros2 bag info` and `ros2 bag play` accept: a new folder with
// metadata.yaml (version 7, as rosbag2 writes it) and one storage file, `<folder name>_0.db3` (rosbag2's
// sqlite3 schema) or `<folder name>_0.mcap` (profile ros2, zstd-compressed chunks, indexed summary).

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "fabl_dds_node/rosbag2/bag_types.hpp"

namespace fabl_dds_node::rosbag2
{

class StorageWriter;

class BagWriter
{
public:
  /// Creates `folder` (which must not exist, as with `ros2 bag record -o`); throws BagError otherwise.
  BagWriter(const std::filesystem::path & folder, Storage storage);
  ~BagWriter();   ///< closes, if close() was not called (errors then go to stderr)
  BagWriter(const BagWriter &) = delete;
  BagWriter & operator=(const BagWriter &) = delete;

  /// Declares a topic before its first message. Its `message_definition` (fabl_idl::ros2msg_definition())
  /// becomes the type's schema, so that tools can decode the bag without the type installed.
  void add_topic(const TopicInfo & topic);
  /// Appends one serialized message (CDR with encapsulation) of a declared topic.
  void write(const std::string & topic, std::int64_t timestamp_ns, const std::vector<std::uint8_t> & data);
  /// Finishes the storage file and writes metadata.yaml. Throws BagError; idempotent.
  void close();

  const BagMetadata & metadata() const {return metadata_;}

private:
  std::filesystem::path folder_;
  BagMetadata metadata_;
  std::map<std::string, std::size_t> topic_index_;
  std::unique_ptr<StorageWriter> storage_;
  std::int64_t last_ns_{0};
  bool closed_{false};
};

}  // namespace fabl_dds_node::rosbag2
