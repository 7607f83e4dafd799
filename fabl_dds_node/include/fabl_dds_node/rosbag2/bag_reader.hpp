#pragma once
// Reads a rosbag2 bag, as `ros2 bag record` writes it: a folder with metadata.yaml and one or more .db3
// (sqlite3) or .mcap files; a lone .db3 or .mcap file is read too (its topics then come from the file).

#include <filesystem>
#include <memory>

#include "fabl_dds_node/rosbag2/bag_types.hpp"

namespace fabl_dds_node::rosbag2
{

class StorageReader;

class BagReader
{
public:
  /// Opens the bag; throws BagError naming the file for a missing or unreadable metadata.yaml, an unknown
  /// storage or compression, or a storage file that is not what it claims to be.
  explicit BagReader(const std::filesystem::path & bag);
  ~BagReader();
  BagReader(const BagReader &) = delete;
  BagReader & operator=(const BagReader &) = delete;

  /// From metadata.yaml (or, for a lone file, from the file's own tables).
  const BagMetadata & metadata() const {return metadata_;}
  /// The topic of this name, or nullptr.
  const TopicInfo * topic(const std::string & name) const;

  /// The next message, file by file (split bags in their order), each file's messages by timestamp.
  /// False at the end. Throws BagError for a corrupt file, naming it and the place.
  bool next(BagMessage & message);

private:
  void open_file(std::size_t index);

  std::filesystem::path folder_;
  BagMetadata metadata_;
  std::size_t file_{0};
  std::unique_ptr<StorageReader> storage_;
};

}  // namespace fabl_dds_node::rosbag2
