#pragma once
/// @file cad60_reader.hpp
/// Reader of the Cornell CAD-60 data set: one folder per person (`data1/` .. `data4/`), each with
/// `activityLabel.txt` (lines `<sequence id>,<activity name>,`) and one `<sequence id>.txt` per sequence.
/// A sequence line: the frame number, 11 joints of 14 values (a 3x3 orientation row by row, its
/// confidence, x, y, z in millimetres, the position's confidence), 4 joints of 4 values (x, y, z in
/// millimetres, confidence), a trailing comma: 171 values. The last line is `END`.
/// Joint order: head, neck, torso, left shoulder, left elbow, right shoulder, right elbow, left hip,
/// left knee, right hip, right knee, left hand, right hand, left foot, right foot (layout cad60_15).

#include <string>
#include <vector>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

constexpr int kCad60Joints = 15;
constexpr double kCad60FrameRate = 30.0;

/// Reads one sequence file; positions are converted to metres.
/// @throws ParseError naming the file and line (wrong value count, non-numeric, non-finite, no END, no frames).
SkeletonSequence read_cad60_sequence(const std::string & path, double frame_rate = kCad60FrameRate);

/// Reads `data1` .. `data4` (any `data<N>` folder) under @p directory; subject = N. Class names are the
/// activity names in order of first appearance. Sequences listed but missing on disk, and sequence files
/// without a label, are skipped and reported in @p skipped. With @p exclude (e.g. "still", "random"), those
/// activities are left out.
/// @throws ParseError for a missing directory, no data folders, or a malformed file.
Dataset read_cad60_dataset(const std::string & directory, const JointLayout & layout,
  const std::vector<std::string> & exclude = {}, std::vector<std::string> * skipped = nullptr);

}  // namespace fabl_core
