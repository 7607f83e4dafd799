#pragma once
// Test helpers, shared by the packages of this workspace: small synthetic problems and skeletons,
// deterministic from a seed. Not part of the recognition API.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/features/group_structure.hpp"
#include "fabl_core/learning/training.hpp"

namespace fabl_core::testing
{

/// A random group structure: every (modality, joint) cell gets 1..max_cell coordinates.
inline fabl_core::GroupStructure random_groups(std::mt19937 & rng, int modalities, int joints, int max_cell)
{
  fabl_core::GroupStructure g;
  g.modality_count = modalities;
  g.joint_count = joints;
  std::uniform_int_distribution<int> cell(1, max_cell);
  for (int m = 0; m < modalities; ++m) {
    for (int j = 0; j < joints; ++j) {
      for (int k = cell(rng); k > 0; --k) {
        g.modality_of.push_back(m);
        g.joint_of.push_back(j);
      }
    }
  }
  return g;
}

inline Eigen::MatrixXd random_matrix(std::mt19937 & rng, Eigen::Index rows, Eigen::Index cols)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i) {M.data()[i] = n(rng);}
  return M;
}

/// One-hot targets of labels drawn at random, every class present.
inline Eigen::MatrixXd random_one_hot(std::mt19937 & rng, Eigen::Index n, int classes)
{
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, classes);
  std::uniform_int_distribution<int> c(0, classes - 1);
  for (Eigen::Index s = 0; s < n; ++s) {Y(s, s < classes ? s : c(rng)) = 1.0;}
  return Y;
}

/// A 3-joint skeleton (torso, one "hand", one "foot") whose class decides which joint swings and how:
/// class 0 swings the hand up and down, class 1 swings it sideways, class 2 swings the foot.
/// Subjects differ in body size and speed; the noise makes every repetition different.
inline fabl_core::SkeletonSequence synthetic_skeleton(int label, int subject, int repetition)
{
  std::mt19937 rng(static_cast<unsigned>(1000 * subject + 10 * label + repetition));
  std::normal_distribution<double> noise(0.0, 0.004);
  const int frames = 40 + 3 * repetition;
  const double size = 1.0 + 0.1 * subject;
  const double speed = 1.0 + 0.05 * repetition;
  fabl_core::SkeletonSequence s;
  s.joint_count = 3;
  s.positions.resize(frames, 9);
  for (int t = 0; t < frames; ++t) {
    const double phase = std::sin(speed * 2.0 * M_PI * t / frames);
    const Eigen::Vector3d torso(0.0, 0.0, 1.0 * size);
    Eigen::Vector3d hand = torso + Eigen::Vector3d(0.3, 0.2, 0.0) * size;
    Eigen::Vector3d foot = torso + Eigen::Vector3d(0.0, 0.1, -0.9) * size;
    if (label == 0) {hand.z() += 0.3 * size * phase;}
    if (label == 1) {hand.y() += 0.3 * size * phase;}
    if (label == 2) {foot.x() += 0.3 * size * phase;}
    const Eigen::Vector3d joints[3] = {torso, hand, foot};
    for (int j = 0; j < 3; ++j) {
      for (int a = 0; a < 3; ++a) {s.positions(t, 3 * j + a) = joints[j](a) + noise(rng);}
    }
    s.timestamps.push_back(t / 30.0);
  }
  return s;
}

inline fabl_core::JointLayout three_joint_layout()
{
  fabl_core::JointLayout l;
  l.name = "three_joints";
  l.joints = {{"torso", -1, fabl_core::BodySide::center, -1}, {"hand", 0, fabl_core::BodySide::center, -1},
    {"foot", 0, fabl_core::BodySide::center, -1}};
  l.torso = 0;
  return l;
}

/// three_joint_layout() with the hand on the subject's right and the foot, its mirror image, on the left:
/// a layout with one mirrored pair, for the left-right couplings and the mirror augmentation.
inline fabl_core::JointLayout three_joint_layout_with_sides()
{
  auto l = three_joint_layout();
  l.name = "three_joints_with_sides";
  l.joints[1].side = fabl_core::BodySide::right;
  l.joints[1].mirror = 2;
  l.joints[2].side = fabl_core::BodySide::left;
  l.joints[2].mirror = 1;
  return l;
}

/// subjects x 3 classes x repetitions synthetic sequences.
inline fabl_core::Dataset synthetic_dataset(int subjects, int repetitions)
{
  fabl_core::Dataset ds;
  ds.name = "synthetic";
  ds.layout = three_joint_layout();
  ds.class_names = {"hand up-down", "hand sideways", "foot swing"};
  for (int s = 1; s <= subjects; ++s) {
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < repetitions; ++r) {
        fabl_core::LabeledSequence seq;
        seq.skeleton = synthetic_skeleton(c, s, r);
        seq.label = c;
        seq.subject = s;
        seq.id = "s" + std::to_string(s) + "_c" + std::to_string(c) + "_r" + std::to_string(r);
        ds.sequences.push_back(seq);
      }
    }
  }
  return ds;
}

/// synthetic_dataset() with two more joints that carry no class information: "head", still above the
/// torso with tracker noise, and "elbow", swinging at a pace of its own whatever the class. For body-part
/// selection: the hand and the foot are the joints that matter.
inline fabl_core::Dataset synthetic_dataset_with_distractors(int subjects, int repetitions)
{
  auto ds = synthetic_dataset(subjects, repetitions);
  ds.layout.name = "five_joints";
  ds.layout.joints.push_back({"head", 0, fabl_core::BodySide::center, -1});
  ds.layout.joints.push_back({"elbow", 0, fabl_core::BodySide::center, -1});
  for (std::size_t i = 0; i < ds.sequences.size(); ++i) {
    auto & k = ds.sequences[i].skeleton;
    std::mt19937 rng(static_cast<unsigned>(7 + i));
    std::normal_distribution<double> noise(0.0, 0.004);
    std::uniform_real_distribution<double> pace(0.5, 2.0);
    const double f = pace(rng);
    Eigen::MatrixXd p(k.frames(), 15);
    p.leftCols(9) = k.positions;
    for (int t = 0; t < k.frames(); ++t) {
      const Eigen::Vector3d torso = k.positions.row(t).head<3>().transpose();
      const Eigen::Vector3d head = torso + Eigen::Vector3d(0.0, 0.0, 0.5);
      const Eigen::Vector3d elbow = torso + Eigen::Vector3d(0.2, 0.0, 0.1 * std::sin(f * t / 10.0));
      for (int a = 0; a < 3; ++a) {
        p(t, 9 + a) = head(a) + noise(rng);
        p(t, 12 + a) = elbow(a) + noise(rng);
      }
    }
    k.positions = p;
    k.joint_count = 5;
  }
  return ds;
}

/// Options of the pyramid recipe, standardised (as the CLI's default recipe), the rest the library's defaults.
inline fabl_core::TrainingOptions pyramid_training_options()
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  return o;
}

/// A model trained on synthetic_dataset(subjects, repetitions) with @p options.
inline fabl_core::FablModel synthetic_model(const fabl_core::TrainingOptions & options = {}, int subjects = 2,
  int repetitions = 4)
{
  const auto ds = synthetic_dataset(subjects, repetitions);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {train.push_back(&s);}
  return fabl_core::train_model(train, ds.layout, ds.class_names, options);
}

}  // namespace fabl_core::testing
