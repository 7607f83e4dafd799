// Reads an MCAP file as rosbag2 writes it (profile ros2): a linear scan of the data section, chunks
// decompressed (zstd, lz4 or none) and checked against their CRC. The summary section is not needed for
// that and is not read.

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "mcap_records.hpp"
#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{
namespace
{

// A chunk claiming more than this is treated as corrupt rather than allocated (rosbag2 writes 768 KiB).
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;

std::vector<std::uint8_t> decompress(const std::string & compression, const std::uint8_t * data, std::size_t size,
  std::uint64_t uncompressed_size, const std::string & where)
{
  if (compression != "" && compression != "zstd" && compression != "lz4") {
    throw BagError(where + ": chunk compression '" + compression + "' is not supported (zstd, lz4 or none)");
  }
  // The claimed size is checked against what the data can hold before anything is allocated for it.
  // zstd: the frame's own content size must agree, and no chunk is taken to compress better than 4096:1
  // plus 1 MiB (what rosbag2 writes compresses some 3-10:1), so that a few forged bytes cannot claim a GiB.
  std::uint64_t bound = size;
  if (compression == "zstd") {
    const auto declared = ZSTD_getFrameContentSize(data, size);
    bound = declared == ZSTD_CONTENTSIZE_ERROR || (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size) ?
      0 : 4096ull * size + (1ull << 20);
  } else if (compression == "lz4") {
    bound = 255ull * size + 64;   // LZ4's largest ratio
  }
  if (uncompressed_size > std::min<std::uint64_t>(bound, kMaxChunkBytes) || (compression.empty() && size != uncompressed_size)) {
    throw BagError(where + ": a " + (compression.empty() ? "plain" : compression) + " chunk of " + std::to_string(size) +
            " bytes cannot hold the " + std::to_string(uncompressed_size) + " it claims (corrupt)");
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(uncompressed_size));
  if (compression.empty()) {
    std::copy(data, data + size, out.begin());
  } else if (compression == "zstd") {
    const auto n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n) || n != out.size()) {
      throw BagError(where + ": the zstd chunk does not decompress" +
              (ZSTD_isError(n) ? std::string(" (") + ZSTD_getErrorName(n) + ")" : " to its stated size"));
    }
  } else {
    LZ4F_dctx * ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {throw BagError(where + ": lz4 context");}
    std::size_t dst = out.size(), src = size;
    const auto rc = LZ4F_decompress(ctx, out.data(), &dst, data, &src, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(rc) || rc != 0 || dst != out.size()) {
      throw BagError(where + ": the lz4 chunk does not decompress to its stated size");
    }
  }
  return out;
}

class McapReader : public StorageReader
{
public:
  explicit McapReader(const std::filesystem::path & file)
  : file_(file.string())
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) {throw BagError(file_ + ": cannot be opened");}
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < sizeof(mcap::kMagic) || !std::equal(std::begin(mcap::kMagic), std::end(mcap::kMagic), bytes.begin())) {
      throw BagError(file_ + ": not an MCAP file (its first 8 bytes are not MCAP's magic)");
    }
    scan(bytes.data() + sizeof(mcap::kMagic), bytes.size() - sizeof(mcap::kMagic), sizeof(mcap::kMagic), false);
    std::stable_sort(messages_.begin(), messages_.end(),
      [](const BagMessage & a, const BagMessage & b) {return a.timestamp_ns < b.timestamp_ns;});
    for (const auto & [id, c] : channels_) {
      TopicInfo t = c.topic;
      t.message_count = counts_[id];
      topics_.push_back(std::move(t));
    }
  }

  std::vector<TopicInfo> topics() const override {return topics_;}

  bool next(BagMessage & m) override
  {
    if (next_ == messages_.size()) {return false;}
    m = std::move(messages_[next_++]);
    return true;
  }

private:
  struct Channel
  {
    TopicInfo topic;
  };

  // Records from `data` (the data section, or a chunk's records when `in_chunk`); `base` is their offset
  // in the file (for a chunk, of the chunk record), for the messages.
  void scan(const std::uint8_t * data, std::size_t size, std::size_t base, bool in_chunk)
  {
    std::size_t at = 0;
    while (at < size) {
      const std::string where = file_ + ": " + (in_chunk ? "in the chunk at offset " + std::to_string(base) + ", " : "") +
        "record at offset " + std::to_string(in_chunk ? at : base + at);
      if (size - at < 9) {throw BagError(where + ": truncated (" + std::to_string(size - at) + " bytes, no record header)");}
      const std::uint8_t op = data[at];
      std::uint64_t length;
      std::memcpy(&length, data + at + 1, sizeof(length));
      if (length > size - at - 9) {
        throw BagError(where + " (opcode 0x" + hex(op) + "): truncated, its " + std::to_string(length) +
                " bytes run past the end (" + std::to_string(size - at - 9) + " left)");
      }
      mcap::Cursor c(data + at + 9, static_cast<std::size_t>(length), where);
      if (!in_chunk && (op == mcap::footer || op == mcap::data_end)) {return;}   // the summary repeats what we have
      record(op, c, base + at);
      at += 9 + static_cast<std::size_t>(length);
    }
    if (!in_chunk) {throw BagError(file_ + ": truncated, the data section has no end (no DataEnd or Footer record)");}
  }

  void record(std::uint8_t op, mcap::Cursor & c, std::size_t offset)
  {
    switch (op) {
      case mcap::header: {
          const auto profile = c.string();
          if (!profile.empty() && profile != "ros2") {
            throw BagError(c.where() + ": profile '" + profile + "', not ros2 (not a rosbag2 file)");
          }
          break;
        }
      case mcap::schema: {
          const auto id = c.integer<std::uint16_t>();
          Schema schema;
          schema.name = c.string();
          const auto encoding = c.string();
          schema.definition = c.string();
          if (encoding != "ros2msg") {schema.definition.clear();}   // ros2idl or none: not a .msg text
          const auto [s, added] = schemas_.emplace(id, schema);
          // A writer may repeat a record (in chunks, in the summary), never give its id a second meaning.
          if (!added && s->second.name != schema.name) {
            throw BagError(c.where() + ": schema " + std::to_string(id) + " is redefined as '" + schema.name +
                    "' (it was '" + s->second.name + "')");
          }
          break;
        }
      case mcap::channel: {
          const auto id = c.integer<std::uint16_t>();
          const auto schema = c.integer<std::uint16_t>();
          Channel ch;
          ch.topic.name = c.string();
          ch.topic.serialization_format = c.string();
          auto meta = c.part<std::uint32_t>("the channel's metadata");
          while (!meta.done()) {
            const auto key = meta.string();
            const auto value = meta.string();
            if (key == "offered_qos_profiles") {ch.topic.offered_qos_profiles = value;}
            if (key == "topic_type_hash") {ch.topic.type_description_hash = value;}
          }
          if (schema != 0) {
            const auto s = schemas_.find(schema);
            if (s == schemas_.end()) {throw BagError(c.where() + ": channel " + ch.topic.name + " names schema " +
                      std::to_string(schema) + ", which comes nowhere before it");}
            ch.topic.type = s->second.name;
            ch.topic.message_definition = s->second.definition;
          }
          const auto [existing, added] = channels_.emplace(id, ch);
          if (!added && (existing->second.topic.name != ch.topic.name || existing->second.topic.type != ch.topic.type)) {
            throw BagError(c.where() + ": channel " + std::to_string(id) + " is redefined as " + ch.topic.name + " (" +
                    ch.topic.type + "); it was " + existing->second.topic.name + " (" + existing->second.topic.type + ")");
          }
          break;
        }
      case mcap::message: {
          const auto id = c.integer<std::uint16_t>();
          c.integer<std::uint32_t>();   // sequence
          BagMessage m;
          m.timestamp_ns = static_cast<std::int64_t>(c.integer<std::uint64_t>());   // log time
          c.integer<std::uint64_t>();   // publish time
          const auto ch = channels_.find(id);
          if (ch == channels_.end()) {
            throw BagError(c.where() + ": a message of channel " + std::to_string(id) + ", which comes nowhere before it");
          }
          m.topic = ch->second.topic.name;
          m.data.assign(c.here(), c.here() + c.left());
          c.skip_rest();
          ++counts_[id];
          messages_.push_back(std::move(m));
          break;
        }
      case mcap::chunk: {
          c.integer<std::uint64_t>();   // message start time
          c.integer<std::uint64_t>();   // message end time
          const auto uncompressed_size = c.integer<std::uint64_t>();
          const auto crc = c.integer<std::uint32_t>();
          const auto compression = c.string();
          auto records = c.part<std::uint64_t>("the chunk's records");
          const auto plain = decompress(compression, records.here(), records.left(), uncompressed_size, c.where());
          if (crc != 0) {
            const auto actual = static_cast<std::uint32_t>(::crc32(0L, plain.data(), static_cast<uInt>(plain.size())));
            if (actual != crc) {throw BagError(c.where() + ": the chunk's CRC does not match its records (corrupt)");}
          }
          scan(plain.data(), plain.size(), offset, true);
          break;
        }
      default:
        break;   // indexes, attachments, metadata: not needed for reading every message in order
    }
  }

  static std::string hex(std::uint8_t v)
  {
    const char * d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }

  std::string file_;
  struct Schema
  {
    std::string name, definition;
  };
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::vector<TopicInfo> topics_;
  std::vector<BagMessage> messages_;
  std::size_t next_{0};
};

}  // namespace

std::unique_ptr<StorageReader> open_mcap_reader(const std::filesystem::path & file)
{
  if (!std::filesystem::is_regular_file(file)) {throw BagError(file.string() + ": no such file");}
  return std::make_unique<McapReader>(file);
}

}  // namespace fabl_dds_node::rosbag2
