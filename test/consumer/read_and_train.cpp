// Links fabl_core::fabl_tools: a synthetic data set (a Dataset of the tools), trained on, classified.
#include <cstdio>

#include "fabl_core/learning/training.hpp"
#include "fabl_core/synthetic/synthetic_gestures.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

int main()
{
  const auto data = fabl_core::testing::synthetic_dataset(2, 3);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : data.sequences) {train.push_back(&s);}
  const auto model = fabl_core::train_model(train, data.layout, data.class_names, {});
  const auto c = model.classify(data.sequences.front().skeleton);
  std::printf("read_and_train: %zu sequences, first classified as %s; synthetic subject 3 is %.2f m tall\n",
    data.sequences.size(), data.class_names[static_cast<std::size_t>(c.label)].c_str(), fabl_core::synthetic_subject(3).height);
  return c.label == data.sequences.front().label ? 0 : 1;
}
