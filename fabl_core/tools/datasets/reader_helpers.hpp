#pragma once
// Internal: pieces every data-set reader needs.

#include <algorithm>
#include <filesystem>
#include <regex>
#include <vector>

#include "fabl_core/errors.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core::detail
{

/// Largest subject, action or repetition number a file name or manifest may give: far beyond any data
/// set, and far inside an int.
constexpr long kMaxRecordingNumber = 1000000;

/// The digits @p text (from a file name matched by a pattern of \d+) as a number in 0..kMaxRecordingNumber;
/// fails naming @p path and @p what rather than letting std::stoi throw without a name.
inline int recording_number(const std::string & text, const std::string & path, const char * what)
{
  if (text.empty() || text.size() > 7 || text.find_first_not_of("0123456789") != std::string::npos ||
    std::stol(text) > kMaxRecordingNumber)
  {
    throw ParseError(path, 0, std::string(what) + " number '" + text + "' is not a whole number in 0.." +
      std::to_string(kMaxRecordingNumber));
  }
  return static_cast<int>(std::stol(text));
}

/// The regular files in @p directory whose names match @p pattern, sorted (directory order is arbitrary;
/// results must not depend on the file system).
inline std::vector<std::filesystem::path> files_matching(const std::string & directory, const std::regex & pattern)
{
  std::vector<std::filesystem::path> files;
  for (const auto & e : std::filesystem::directory_iterator(directory)) {
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), pattern)) {files.push_back(e.path());}
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// A sequence from x y z per joint per frame, with timestamps frame / @p frame_rate.
inline SkeletonSequence sequence_from_coordinates(const std::vector<double> & coords, int joints, double frame_rate)
{
  SkeletonSequence s;
  s.joint_count = joints;
  const auto frames = static_cast<Eigen::Index>(coords.size()) / (3 * joints);
  s.positions = Eigen::Map<const FrameMatrix>(coords.data(), frames, 3 * joints);
  s.timestamps.resize(static_cast<std::size_t>(frames));
  for (Eigen::Index t = 0; t < frames; ++t) {s.timestamps[static_cast<std::size_t>(t)] = static_cast<double>(t) / frame_rate;}
  return s;
}

}  // namespace fabl_core::detail
