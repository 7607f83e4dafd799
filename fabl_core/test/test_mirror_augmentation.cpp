// Mirror augmentation: the mirrored sequence by hand, its invariances and errors, and that training with it
// and choosing it by inner cross-validation serve people of the other handedness.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

fabl_core::JointLayout five_joint_layout()
{
  return fabl_core::parse_joint_layout(
    "name: five\n"
    "torso: torso\n"
    "joints:\n"
    "  - {name: torso}\n"
    "  - {name: left_hand, parent: torso, side: left, mirror: right_hand}\n"
    "  - {name: right_hand, parent: torso, side: right, mirror: left_hand}\n"
    "  - {name: left_foot, parent: torso, side: left, mirror: right_foot}\n"
    "  - {name: right_foot, parent: torso, side: right, mirror: left_foot}\n",
    "five_joint_layout");
}

Eigen::Vector3d joint(const fabl_core::SkeletonSequence & s, Eigen::Index t, int j)
{
  return s.positions.block<1, 3>(t, 3 * j).transpose();
}

/// Five frames: the torso at (0, 1, 3), the right hand still at (0.3, 0.8, 3), the left hand at x = -0.3
/// sliding along y symmetrically about 0.8, so that the mean right-minus-left offset is along x and the
/// plane of symmetry is x = 0.
fabl_core::LabeledSequence by_hand()
{
  fabl_core::LabeledSequence q;
  q.id = "by_hand";
  q.skeleton.joint_count = 5;
  q.skeleton.positions.resize(5, 15);
  for (int t = 0; t < 5; ++t) {
    const Eigen::Vector3d p[5] = {{0.0, 1.0, 3.0}, {-0.3, 0.8 + 0.1 * (t - 2), 3.0}, {0.3, 0.8, 3.0},
      {-0.15, 0.0, 3.0}, {0.15, 0.0, 3.0}};
    for (int j = 0; j < 5; ++j) {q.skeleton.positions.block<1, 3>(t, 3 * j) = p[j].transpose();}
    q.skeleton.timestamps.push_back(t / 30.0);
  }
  return q;
}

TEST(MirroredSequence, left_and_right_change_places_through_the_bodys_plane_by_hand)
{
  const auto layout = five_joint_layout();
  const auto q = by_hand();
  const auto m = fabl_core::mirrored_sequence(q, layout);
  EXPECT_EQ(m.id, "by_hand_mirrored");
  ASSERT_EQ(m.skeleton.positions.rows(), 5);
  for (int t = 0; t < 5; ++t) {
    EXPECT_TRUE(joint(m.skeleton, t, 0).isApprox(Eigen::Vector3d(0.0, 1.0, 3.0)));
    // The new left hand is the old right one reflected through x = 0, and the other way round.
    EXPECT_TRUE(joint(m.skeleton, t, 1).isApprox(Eigen::Vector3d(-0.3, 0.8, 3.0))) << t;
    EXPECT_TRUE(joint(m.skeleton, t, 2).isApprox(Eigen::Vector3d(0.3, 0.8 + 0.1 * (t - 2), 3.0))) << t;
    EXPECT_TRUE(joint(m.skeleton, t, 3).isApprox(Eigen::Vector3d(-0.15, 0.0, 3.0)));
  }
  EXPECT_EQ(m.skeleton.timestamps, q.skeleton.timestamps);
  // Twice is the identity.
  EXPECT_TRUE(fabl_core::mirrored_sequence(m, layout).skeleton.positions.isApprox(q.skeleton.positions, 1e-12));
}

TEST(MirroredSequence, does_not_depend_on_where_the_camera_stands)
{
  // Mirroring a rotated and moved recording gives the mirrored recording, rotated and moved alike.
  const auto layout = five_joint_layout();
  auto q = by_hand();
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()) *
    Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Vector3d shift(1.0, -0.5, 2.0);
  auto moved = q;
  for (Eigen::Index t = 0; t < 5; ++t) {
    for (int j = 0; j < 5; ++j) {moved.skeleton.positions.block<1, 3>(t, 3 * j) = (R * joint(q.skeleton, t, j) + shift).transpose();}
  }
  const auto m = fabl_core::mirrored_sequence(q, layout);
  const auto mm = fabl_core::mirrored_sequence(moved, layout);
  for (Eigen::Index t = 0; t < 5; ++t) {
    for (int j = 0; j < 5; ++j) {EXPECT_TRUE(joint(mm.skeleton, t, j).isApprox(R * joint(m.skeleton, t, j) + shift, 1e-12));}
  }
}

TEST(MirroredSequence, a_layout_without_sides_or_a_body_without_width_is_an_error)
{
  fabl_core::LabeledSequence q;
  q.id = "flat";
  q.skeleton = fabl_core::testing::synthetic_skeleton(0, 1, 0);
  try {
    fabl_core::mirrored_sequence(q, fabl_core::testing::three_joint_layout());
    FAIL() << "no error";
  } catch (const fabl_core::InvalidInput & e) {
    EXPECT_NE(std::string(e.what()).find("no left and right joints"), std::string::npos) << e.what();
  }
  auto thin = by_hand();
  for (Eigen::Index t = 0; t < 5; ++t) {
    thin.skeleton.positions.block<1, 3>(t, 6) = thin.skeleton.positions.block<1, 3>(t, 3);
    thin.skeleton.positions.block<1, 3>(t, 12) = thin.skeleton.positions.block<1, 3>(t, 9);
  }
  try {
    fabl_core::mirrored_sequence(thin, five_joint_layout());
    FAIL() << "no error";
  } catch (const fabl_core::InvalidInput & e) {
    EXPECT_NE(std::string(e.what()).find("by_hand"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
  // Training with the augmentation on such a layout says so too.
  const auto ds = fabl_core::testing::synthetic_dataset(2, 2);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {train.push_back(&s);}
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.standardize = true;
  o.mirror = true;
  EXPECT_THROW(fabl_core::train_model(train, ds.layout, ds.class_names, o), fabl_core::InvalidInput);
}

/// Three actions of one limb each, done by each subject with the dominant side: a punch (the hand forward
/// and back), a wave (the hand raised, swinging sideways), a kick. Left-handers (@p lefties) use their left
/// limbs. With @p handed_classes the classes are instead "right hand up", "left hand up" and "kick", and
/// everyone does them as named. Each subject stands somewhere else, turned another way, of another size.
fabl_core::Dataset handed_actions(int subjects, int repetitions, const std::vector<int> & lefties, bool handed_classes)
{
  fabl_core::Dataset ds;
  ds.name = "handed";
  ds.layout = five_joint_layout();
  ds.class_names = handed_classes ? std::vector<std::string>{"right hand up", "left hand up", "kick"} :
    std::vector<std::string>{"punch", "wave", "kick"};
  for (int subject = 1; subject <= subjects; ++subject) {
    const bool lefty = std::find(lefties.begin(), lefties.end(), subject) != lefties.end();
    const double size = 0.9 + 0.05 * subject;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3 * std::sin(1.7 * subject), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d place(0.2 * std::cos(2.3 * subject), 0.0, 3.0 + 0.1 * subject);
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < repetitions; ++r) {
        std::mt19937 rng(static_cast<unsigned>(1000 * subject + 10 * c + r));
        std::normal_distribution<double> noise(0.0, 0.005);
        fabl_core::LabeledSequence q;
        q.label = c;
        q.subject = subject;
        q.id = "s" + std::to_string(subject) + "_c" + std::to_string(c) + "_r" + std::to_string(r);
        const int frames = 40 + 3 * r;
        q.skeleton.joint_count = 5;
        q.skeleton.positions.resize(frames, 15);
        // The side that moves: +1 right (x > 0 is the subject's right here), -1 left.
        const double side = handed_classes ? (c == 0 ? 1.0 : -1.0) : (lefty ? -1.0 : 1.0);
        for (int t = 0; t < frames; ++t) {
          const double u = std::sin(M_PI * t / (frames - 1));
          Eigen::Vector3d p[5] = {{0.0, 1.0, 0.0}, {-0.3, 0.8, 0.0}, {0.3, 0.8, 0.0}, {-0.15, 0.0, 0.0}, {0.15, 0.0, 0.0}};
          const int hand = side > 0 ? 2 : 1, foot = side > 0 ? 4 : 3;
          if (c == 2) {
            p[foot] += u * Eigen::Vector3d(0.0, 0.3, -0.4);
          } else if (!handed_classes && c == 0) {
            p[hand] += u * Eigen::Vector3d(0.0, 0.2, -0.45);
          } else {
            p[hand] += u * Eigen::Vector3d(side * 0.1 * std::sin(6.0 * M_PI * t / frames), 0.9, 0.0);
          }
          for (int j = 0; j < 5; ++j) {
            const Eigen::Vector3d w = turn * (size * p[j]) + place;
            for (int a = 0; a < 3; ++a) {q.skeleton.positions(t, 3 * j + a) = w(a) + noise(rng);}
          }
          q.skeleton.timestamps.push_back(t / 30.0);
        }
        ds.sequences.push_back(q);
      }
    }
  }
  return ds;
}

fabl_core::TrainingOptions first_order_pyramid()
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.standardize = true;
  o.pyramid.levels = 1;
  o.solver.gamma_modality = o.solver.gamma_joint = 0.1;
  return o;
}

double accuracy_on_subject(const fabl_core::Dataset & ds, int subject, const fabl_core::TrainingOptions & o)
{
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {if (s.subject != subject) {train.push_back(&s);}}
  const auto model = fabl_core::train_model(train, ds.layout, ds.class_names, o);
  fabl_core::ConfusionMatrix c(3);
  for (const auto & s : ds.sequences) {if (s.subject == subject) {c.add(s.label, model.classify(s.skeleton).label);}}
  return c.mean_class_accuracy();
}

TEST(MirrorAugmentation, a_model_trained_on_right_handers_recognises_a_left_hander)
{
  const auto ds = handed_actions(4, 3, {4}, false);
  auto o = first_order_pyramid();
  const double without = accuracy_on_subject(ds, 4, o);
  o.mirror = true;
  const double with = accuracy_on_subject(ds, 4, o);
  EXPECT_LT(without, 70.0) << "the left-hander is recognised without mirroring: the test tests nothing";
  EXPECT_GT(with, 95.0);
}

TEST(MirrorAugmentation, chosen_by_the_inner_folds_only_when_they_gain_from_it)
{
  fabl_core::HyperparameterGrid grid;   // the default recipe's stage: gammas and levels fixed
  grid.gamma_modality = {0.1};
  grid.gamma_joint = {0.1};
  grid.levels = {1};
  grid.keep_joints = {};
  grid.second_moments = {false};
  grid.mirror = {false, true};   // not tried by default
  const auto o = first_order_pyramid();
  // One left-hander among four: the inner fold that holds it out gains.
  const auto mixed = handed_actions(4, 3, {3}, false);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & q : mixed.sequences) {train.push_back(&q);}
  grid.one_standard_error = false;   // one fold of four gains: more than its paired standard error asks
  const auto sel = fabl_core::select_hyperparameters(train, mixed.layout, mixed.class_names, o, grid);
  EXPECT_EQ(sel.candidates, 2);
  EXPECT_TRUE(sel.mirror);
  EXPECT_TRUE(sel.applied_to(o).mirror);
  // Its inner figure is that of models trained with it the ordinary way.
  auto direct = o;
  direct.mirror = true;
  fabl_core::ConfusionMatrix expected(3);
  for (int held_out = 1; held_out <= 4; ++held_out) {
    std::vector<const fabl_core::LabeledSequence *> inner;
    for (const auto * q : train) {if (q->subject != held_out) {inner.push_back(q);}}
    const auto m = fabl_core::train_model(inner, mixed.layout, mixed.class_names, direct);
    for (const auto * q : train) {if (q->subject == held_out) {expected.add(q->label, m.classify(q->skeleton).label);}}
  }
  EXPECT_DOUBLE_EQ(sel.inner_accuracy, expected.mean_class_accuracy());

  // Classes that are the two hands: mirroring makes them one another, and it is not chosen.
  grid.one_standard_error = true;
  const auto handed = handed_actions(4, 3, {}, true);
  std::vector<const fabl_core::LabeledSequence *> all;
  for (const auto & q : handed.sequences) {all.push_back(&q);}
  EXPECT_FALSE(fabl_core::select_hyperparameters(all, handed.layout, handed.class_names, o, grid).mirror);
  // A layout without sides has nothing to mirror: no candidate.
  const auto plain = fabl_core::testing::synthetic_dataset(3, 2);
  std::vector<const fabl_core::LabeledSequence *> p;
  for (const auto & q : plain.sequences) {p.push_back(&q);}
  const auto none = fabl_core::select_hyperparameters(p, plain.layout, plain.class_names, o, grid);
  EXPECT_EQ(none.candidates, 1);
  EXPECT_FALSE(none.mirror);
}

}  // namespace
