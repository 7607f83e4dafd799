#pragma once
/// @file msr_reader.hpp
/// Reader of MSR Action3D skeleton files (`aAA_sSS_eEE_skeleton3D.txt`): lines `x y z c`, 20 lines per
/// frame (Kinect v1 joint order, metres; c a confidence-like value).

#include <string>
#include <vector>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// The files carry no timestamps; frames are numbered at the Kinect v1 rate.
constexpr double kMsrFrameRate = 30.0;
constexpr int kMsrJoints = 20;

/// Reads one file; all-zero frames (the tracker lost the person) are dropped.
/// @throws ParseError naming the file and line: missing file, wrong field count, non-numeric or non-finite
/// value, a truncated last frame, or no frame with data.
SkeletonSequence read_msr_sequence(const std::string & path, double frame_rate = kMsrFrameRate);

/// The 20 MSR Action3D actions, a01..a20.
std::vector<std::string> msr_action_names();

/// Reads `aAA_sSS_eEE_skeleton3D.txt` from @p directory (the MSRAction3DSkeletonReal3D folder). When
/// @p list_file is given, only the sequences it names (one id `aAA_sSS_eEE` per line) are read. A recording
/// without any frame with data is skipped and its id added to @p skipped (when given).
/// @throws ParseError for a missing directory or a malformed file.
Dataset read_msr_dataset(const std::string & directory, const JointLayout & layout,
  const std::string & list_file = "", std::vector<std::string> * skipped = nullptr);

}  // namespace fabl_core
