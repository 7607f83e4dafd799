// Body-part selection: which joints a model keeps, that its features are those of the kept joints, and
// that model files carry the selection.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/features/pyramid_features.hpp"
#include "fabl_core/testing/synthetic_data.hpp"
#include "fabl_core/learning/training.hpp"

namespace
{

fabl_core::TrainingOptions pyramid_options(int keep_joints)
{
  auto o = fabl_core::testing::pyramid_training_options();
  o.keep_joints = keep_joints;
  return o;
}

struct Trained
{
  fabl_core::Dataset data;
  fabl_core::FablModel model;
};

Trained train(int keep_joints)
{
  Trained t{fabl_core::testing::synthetic_dataset_with_distractors(3, 4), {}};
  std::vector<const fabl_core::LabeledSequence *> all;
  for (const auto & s : t.data.sequences) {all.push_back(&s);}
  t.model = fabl_core::train_model(all, t.data.layout, t.data.class_names, pyramid_options(keep_joints));
  return t;
}

TEST(BodyPartSelection, keeps_the_torso_and_the_joints_that_carry_the_classes)
{
  const auto t = train(3);
  // Layout: torso 0, hand 1, foot 2, head 3 (still), elbow 4 (moves, but the same in every class).
  EXPECT_EQ(t.model.feature_joints, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(t.model.feature_joint_count(), 3);
  EXPECT_EQ(t.model.feature_torso(), 0);
  EXPECT_EQ(t.model.feature_dimension(), t.model.pyramid.dimension(3));
  for (const auto & s : t.data.sequences) {EXPECT_EQ(t.model.classify(s.skeleton).label, s.label) << s.id;}
}

TEST(BodyPartSelection, features_are_those_of_the_kept_joints_alone)
{
  const auto t = train(3);
  const auto & s = t.data.sequences.front().skeleton;
  const auto reduced = t.model.feature_sequence(s);
  ASSERT_EQ(reduced.joint_count, 3);
  EXPECT_TRUE(reduced.positions.leftCols(9).isApprox(s.positions.leftCols(9)));
  Eigen::VectorXd expected = fabl_core::pyramid_features(reduced, 0, t.model.pyramid);
  expected = ((expected - t.model.feature_mean).array() / t.model.feature_scale.array()).matrix();
  EXPECT_LT((t.model.features(s) - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Input sequences keep every joint of the layout: a reduced one does not fit.
  EXPECT_THROW(t.model.features(reduced), fabl_core::InvalidInput);
}

TEST(BodyPartSelection, all_joints_when_the_count_is_zero_or_the_layout_size)
{
  EXPECT_TRUE(train(0).model.feature_joints.empty());
  EXPECT_TRUE(train(5).model.feature_joints.empty());
  EXPECT_THROW(train(1), fabl_core::InvalidInput);   // the torso alone has no features worth the name
}

TEST(BodyPartSelection, model_files_carry_the_selection)
{
  const auto t = train(3);
  const auto text = fabl_core::model_to_yaml(t.model);
  EXPECT_NE(text.find("feature_joints: [torso, hand, foot]"), std::string::npos) << text.substr(0, 2000);
  const auto back = fabl_core::parse_model(text, "selected.yaml");
  EXPECT_EQ(back.feature_joints, t.model.feature_joints);
  const auto & s = t.data.sequences.back().skeleton;
  EXPECT_LT((back.classify(s).scores - t.model.classify(s).scores).cwiseAbs().maxCoeff(), 1e-12);

  const auto expect_error = [&](const std::string & from, const std::string & to, const std::string & fragment) {
      std::string bad = text;
      bad.replace(bad.find(from), from.size(), to);
      try {
        fabl_core::parse_model(bad, "bad.yaml");
        ADD_FAILURE() << "expected an error for " << to;
      } catch (const fabl_core::FablError & e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      }
    };
  expect_error("feature_joints: [torso, hand, foot]", "feature_joints: [torso, hand, knee]", "'knee' is not a joint");
  expect_error("feature_joints: [torso, hand, foot]", "feature_joints: [hand, foot, head]", "torso");
  expect_error("feature_joints: [torso, hand, foot]", "feature_joints: [torso, foot, hand]", "layout order");
}

TEST(BodyPartSelection, inner_cross_validation_chooses_the_count_after_the_gammas)
{
  const auto ds = fabl_core::testing::synthetic_dataset_with_distractors(3, 3);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {if (s.subject != 3) {train.push_back(&s);}}
  fabl_core::HyperparameterGrid grid;
  grid.gamma_modality = {1.0};
  grid.gamma_joint = {0.1, 1.0};
  grid.levels = {2};
  grid.keep_joints = {0, 4, 3, 8};   // 8 >= the layout's 5 joints: skipped
  grid.second_moments = {false};    // the options' own: no stage of its own
  const auto sel = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, pyramid_options(0), grid);
  EXPECT_EQ(sel.candidates, 2 + 2);
  // The distractors carry nothing: dropping them costs no inner accuracy, and ties go to fewer joints.
  EXPECT_EQ(sel.keep_joints, 3);
  // A count fixed by the caller is kept, and no counts are tried.
  const auto fixed = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, pyramid_options(4), grid);
  EXPECT_EQ(fixed.candidates, 2);
  EXPECT_EQ(fixed.keep_joints, 4);
}

}  // namespace
