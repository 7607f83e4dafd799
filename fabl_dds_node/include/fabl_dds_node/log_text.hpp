#pragma once
/// @file log_text.hpp
/// Text from the wire, made safe for a log line: a string a sender chose (a command, a label, a frame id)
/// must not forge log lines (newlines, terminal escapes) nor flood the log (length).

#include <cstddef>
#include <string>

namespace fabl_dds_node
{

/// Longest piece of wire text a log line quotes.
inline constexpr std::size_t kMaxLoggedText = 64;

/// @p text with control characters and bytes outside printable ASCII written as \xNN (backslash as \\),
/// cut to @p max_length characters of the original with "... (N bytes)" after.
std::string log_text(const std::string & text, std::size_t max_length = kMaxLoggedText);

}  // namespace fabl_dds_node
