// Accuracy figures and subject-wise cross-validation.

#include <gtest/gtest.h>

#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

TEST(ConfusionMatrix, mean_class_accuracy_is_the_mean_of_the_normalised_diagonal)
{
  fabl_core::ConfusionMatrix c(3);
  // class 0: 3 of 4 right; class 1: 1 of 1; class 2: 0 of 5.
  for (int i = 0; i < 3; ++i) {c.add(0, 0);}
  c.add(0, 1);
  c.add(1, 1);
  for (int i = 0; i < 5; ++i) {c.add(2, 0);}
  // (3/4 + 1/1 + 0/5) / 3 = 58.33 %; overall (3 + 1) / 10 = 40 %.
  EXPECT_NEAR(c.mean_class_accuracy(), 100.0 * (0.75 + 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(c.overall_accuracy(), 40.0, 1e-12);
  EXPECT_NEAR(c.row_normalized()(0, 1), 0.25, 1e-12);
}

TEST(ConfusionMatrix, classes_without_test_samples_do_not_count)
{
  fabl_core::ConfusionMatrix c(3);
  c.add(0, 0);
  c.add(1, 0);
  EXPECT_NEAR(c.mean_class_accuracy(), 50.0, 1e-12);
  EXPECT_EQ(fabl_core::ConfusionMatrix(2).mean_class_accuracy(), 0.0);
}

TEST(CrossValidation, leave_one_subject_out_tests_each_subject_once)
{
  const auto ds = fabl_core::testing::synthetic_dataset(3, 5);
  const auto folds = fabl_core::leave_one_subject_out(ds);
  ASSERT_EQ(folds.size(), 3u);
  const auto r = fabl_core::cross_validate(ds, folds, fabl_core::TrainingOptions{});
  ASSERT_EQ(r.folds.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(r.folds[f].test_subjects, std::vector<int>{static_cast<int>(f) + 1});
    EXPECT_EQ(r.folds[f].test_samples, 15);
    EXPECT_EQ(r.folds[f].training_samples, 30);
  }
  EXPECT_EQ(r.confusion.total(), 45);
  // The three synthetic motions are easy to tell apart, also for people of another size.
  EXPECT_GT(r.confusion.mean_class_accuracy(), 90.0);
}

TEST(CrossValidation, fold_without_training_data_is_an_error)
{
  const auto ds = fabl_core::testing::synthetic_dataset(1, 3);
  EXPECT_THROW(fabl_core::cross_validate(ds, {{1}}, fabl_core::TrainingOptions{}), fabl_core::InvalidInput);
  EXPECT_THROW(fabl_core::cross_validate(ds, {{7}}, fabl_core::TrainingOptions{}), fabl_core::InvalidInput);
}

TEST(CrossValidation, reports_progress_per_fold)
{
  const auto ds = fabl_core::testing::synthetic_dataset(2, 2);
  std::vector<std::string> stages;
  fabl_core::cross_validate(ds, fabl_core::leave_one_subject_out(ds), fabl_core::TrainingOptions{},
    [&](int fold, int folds, const std::string & stage) {
      EXPECT_EQ(folds, 2);
      stages.push_back(std::to_string(fold) + ":" + stage.substr(0, stage.find(' ')));
    });
  EXPECT_EQ(stages, (std::vector<std::string>{"0:training", "0:testing", "1:training", "1:testing"}));
}

}  // namespace
