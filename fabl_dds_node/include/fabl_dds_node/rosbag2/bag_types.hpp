#pragma once
// What a rosbag2 bag holds, independent of its storage (sqlite3 or MCAP): topics, serialized messages and
// the bag's metadata.yaml. Messages stay serialized (CDR with its 4-byte encapsulation, as on the wire); the
// caller decodes them with the type it expects.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fabl_dds_node::rosbag2
{

/// Every failure to read or write a bag; the message names the bag's file and what is wrong there.
class BagError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

enum class Storage {sqlite3, mcap};
/// "sqlite3" or "mcap", as metadata.yaml's storage_identifier spells them.
const char * storage_name(Storage s);
/// The inverse; throws BagError naming `where` for any other identifier.
Storage parse_storage(const std::string & identifier, const std::string & where);

struct TopicInfo
{
  std::string name;                       ///< e.g. "/fabl/skeletons"
  std::string type;                       ///< e.g. "fabl_idl/msg/SkeletonArray"
  std::string serialization_format{"cdr"};
  std::string offered_qos_profiles;       ///< rosbag2's YAML list of QoS profiles (may be empty)
  std::string type_description_hash;      ///< RIHS01_… or empty
  std::uint64_t message_count{0};
  /// The type's definition as the bag stores it (encoding ros2msg: the .msg text and those of the types it
  /// uses); empty when the bag holds none. Written as the MCAP schema and into sqlite3's message_definitions.
  std::string message_definition;
};

struct BagMessage
{
  std::string topic;
  std::int64_t timestamp_ns{0};           ///< receive time, nanoseconds since the epoch
  std::vector<std::uint8_t> data;         ///< serialized, with the CDR encapsulation header
};

/// The fields of rosbag2's metadata.yaml (rosbag2_bagfile_information) that this workspace reads and writes.
struct BagMetadata
{
  int version{7};
  Storage storage{Storage::sqlite3};
  std::int64_t starting_time_ns{0};
  std::int64_t duration_ns{0};
  std::uint64_t message_count{0};
  std::vector<TopicInfo> topics;
  std::vector<std::string> relative_file_paths;
  std::string compression_format;         ///< whole-file compression ("" = none; only "" is supported)
  std::string compression_mode;
};

}  // namespace fabl_dds_node::rosbag2
