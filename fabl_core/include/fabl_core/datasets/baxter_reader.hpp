#pragma once
/// @file baxter_reader.hpp
/// Reader of the FABL authors' Baxter recordings: files `s{S}_a{A}_e{E}.txt` with lines
/// `frame joint x y z` (space separated, metres), joints 1..J in order within each frame.

#include <string>
#include <vector>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// The recordings carry no timestamps; the tracker ran at 30 Hz.
constexpr double kBaxterFrameRate = 30.0;

/// The 8 gestures of the serving-drinks task, in the order of the action numbers 1..8.
std::vector<std::string> baxter_action_names();

/// Action 9 is this project's extension (the authors' data have none): recordings of a person doing
/// nothing in particular (idle or random motion). A model trained with it has a class that is no gesture,
/// so that a robot does not act on motion that is none of the 8.
constexpr int kBaxterIdleAction = 9;
constexpr const char * kBaxterIdleName = "idle";

/// Reads one recording of @p joint_count joints per frame.
/// @throws ParseError naming the file and line: missing or empty file, wrong field count, non-numeric or
/// non-finite value, joints out of order, frame numbers not increasing, a truncated last frame.
SkeletonSequence read_baxter_sequence(const std::string & path, int joint_count, double frame_rate = kBaxterFrameRate);

/// Reads every `s{S}_a{A}_e{E}.txt` in @p directory (other files are ignored). Labels are A-1, subjects S;
/// with any A = 9 file the class list gains "idle".
/// @throws ParseError for a missing directory, one without recordings, a bad file name's action number, or a bad file.
Dataset read_baxter_dataset(const std::string & directory, const JointLayout & layout);

}  // namespace fabl_core
