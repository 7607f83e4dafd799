#pragma once
/// @file baxter_reader.hpp
/// Reader of the FABL authors' Baxter recordings: files `s{S}_a{A}_e{E}.txt` with lines
/// `frame joint x y z` (space separated, metres), joints 1..J in order within each frame.

#include <string>
#include <vector>

#include "fabl_core/dataset.hpp"
#include "fabl_core/skeleton_sequence.hpp"

namespace fabl_core
{

/// The recordings carry no timestamps; the tracker ran at 30 Hz.
constexpr double kBaxterFrameRate = 30.0;

/// The 8 gestures of the serving-drinks task, in the order of the action numbers 1..8.
std::vector<std::string> baxter_action_names();

/// Reads one recording of @p joint_count joints per frame.
/// @throws ParseError naming the file and line: missing or empty file, wrong field count, non-numeric or
/// non-finite value, joints out of order, frame numbers not increasing, a truncated last frame.
SkeletonSequence read_baxter_sequence(const std::string & path, int joint_count, double frame_rate = kBaxterFrameRate);

/// Reads every `s{S}_a{A}_e{E}.txt` in @p directory (other files are ignored). Labels are A-1, subjects S.
/// @throws ParseError for a missing directory, one without recordings, a bad file name's action number, or a bad file.
Dataset read_baxter_dataset(const std::string & directory, const JointLayout & layout);

}  // namespace fabl_core
