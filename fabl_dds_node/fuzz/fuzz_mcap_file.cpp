// An MCAP file of any content, read through as fabl_replay --bag reads a lone file: each failure a BagError
// naming the file, never a crash, a hang or an allocation the file's claims alone would size.
#include <unistd.h>

#include <fstream>
#include <string>

#include "fabl_dds_node/rosbag2/bag_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const std::string path = "/tmp/fabl_fuzz_mcap_" + std::to_string(::getpid()) + ".mcap";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
  }
  try {
    fabl_dds_node::rosbag2::BagReader reader(path);
    fabl_dds_node::rosbag2::BagMessage m;
    std::size_t n = 0;
    while (reader.next(m)) {
      if (reader.topic(m.topic) == nullptr) {std::abort();}   // every message of a declared topic
      ++n;
    }
    if (n != reader.metadata().message_count) {std::abort();}
  } catch (const fabl_dds_node::rosbag2::BagError & e) {
    if (std::string(e.what()).find(path) == std::string::npos) {std::abort();}
  }
  return 0;
}
