#pragma once
/// @file tracker_input.hpp
/// The node's inputs besides its own SkeletonArray: what body trackers publish in ROS 2, converted to
/// skeletons in the tracker's own joint layout (the node maps that onto the model's layout by the layout's
/// maps_to, as the evaluation does).
///
/// - azure_kinect_markers: the Azure Kinect ROS driver's body_tracking_data, a visualization_msgs/MarkerArray
///   with one SPHERE per joint, id = body id × 100 + joint (k4abt_joint_id_t, 0..31), positions in metres
///   in the marker header's frame (depth_camera_link); layout azure_kinect_32.
/// - openni_tf: an OpenNI tracker's tf2 frames head_<user>, neck_<user>, torso_<user>, left_shoulder_<user>
///   … (15 joints, OpenNI's own camera-mirrored side names, an optional prefix such as "kinect/"), each
///   relative to the camera frame; one skeleton per user once all 15 frames of one stamp have arrived;
///   layout openni15 (whose joint order is the tracker's).

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_dds_node/input_counters.hpp"
#include "fabl_idl/msg/SkeletonArray.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace fabl_dds_node
{

enum class InputKind {skeletons, azure_kinect_markers, openni_tf};

/// "skeletons", "azure_kinect_markers" or "openni_tf"; ConfigError naming the key `input` otherwise.
InputKind parse_input_kind(const std::string & value);
const char * to_string(InputKind kind);
/// The topic each input is conventionally published on: /fabl/skeletons, /body_tracking_data, /tf.
std::string conventional_topic(InputKind kind);
/// The joint layout of the tracker's skeletons ("" for skeletons: the message names its own).
std::string tracker_layout_name(InputKind kind);

/// Where the node finds the trackers' layout files: $FABL_LAYOUT_PATH (':'-separated), then fabl_core's
/// installed layouts.
std::vector<std::string> tracker_layout_dirs();

/// Something of a tracker's message that could not become a skeleton, counted under `reason`.
struct InputDrop
{
  DropReason reason;
  std::string what;   ///< e.g. "marker id 3217 (joint 17 of body 32 is fine; 99 is not a joint)"
};

constexpr int kAzureKinectJoints = 32;
constexpr int kAzureKinectIdsPerBody = 100;   // the driver's id = body id * 100 + joint

/// One skeleton per body whose 32 joint markers are all in @p in (the driver sends every joint of every
/// body in one array); markers whose action is not ADD are not joints and are passed over.
void markers_to_skeletons(const visualization_msgs::msg::MarkerArray & in, fabl_idl::msg::SkeletonArray & out,
  std::vector<InputDrop> & drops);

/// The OpenNI frame names (without "_<user>"), in the tracker's order, which openni15 follows.
const std::array<const char *, 15> & openni_frame_names();

/// Collects a user's 15 frames, which tf2 broadcasters may send one per message, into skeletons.
class OpenniTfAssembler
{
public:
  /// @param max_users users with frames pending at once (a bound against made-up user ids).
  explicit OpenniTfAssembler(std::size_t max_users = 256) : max_users_(max_users) {}
  /// Appends to @p out each user completed by @p in. A user's frame at a newer stamp while the older is
  /// incomplete drops the older (incomplete_skeleton, naming the missing frames). Frames of other names
  /// (a robot's own tree on /tf) are not a tracker's and are passed over.
  void add(const tf2_msgs::msg::TFMessage & in, fabl_idl::msg::SkeletonArray & out, std::vector<InputDrop> & drops);
  std::size_t pending_users() const {return pending_.size();}

private:
  struct Pending
  {
    builtin_interfaces::msg::Time stamp;
    std::string frame_id;
    std::array<bool, 15> have{};
    std::array<double, 45> xyz{};
    int count{0};
  };
  std::size_t max_users_;
  std::map<std::uint32_t, Pending> pending_;
};

// The other way, for replaying recordings as a tracker would publish them (fabl_replay --as markers|tf).

/// For each azure_kinect_32 joint, the joint of @p recorded whose position it takes: the recorded joint
/// that maps from it (azure_kinect_32's maps_to entry for @p recorded), else the recorded torso. Mapped
/// back by the node, a recording in @p recorded comes back exactly.
/// @throws fabl_core::InvalidInput when azure_kinect_32 has no mapping onto @p recorded.
std::vector<int> azure_joint_sources(const fabl_core::JointLayout & azure, const fabl_core::JointLayout & recorded);

/// Appends @p s (positions in the recorded layout) to @p out as the driver's 32 joint markers of body
/// s.person_id(), in s.header()'s frame, with the driver's lifetime (0.25 s).
void append_as_markers(const fabl_idl::msg::Skeleton & s, const std::vector<int> & sources,
  visualization_msgs::msg::MarkerArray & out);

/// Appends @p s (openni15) to @p out as the 15 OpenNI frames <joint>_<person id> relative to @p camera_frame.
void append_as_tf(const fabl_idl::msg::Skeleton & s, const std::string & camera_frame, tf2_msgs::msg::TFMessage & out);

}  // namespace fabl_dds_node
