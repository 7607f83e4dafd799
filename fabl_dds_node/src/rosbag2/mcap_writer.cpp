// Writes an MCAP file as rosbag2's MCAP storage does: profile ros2, one schema (ros2msg) per type and one
// channel (cdr) per topic, messages in zstd-compressed chunks, each followed by its message indexes, and a
// summary (schemas, channels, statistics, chunk indexes, metadata index) that indexed readers start from.

#include <zlib.h>
#include <zstd.h>

#include <fstream>
#include <map>

#include "mcap_records.hpp"
#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{
namespace
{

constexpr std::size_t kChunkBytes = 768 * 1024;   // rosbag2's (libmcap's) default chunk size
constexpr int kZstdLevel = 1;                      // recording runs live: the fastest level

class McapWriter : public StorageWriter
{
public:
  explicit McapWriter(const std::filesystem::path & file)
  : file_(file.string()), out_(file, std::ios::binary | std::ios::trunc)
  {
    if (!out_) {throw BagError(file_ + ": cannot be created");}
    put(mcap::kMagic, sizeof(mcap::kMagic));
    mcap::Bytes h;
    h.string("ros2").string("fabl_dds_node rosbag2 writer");
    emit(mcap::header, h);
  }

  void add_topic(const TopicInfo & t) override
  {
    if (channels_.size() >= 0xffff) {throw BagError(file_ + ": more than 65535 topics");}
    auto schema = schema_ids_.find(t.type);
    if (schema == schema_ids_.end()) {
      const auto id = static_cast<std::uint16_t>(schema_ids_.size() + 1);
      mcap::Bytes s;
      s.integer(id).string(t.type).string("ros2msg").string(t.message_definition);
      schema = schema_ids_.emplace(t.type, id).first;
      schema_records_.push_back(s);
      emit(mcap::schema, s);
    }
    const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
    mcap::Bytes meta;
    meta.string("offered_qos_profiles").string(t.offered_qos_profiles);
    meta.string("topic_type_hash").string(t.type_description_hash);
    mcap::Bytes c;
    c.integer(id).integer(schema->second).string(t.name).string(t.serialization_format);
    c.integer(static_cast<std::uint32_t>(meta.size())).raw(meta.data(), meta.size());
    channel_records_.push_back(c);
    emit(mcap::channel, c);
    channels_.push_back(ChannelState{});
  }

  void write(std::size_t topic_index, const BagMessage & m) override
  {
    auto & ch = channels_.at(topic_index);
    const auto id = static_cast<std::uint16_t>(topic_index + 1);
    const auto t = static_cast<std::uint64_t>(m.timestamp_ns);
    mcap::Bytes content;
    content.integer(id).integer(ch.sequence++).integer(t).integer(t).raw(m.data.data(), m.data.size());
    if (chunk_.size() == 0) {chunk_start_ = chunk_end_ = t;}
    chunk_start_ = std::min(chunk_start_, t);
    chunk_end_ = std::max(chunk_end_, t);
    chunk_index_[id].emplace_back(t, chunk_.size());
    chunk_.record(mcap::message, content);
    ++ch.count;
    ++message_count_;
    if (message_count_ == 1) {start_ = end_ = t;}
    start_ = std::min(start_, t);
    end_ = std::max(end_, t);
    if (chunk_.size() >= kChunkBytes) {flush_chunk();}
  }

  void close(const BagMetadata & metadata) override
  {
    flush_chunk();
    // rosbag2 keeps metadata.yaml in the file as a Metadata record named rosbag2.
    mcap::Bytes meta_map;
    meta_map.string("serialized_metadata").string(metadata_yaml(metadata, false));
    mcap::Bytes md;
    md.string("rosbag2").integer(static_cast<std::uint32_t>(meta_map.size())).raw(meta_map.data(), meta_map.size());
    const auto metadata_offset = written_;
    emit(mcap::metadata, md);
    const auto metadata_length = written_ - metadata_offset;
    emit(mcap::data_end, mcap::Bytes().integer(std::uint32_t{0}));   // no data-section CRC (allowed: 0)

    const auto summary_start = written_;
    std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
    const auto group = [&](std::uint8_t op, const std::vector<mcap::Bytes> & records) {
        if (records.empty()) {return;}
        const auto start = written_;
        for (const auto & r : records) {emit(op, r);}
        groups.emplace_back(op, start, written_ - start);
      };
    group(mcap::schema, schema_records_);
    group(mcap::channel, channel_records_);
    mcap::Bytes st;
    st.integer(message_count_).integer(static_cast<std::uint16_t>(schema_records_.size()))
    .integer(static_cast<std::uint32_t>(channels_.size())).integer(std::uint32_t{0}).integer(std::uint32_t{1})
    .integer(static_cast<std::uint32_t>(chunk_indexes_.size())).integer(start_).integer(end_);
    mcap::Bytes counts;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      counts.integer(static_cast<std::uint16_t>(i + 1)).integer(channels_[i].count);
    }
    st.integer(static_cast<std::uint32_t>(counts.size())).raw(counts.data(), counts.size());
    group(mcap::statistics, {st});
    group(mcap::chunk_index, chunk_indexes_);
    mcap::Bytes mi;
    mi.integer(static_cast<std::uint64_t>(metadata_offset)).integer(static_cast<std::uint64_t>(metadata_length)).string("rosbag2");
    group(mcap::metadata_index, {mi});
    const auto summary_offset_start = written_;
    for (const auto & [op, start, length] : groups) {
      emit(mcap::summary_offset, mcap::Bytes().integer(op).integer(start).integer(length));
    }
    emit(mcap::footer, mcap::Bytes().integer(static_cast<std::uint64_t>(summary_start))
      .integer(static_cast<std::uint64_t>(summary_offset_start)).integer(std::uint32_t{0}));
    put(mcap::kMagic, sizeof(mcap::kMagic));
    out_.close();
    if (!out_) {throw BagError(file_ + ": writing failed (disk full?)");}
  }

private:
  struct ChannelState
  {
    std::uint32_t sequence{0};
    std::uint64_t count{0};
  };

  void put(const void * data, std::size_t n)
  {
    out_.write(static_cast<const char *>(data), static_cast<std::streamsize>(n));
    if (!out_) {throw BagError(file_ + ": writing failed (disk full?)");}
    written_ += n;
  }
  void emit(std::uint8_t op, const mcap::Bytes & content)
  {
    mcap::Bytes r;
    r.record(op, content);
    put(r.data(), r.size());
  }

  void flush_chunk()
  {
    if (chunk_.size() == 0) {return;}
    std::vector<std::uint8_t> packed(ZSTD_compressBound(chunk_.size()));
    const auto n = ZSTD_compress(packed.data(), packed.size(), chunk_.data(), chunk_.size(), kZstdLevel);
    if (ZSTD_isError(n)) {throw BagError(file_ + ": zstd: " + ZSTD_getErrorName(n));}
    const auto crc = static_cast<std::uint32_t>(::crc32(0L, chunk_.data(), static_cast<uInt>(chunk_.size())));
    mcap::Bytes c;
    c.integer(chunk_start_).integer(chunk_end_).integer(static_cast<std::uint64_t>(chunk_.size())).integer(crc)
    .string("zstd").integer(static_cast<std::uint64_t>(n)).raw(packed.data(), n);
    const auto chunk_offset = written_;
    emit(mcap::chunk, c);
    const auto chunk_length = written_ - chunk_offset;
    const auto index_start = written_;
    mcap::Bytes offsets;
    for (const auto & [id, entries] : chunk_index_) {
      offsets.integer(id).integer(static_cast<std::uint64_t>(written_));
      mcap::Bytes mi;
      mi.integer(id).integer(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto & [t, at] : entries) {mi.integer(t).integer(static_cast<std::uint64_t>(at));}
      emit(mcap::message_index, mi);
    }
    mcap::Bytes ci;
    ci.integer(chunk_start_).integer(chunk_end_).integer(static_cast<std::uint64_t>(chunk_offset))
    .integer(static_cast<std::uint64_t>(chunk_length)).integer(static_cast<std::uint32_t>(offsets.size()))
    .raw(offsets.data(), offsets.size()).integer(static_cast<std::uint64_t>(written_ - index_start))
    .string("zstd").integer(static_cast<std::uint64_t>(n)).integer(static_cast<std::uint64_t>(chunk_.size()));
    chunk_indexes_.push_back(ci);
    chunk_.clear();
    chunk_index_.clear();
  }

  std::string file_;
  std::ofstream out_;
  std::uint64_t written_{0};
  std::map<std::string, std::uint16_t> schema_ids_;
  std::vector<mcap::Bytes> schema_records_, channel_records_, chunk_indexes_;
  std::vector<ChannelState> channels_;
  mcap::Bytes chunk_;
  std::uint64_t chunk_start_{0}, chunk_end_{0};
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::size_t>>> chunk_index_;
  std::uint64_t message_count_{0}, start_{0}, end_{0};
};

}  // namespace

std::unique_ptr<StorageWriter> open_mcap_writer(const std::filesystem::path & file)
{
  return std::make_unique<McapWriter>(file);
}

}  // namespace fabl_dds_node::rosbag2
