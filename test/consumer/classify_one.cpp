// Links fabl_core::fabl_core alone: a model made in code, saved, loaded and streamed a frame at a time.
#include <cstdio>

#include "fabl_core/model/model_io.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"

int main()
{
  fabl_core::FablModel m;
  m.layout.name = "two";
  m.layout.joints = {{"torso", -1}, {"hand", 0}};
  m.layout.torso = 0;
  m.class_names = {"still", "moving"};
  m.weights = Eigen::MatrixXd::Zero(m.pyramid.dimension(2), 2);
  m.weights(0, 1) = 1.0;
  m.bias = Eigen::VectorXd::Zero(2);
  m.kind = fabl_core::FeatureKind::pyramid;
  m.recipe.name = "pyramid";
  fabl_core::save_model(m, "consumer_model.yaml");
  const auto model = std::make_shared<const fabl_core::FablModel>(fabl_core::load_model("consumer_model.yaml"));
  fabl_core::StreamingSettings settings;
  settings.window_frames = 4;
  fabl_core::StreamingRecognizer r(model, settings);
  fabl_core::Decision d;
  int decisions = 0;
  for (int t = 0; t < 10; ++t) {
    Eigen::VectorXd frame(6);
    frame << 0.0, 0.0, 1.0, 0.3, 0.1 * t, 1.0;
    decisions += r.push(1, t / 30.0, frame, d).decided;
  }
  std::printf("classify_one: %d decisions, last %s\n", decisions, model->class_names[static_cast<std::size_t>(d.best_class)].c_str());
  return decisions == 7 ? 0 : 1;
}
