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
inline fabl_core::FablModel train_openni_model(const std::vector<fabl_core::SyntheticGesture> & gestures,
  const std::vector<std::string> & names)
{
  const auto l = layout("openni15");
  std::vector<fabl_core::LabeledSequence> seqs;
  for (std::uint32_t s = 1; s <= 2; ++s) {
    for (std::size_t c = 0; c < gestures.size(); ++c) {
      for (std::uint32_t r = 0; r < 2; ++r) {
        fabl_core::LabeledSequence q;
        q.skeleton = fabl_core::synthesize_gesture(gestures[c], fabl_core::synthetic_subject(s), r);
        q.label = static_cast<int>(c);
        q.subject = static_cast<int>(s);
        seqs.push_back(q);
      }
    }
  }
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & q : seqs) {train.push_back(&q);}
  return fabl_core::train_model(train, l, names, fabl_core::TrainingOptions{});
}

inline std::shared_ptr<const fabl_core::FablModel> openni_model()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(train_openni_model(
      {fabl_core::SyntheticGesture::right_arm_up, fabl_core::SyntheticGesture::left_pour, fabl_core::SyntheticGesture::idle},
      {"right_arm_up", "left_pour", "idle"}));
  return m;
}

/// Another model of the same layout (new gestures taught): for the reload.
inline std::shared_ptr<const fabl_core::FablModel> openni_model_b()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(train_openni_model(
      {fabl_core::SyntheticGesture::right_serve, fabl_core::SyntheticGesture::left_arm_up, fabl_core::SyntheticGesture::idle,
       fabl_core::SyntheticGesture::right_arm_up}, {"serve", "left_up", "rest", "raise"}));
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

/// Frame t as the Azure Kinect driver's markers of @p body (tracker_input.hpp's inverse mapping).
inline visualization_msgs::msg::MarkerArray as_markers(const fabl_core::SkeletonSequence & s, int t, std::uint32_t body)
{
  static const auto sources = fabl_dds_node::azure_joint_sources(layout("azure_kinect_32"), layout("openni15"));
  auto k = as_skeletons(s, t, body).skeletons()[0];
  k.header().frame_id("depth_camera_link");
  visualization_msgs::msg::MarkerArray m;
  fabl_dds_node::append_as_markers(k, sources, m);
  return m;
}

/// The 15 frames of one user at frame t, one TFMessage each (as tf2's broadcaster sends them one by one).
inline std::vector<tf2_msgs::msg::TFMessage> as_tf(const fabl_core::SkeletonSequence & s, int t, std::uint32_t user)
{
  tf2_msgs::msg::TFMessage all;
  fabl_dds_node::append_as_tf(as_skeletons(s, t, user).skeletons()[0], "openni_depth_frame", all);
  std::vector<tf2_msgs::msg::TFMessage> out;
  for (const auto & x : all.transforms()) {
    out.emplace_back();
    out.back().transforms().push_back(x);
  }
  return out;
}

}  // namespace tracker_test
