#pragma once
// A synthetic OpenNI-15 recording in the three forms a tracker may publish it: fabl_idl SkeletonArray,
// the Azure Kinect driver's MarkerArray (32 joints, from which the openni15 joints map back exactly), and an
// OpenNI tracker's TF frames (one TFMessage per frame, as tf2 broadcasters send them).

#include <cmath>
#include <string>
#include <vector>

#include "fabl_core/learning/training.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/synthetic/synthetic_gestures.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/tracker_input.hpp"
#include "fabl_idl/msg/SkeletonArray.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace tracker_test
{

inline fabl_core::JointLayout layout(const std::string & name)
{
  return fabl_core::load_joint_layout(std::string(FABL_LAYOUTS_DIR) + "/" + name + ".yaml");
}

/// A small openni15 model of three gestures, trained on two synthetic subjects.
inline std::shared_ptr<const fabl_core::FablModel> openni_model()
{
  static const auto m = [] {
      const auto l = layout("openni15");
      std::vector<fabl_core::LabeledSequence> seqs;
      const fabl_core::SyntheticGesture g[] = {fabl_core::SyntheticGesture::right_arm_up,
        fabl_core::SyntheticGesture::left_pour, fabl_core::SyntheticGesture::idle};
      for (std::uint32_t s = 1; s <= 2; ++s) {
        for (int c = 0; c < 3; ++c) {
          for (std::uint32_t r = 0; r < 2; ++r) {
            fabl_core::LabeledSequence q;
            q.skeleton = fabl_core::synthesize_gesture(g[c], fabl_core::synthetic_subject(s), r);
            q.label = c;
            q.subject = static_cast<int>(s);
            seqs.push_back(q);
          }
        }
      }
      std::vector<const fabl_core::LabeledSequence *> train;
      for (const auto & q : seqs) {train.push_back(&q);}
      return std::make_shared<const fabl_core::FablModel>(
        fabl_core::train_model(train, l, {"right_arm_up", "left_pour", "idle"}, fabl_core::TrainingOptions{}));
    }();
  return m;
}

/// Subject 7 (unseen) performing right_arm_up then left_pour.
inline fabl_core::SkeletonSequence recording()
{
  const auto subject = fabl_core::synthetic_subject(7);
  auto s = fabl_core::synthesize_gesture(fabl_core::SyntheticGesture::right_arm_up, subject, 3);
  fabl_core::append_sequence(s, fabl_core::synthesize_gesture(fabl_core::SyntheticGesture::left_pour, subject, 4));
  return s;
}

inline builtin_interfaces::msg::Time stamp(double t) {return fabl_dds_node::to_time(100.0 + t);}

inline fabl_idl::msg::SkeletonArray as_skeletons(const fabl_core::SkeletonSequence & s, int t, std::uint32_t person)
{
  fabl_idl::msg::SkeletonArray m;
  m.skeletons().emplace_back();
  auto & k = m.skeletons().back();
  k.header().stamp(stamp(s.timestamps[static_cast<std::size_t>(t)]));
  k.header().frame_id("camera");
  k.person_id(person);
  k.layout("openni15");
  for (int c = 0; c < s.positions.cols(); ++c) {k.positions().push_back(s.positions(t, c));}
  m.header(k.header());
  return m;
}

/// Each azure_kinect_32 joint at the openni15 joint that maps from it; the joints that map to nothing at
/// the torso (they do not reach the model). spine_navel and spine_chest both at the torso, so that their
/// mean is the torso exactly.
inline visualization_msgs::msg::MarkerArray as_markers(const fabl_core::SkeletonSequence & s, int t, std::uint32_t body)
{
  static const auto azure = layout("azure_kinect_32");
  static const auto openni = layout("openni15");
  std::vector<int> source(static_cast<std::size_t>(azure.size()), openni.torso);
  for (const auto & [target, from] : azure.maps_to.at("openni15")) {
    for (int j : from) {source[static_cast<std::size_t>(j)] = openni.index_of(target);}
  }
  visualization_msgs::msg::MarkerArray m;
  for (int j = 0; j < azure.size(); ++j) {
    visualization_msgs::msg::Marker k;
    k.header().stamp(stamp(s.timestamps[static_cast<std::size_t>(t)]));
    k.header().frame_id("depth_camera_link");
    k.id(static_cast<std::int32_t>(body * 100 + static_cast<std::uint32_t>(j)));
    k.type(visualization_msgs::msg::Marker_Constants::SPHERE);
    k.action(visualization_msgs::msg::Marker_Constants::ADD);
    k.lifetime().nanosec(250000000);
    const int o = source[static_cast<std::size_t>(j)];
    k.pose().position().x(s.positions(t, 3 * o));
    k.pose().position().y(s.positions(t, 3 * o + 1));
    k.pose().position().z(s.positions(t, 3 * o + 2));
    m.markers().push_back(k);
  }
  return m;
}

/// The 15 frames of one user at frame t, one TFMessage each (as tf2's broadcaster sends them).
inline std::vector<tf2_msgs::msg::TFMessage> as_tf(const fabl_core::SkeletonSequence & s, int t, std::uint32_t user)
{
  std::vector<tf2_msgs::msg::TFMessage> out;
  const auto & names = fabl_dds_node::openni_frame_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    geometry_msgs::msg::TransformStamped x;
    x.header().stamp(stamp(s.timestamps[static_cast<std::size_t>(t)]));
    x.header().frame_id("openni_depth_frame");
    x.child_frame_id(std::string(names[j]) + "_" + std::to_string(user));
    x.transform().translation().x(s.positions(t, static_cast<int>(3 * j)));
    x.transform().translation().y(s.positions(t, static_cast<int>(3 * j + 1)));
    x.transform().translation().z(s.positions(t, static_cast<int>(3 * j + 2)));
    tf2_msgs::msg::TFMessage m;
    m.transforms().push_back(x);
    out.push_back(m);
  }
  return out;
}

}  // namespace tracker_test
