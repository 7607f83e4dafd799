#include "fabl_dds_node/log_text.hpp"

#include <algorithm>
#include <cstdio>

namespace fabl_dds_node
{

std::string log_text(const std::string & text, std::size_t max_length)
{
  std::string out;
  const std::size_t n = std::min(text.size(), max_length);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    }
  }
  if (text.size() > max_length) {out += "... (" + std::to_string(text.size()) + " bytes)";}
  return out;
}

}  // namespace fabl_dds_node
