#pragma once
/// @file utkinect_reader.hpp
/// Reader of UTKinect-Action3D (Xia et al., CVPRW 2012): per subject and session one continuous recording
/// `joints_sSS_eEE.txt` of lines `frame x1 y1 z1 … x20 y20 z20` (Kinect SDK v1 joint order, layout
/// kinect_sdk_20, metres), and `actionLabel.txt` giving each action's `start end` frame numbers.

#include <string>
#include <vector>

#include "fabl_core/datasets/dataset.hpp"

namespace fabl_core
{

constexpr double kUtkinectFrameRate = 30.0;
constexpr int kUtkinectJoints = 20;

/// The ten actions, in the label file's order: walk, sitDown, standUp, pickUp, carry, throw, push, pull,
/// waveHands, clapHands.
std::vector<std::string> utkinect_action_names();

/// One recording: frame numbers and positions. The camera's frame numbers are irregular; a frame number that
/// repeats the previous one is dropped (and counted in @p repeated, when given); timestamps are
/// frame number / 30 s.
/// @throws ParseError naming the file and line: missing file, wrong field count, non-numeric or non-finite
/// value, frame numbers going backwards, no frames.
SkeletonSequence read_utkinect_recording(const std::string & path, std::vector<int> & frame_numbers,
  int * repeated = nullptr);

/// Every labelled segment of every recording in @p directory: the frames whose numbers lie in the label's
/// [start, end]. Labels come from @p label_file (default: actionLabel.txt in @p directory). A segment with NaN
/// bounds (s10_e02 carry) or without frames is skipped and described in @p skipped (when given). Subject =
/// SS; the sequence id sSS_eEE_<action>.
/// @throws ParseError for a missing directory or label file, a malformed label, a recording named in the
/// labels but missing, or an action that is not one of the ten.
Dataset read_utkinect_dataset(const std::string & directory, const JointLayout & layout,
  const std::string & label_file = "", std::vector<std::string> * skipped = nullptr);

}  // namespace fabl_core
