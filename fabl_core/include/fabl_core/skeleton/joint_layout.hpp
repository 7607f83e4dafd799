#pragma once
/// @file joint_layout.hpp
/// The kinematic layout of a skeleton tracker: joint names, the torso, parents and sides.

#include <map>
#include <string>
#include <vector>

namespace fabl_core
{

/// Side of the body as the *subject* sees it. Trackers that mirror the image call the subject's right
/// arm "left"; layout files therefore state the subject's side explicitly.
enum class BodySide { center, left, right };

/// One joint of a layout.
struct Joint
{
  std::string name;
  int parent{-1};                 ///< index of the parent joint, -1 for the root
  BodySide side{BodySide::center};
  int mirror{-1};                 ///< index of the same joint on the other side, -1 for central joints
};

/// A tracker's joint layout, e.g. OpenNI's 15 joints or Kinect v1's 20.
struct JointLayout
{
  std::string name;               ///< e.g. "openni15"
  std::vector<Joint> joints;      ///< in the tracker's order
  int torso{-1};                  ///< index of the joint that features are taken relative to
  /// Down-sampling onto other layouts: target layout name -> target joint name -> the joints of this
  /// layout whose mean it is.
  std::map<std::string, std::map<std::string, std::vector<int>>> maps_to;

  int size() const {return static_cast<int>(joints.size());}
  /// Index of the joint called @p joint_name, or -1.
  int index_of(const std::string & joint_name) const;
  /// Checks the invariants (names unique, torso and parents in range, a tree, mirrors symmetric).
  /// @throws ConfigError naming the layout and the offending joint.
  void validate() const;
};

/// Reads a layout from a YAML file (see config/layouts/*.yaml for the format).
/// @throws ParseError naming the file (and line) for malformed YAML, unknown keys or bad values.
JointLayout load_joint_layout(const std::string & path);

/// Parses a layout from YAML text; @p source names it in errors.
/// @throws ParseError as load_joint_layout().
JointLayout parse_joint_layout(const std::string & yaml_text, const std::string & source);

/// Writes @p layout as YAML text in the format load_joint_layout() reads.
std::string joint_layout_to_yaml(const JointLayout & layout);

/// Finds a layout by file path or by name in @p search_dirs (as `<dir>/<name>.yaml`).
/// @throws ConfigError listing the places searched when none matches.
JointLayout find_joint_layout(const std::string & name_or_path, const std::vector<std::string> & search_dirs);

const char * to_string(BodySide side);

/// @p sequence recorded with @p from, expressed in layout @p to by @p from's `maps_to` entry for it (each
/// target joint the mean of its source joints). The same layout maps onto itself unchanged.
/// @throws InvalidInput when @p from has no mapping onto @p to or it leaves a target joint out.
struct SkeletonSequence;
SkeletonSequence map_to_layout(const SkeletonSequence & sequence, const JointLayout & from, const JointLayout & to);

/// The same mapping for one frame at a time (a live tracker): for each joint of @p to, the joints of @p from
/// whose mean it is. The identity when @p from is @p to. @throws InvalidInput as map_to_layout.
std::vector<std::vector<int>> layout_mapping(const JointLayout & from, const JointLayout & to);
/// @p from_xyz (3 values per joint of the source layout) mapped by @p mapping into @p to_xyz.
void apply_layout_mapping(const std::vector<std::vector<int>> & mapping, const double * from_xyz, double * to_xyz);

}  // namespace fabl_core
