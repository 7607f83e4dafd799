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
/// with t in seconds (non-decreasing) and positions in metres in the layout's joint order; an optional header
/// names the columns (see read_generic_sequence).

#include <functional>
#include <string>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// How sequence files are read.
struct GenericReadOptions
{
  /// A frame with a NaN or infinite coordinate is dropped (and counted) instead of being an error,
  /// as MSR Action3D's all-zero frames are; a non-finite time is an error either way.
  bool drop_nan_frames{false};
};

/// Reads one sequence in @p layout. A header line, if present, is checked against the layout: `t` (or
/// time, stamp, timestamp), then `<joint>_x,<joint>_y,<joint>_z` (or `<joint>.x`, or positionally
/// `x1,y1,z1,x2,...`) for each joint in the layout's order, case-insensitive.
/// @param dropped_frames if given, receives how many frames drop_nan_frames dropped.
/// @throws ParseError naming the file and line: a header that does not match the layout, wrong column
/// count, non-numeric or non-finite value, timestamps going backwards, no frames.
SkeletonSequence read_generic_sequence(const std::string & path, const JointLayout & layout,
  const GenericReadOptions & options = {}, std::size_t * dropped_frames = nullptr);

/// The layout named by the manifest's first row that names one (empty if none): the data set's layout
/// when the user gives none.
/// @throws ParseError if the manifest cannot be opened or its header is not a manifest's.
std::string generic_manifest_layout(const std::string & manifest);

/// Resolves a layout name of the manifest's layout column.
using LayoutResolver = std::function<JointLayout(const std::string & name)>;

/// Reads every sequence of @p manifest in @p layout. A row whose layout differs is read in that layout
/// (via @p resolve) and mapped onto @p layout by its `maps_to` entry; Dataset::mappings records it.
/// @param notes if given, receives a line per file whose frames drop_nan_frames dropped.
/// @throws ParseError naming the manifest and line, or the sequence file and line.
Dataset read_generic_dataset(const std::string & manifest, const JointLayout & layout, const LayoutResolver & resolve,
  const GenericReadOptions & options = {}, std::vector<std::string> * notes = nullptr);

}  // namespace fabl_core
