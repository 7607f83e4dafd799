#pragma once
/// @file generic_reader.hpp
/// A plain format for users' own recordings.
///
/// Manifest (CSV, `#` comments, a header line naming the columns: `file,label,subject`, optionally `layout`
/// and `start,end`, in any order):
///   file,label,subject,layout,start,end
///   walk_01.csv,wave,1,kinect_v2_25
///   session_3.csv,wave,2,,12.5,14.0
/// `start,end` (seconds, inclusive) make the row a segment of a longer recording; empty: the whole file.
/// File paths are relative to the manifest. Labels are names; classes are numbered in order of first
/// appearance. A sequence file (CSV, optional header line): one line per frame,
///   t,x_1,y_1,z_1,...,x_J,y_J,z_J
/// with t in seconds (non-decreasing) and positions in metres in the layout's joint order.

#include <functional>
#include <string>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// @throws ParseError naming the file and line: wrong column count, non-numeric or non-finite value,
/// timestamps going backwards, no frames.
SkeletonSequence read_generic_sequence(const std::string & path, int joint_count);

/// Resolves a layout name of the manifest's fourth column.
using LayoutResolver = std::function<JointLayout(const std::string & name)>;

/// Reads every sequence of @p manifest in @p layout. A row whose layout differs is read in that layout
/// (via @p resolve) and mapped onto @p layout by its `maps_to` entry.
/// @throws ParseError naming the manifest and line, or the sequence file and line.
Dataset read_generic_dataset(const std::string & manifest, const JointLayout & layout, const LayoutResolver & resolve);

}  // namespace fabl_core
