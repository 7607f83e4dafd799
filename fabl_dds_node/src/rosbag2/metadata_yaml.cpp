// rosbag2's metadata.yaml: the key rosbag2_bagfile_information and its fields, as rosbag2 writes them
// (versions 4 to 9 share the fields read here; `files` and `custom_data` came with later versions).


#include <yaml-cpp/yaml.h>

#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{

const char * storage_name(Storage s)
{
  return s == Storage::mcap ? "mcap" : "sqlite3";
}

Storage parse_storage(const std::string & identifier, const std::string & where)
{
  if (identifier == "sqlite3") {return Storage::sqlite3;}
  if (identifier == "mcap") {return Storage::mcap;}
  throw BagError(where + ": storage_identifier '" + identifier + "' is not supported (sqlite3 or mcap)");
}

namespace
{

template<typename T>
T required(const YAML::Node & node, const char * key, const std::string & where)
{
  const auto v = node[key];
  if (!v) {throw BagError(where + ": key '" + key + "' is missing");}
  try {
    return v.as<T>();
  } catch (const YAML::Exception &) {
    throw BagError(where + ": key '" + key + "' has a value of the wrong kind (line " +
            std::to_string(v.Mark().line + 1) + ")");
  }
}

template<typename T>
T optional(const YAML::Node & node, const char * key, T fallback, const std::string & where)
{
  return node[key] ? required<T>(node, key, where) : fallback;
}

}  // namespace

BagMetadata read_metadata_yaml(const std::filesystem::path & file)
{
  const std::string where = file.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile &) {
    throw BagError(where + ": cannot be opened (a rosbag2 bag is a folder with metadata.yaml)");
  } catch (const YAML::Exception & e) {
    throw BagError(where + ": not YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  const auto info = root["rosbag2_bagfile_information"];
  if (!info || !info.IsMap()) {throw BagError(where + ": key 'rosbag2_bagfile_information' is missing");}
  BagMetadata m;
  m.version = required<int>(info, "version", where);
  m.storage = parse_storage(required<std::string>(info, "storage_identifier", where), where);
  m.starting_time_ns = required<std::int64_t>(info["starting_time"], "nanoseconds_since_epoch", where);
  m.duration_ns = required<std::int64_t>(info["duration"], "nanoseconds", where);
  m.message_count = required<std::uint64_t>(info, "message_count", where);
  m.compression_format = optional<std::string>(info, "compression_format", "", where);
  m.compression_mode = optional<std::string>(info, "compression_mode", "", where);
  for (const auto & p : info["relative_file_paths"]) {m.relative_file_paths.push_back(p.as<std::string>());}
  if (m.relative_file_paths.empty()) {throw BagError(where + ": relative_file_paths is empty");}
  for (const auto & t : info["topics_with_message_count"]) {
    const auto md = t["topic_metadata"];
    TopicInfo topic;
    topic.name = required<std::string>(md, "name", where);
    topic.type = required<std::string>(md, "type", where);
    topic.serialization_format = required<std::string>(md, "serialization_format", where);
    topic.offered_qos_profiles = optional<std::string>(md, "offered_qos_profiles", "", where);
    topic.type_description_hash = optional<std::string>(md, "type_description_hash", "", where);
    topic.message_count = required<std::uint64_t>(t, "message_count", where);
    m.topics.push_back(std::move(topic));
  }
  return m;
}

std::string metadata_yaml(const BagMetadata & m, bool top_level)
{
  YAML::Emitter out;
  if (top_level) {out << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value;}
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << m.version;
  out << YAML::Key << "storage_identifier" << YAML::Value << storage_name(m.storage);
  out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
      << m.duration_ns << YAML::EndMap;
  out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
      << YAML::Value << m.starting_time_ns << YAML::EndMap;
  out << YAML::Key << "message_count" << YAML::Value << m.message_count;
  out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const auto & t : m.topics) {
    out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << t.name;
    out << YAML::Key << "type" << YAML::Value << t.type;
    out << YAML::Key << "serialization_format" << YAML::Value << t.serialization_format;
    out << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted << t.offered_qos_profiles;
    out << YAML::Key << "type_description_hash" << YAML::Value << YAML::DoubleQuoted << t.type_description_hash;
    out << YAML::EndMap << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << m.compression_format;
  out << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << m.compression_mode;
  out << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq;
  for (const auto & p : m.relative_file_paths) {out << p;}
  out << YAML::EndSeq;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const auto & p : m.relative_file_paths) {
    // One file per bag from this writer, so the file's figures are the bag's.
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << p;
    out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
        << YAML::Value << m.starting_time_ns << YAML::EndMap;
    out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
        << m.duration_ns << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << m.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "custom_data" << YAML::Value << YAML::Null;
  out << YAML::EndMap;
  if (top_level) {out << YAML::EndMap;}
  return std::string(out.c_str()) + "\n";
}

}  // namespace fabl_dds_node::rosbag2
