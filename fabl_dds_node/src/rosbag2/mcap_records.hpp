#pragma once
// The bytes of MCAP (https://mcap.dev/spec, major version 0): little-endian integers, strings and byte
// arrays with a uint32 length, maps with a uint32 byte length, records as <opcode u8><length u64><content>.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fabl_dds_node/rosbag2/bag_types.hpp"

namespace fabl_dds_node::rosbag2::mcap
{

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "MCAP is little-endian; this code copies integers as they are");

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t
{
  header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05, chunk = 0x06,
  message_index = 0x07, chunk_index = 0x08, attachment = 0x09, attachment_index = 0x0A, statistics = 0x0B,
  metadata = 0x0C, metadata_index = 0x0D, summary_offset = 0x0E, data_end = 0x0F,
};

/// Reads fields from a record's content; every read checks the bounds and throws BagError naming `where`
/// (the file and the record's offset).
class Cursor
{
public:
  Cursor(const std::uint8_t * data, std::size_t size, const std::string & where)
  : p_(data), end_(data + size), where_(where) {}

  template<typename T>
  T integer()
  {
    need(sizeof(T), "an integer");
    T v{};
    std::memcpy(&v, p_, sizeof(T));   // the format and every supported CPU are little-endian
    p_ += sizeof(T);
    return v;
  }
  std::string string()
  {
    const auto n = integer<std::uint32_t>();
    need(n, "a string");
    std::string s(reinterpret_cast<const char *>(p_), n);
    p_ += n;
    return s;
  }
  /// A length-prefixed part (uint32 or uint64 prefix) as its own cursor.
  template<typename Length>
  Cursor part(const char * what)
  {
    const auto n = integer<Length>();
    need(n, what);
    Cursor c(p_, static_cast<std::size_t>(n), where_);
    p_ += n;
    return c;
  }
  const std::uint8_t * here() const {return p_;}
  std::size_t left() const {return static_cast<std::size_t>(end_ - p_);}
  bool done() const {return p_ == end_;}
  void skip_rest() {p_ = end_;}
  const std::string & where() const {return where_;}

private:
  void need(std::uint64_t n, const char * what) const
  {
    if (n > left()) {
      throw BagError(where_ + ": " + what + " of " + std::to_string(n) + " bytes runs past the end of its record (" +
              std::to_string(left()) + " left)");
    }
  }
  const std::uint8_t * p_;
  const std::uint8_t * end_;
  std::string where_;
};

/// Builds a record's content.
class Bytes
{
public:
  template<typename T>
  Bytes & integer(T v)
  {
    const auto at = b_.size();
    b_.resize(at + sizeof(T));
    std::memcpy(b_.data() + at, &v, sizeof(T));
    return *this;
  }
  Bytes & string(const std::string & s)
  {
    integer(static_cast<std::uint32_t>(s.size()));
    return raw(s.data(), s.size());
  }
  Bytes & raw(const void * data, std::size_t n)
  {
    const auto * p = static_cast<const std::uint8_t *>(data);
    b_.insert(b_.end(), p, p + n);
    return *this;
  }
  /// Appends a whole record: opcode, content length, content.
  Bytes & record(std::uint8_t op, const Bytes & content)
  {
    integer(op);
    integer(static_cast<std::uint64_t>(content.size()));
    return raw(content.data(), content.size());
  }
  const std::uint8_t * data() const {return b_.data();}
  std::size_t size() const {return b_.size();}
  void clear() {b_.clear();}
  std::vector<std::uint8_t> & vector() {return b_;}

private:
  std::vector<std::uint8_t> b_;
};

}  // namespace fabl_dds_node::rosbag2::mcap
