#pragma once
/// @file msr_reader.hpp
/// Reader of MSR Action3D skeleton files (`aAA_sSS_eEE_skeleton3D.txt`): lines `x y z c`, 20 lines per
/// frame (Kinect v1 joint order, metres; c a confidence-like value).

#include <string>

#include "fabl_core/skeleton_sequence.hpp"

namespace fabl_core
{

/// The files carry no timestamps; frames are numbered at the Kinect v1 rate.
constexpr double kMsrFrameRate = 30.0;
constexpr int kMsrJoints = 20;

/// Reads one file; all-zero frames (the tracker lost the person) are dropped.
/// @throws ParseError naming the file and line: missing file, wrong field count, non-numeric or non-finite
/// value, a truncated last frame, or no frame with data.
SkeletonSequence read_msr_sequence(const std::string & path, double frame_rate = kMsrFrameRate);

}  // namespace fabl_core
