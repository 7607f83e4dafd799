#pragma once
// Internal: pieces every data-set reader needs.

#include <algorithm>
#include <filesystem>
#include <regex>
#include <vector>

#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core::detail
{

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
