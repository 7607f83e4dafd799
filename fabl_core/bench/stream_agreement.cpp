// stream_agreement: how far StreamingSettings::quantized_weights (the default) moves decisions on real
// recordings. Streams every recording given through two recognisers of the same model, one with the
// weights quantized to 16 bits and one with float weights, and counts the decisions whose labels differ,
// the largest score difference, and the decisions whose float margin is within that difference.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "fabl_core/baxter_reader.hpp"
#include "fabl_core/model_io.hpp"
#include "fabl_core/msr_reader.hpp"
#include "fabl_core/streaming_recognizer.hpp"

int main(int argc, char ** argv)
{
  CLI::App app{"Compares streaming decisions with quantized and with float weights on recordings"};
  std::string model_path, format = "baxter";
  std::vector<std::string> inputs;
  int window = 45;
  app.add_option("-m,--model", model_path, "Model file written by 'fabl train' (pyramid recipe)")->required()->check(CLI::ExistingFile);
  app.add_option("--format", format, "Recording format")->check(CLI::IsMember({"baxter", "msr"}));
  app.add_option("--window", window, "Window in frames")->check(CLI::Range(12, 1000));
  app.add_option("inputs", inputs, "Recordings")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  const auto model = std::make_shared<const fabl_core::FablModel>(fabl_core::load_model(model_path));
  fabl_core::StreamingSettings quantized, exact;
  quantized.window_frames = exact.window_frames = window;
  exact.quantized_weights = false;
  long decisions = 0, differ = 0, close = 0, recordings = 0;
  double largest_apart = 0.0, largest_score = 0.0;
  for (const auto & path : inputs) {
    const auto seq = format == "msr" ? fabl_core::read_msr_sequence(path) :
      fabl_core::read_baxter_sequence(path, model->layout.size());
    // One recogniser pair per recording: each starts with an empty window.
    fabl_core::StreamingRecognizer q(model, quantized), f(model, exact);
    fabl_core::Decision a, b;
    for (int t = 0; t < seq.frames(); ++t) {
      const Eigen::VectorXd x = seq.positions.row(t).transpose();
      const double stamp = t / 30.0;
      const bool decided = q.push(1, stamp, x, a).decided;
      f.push(1, stamp, x, b);
      if (!decided) {continue;}
      ++decisions;
      const double apart = (a.scores - b.scores).cwiseAbs().maxCoeff();
      largest_apart = std::max(largest_apart, apart);
      largest_score = std::max(largest_score, b.scores.cwiseAbs().maxCoeff());
      differ += a.best_class != b.best_class;
      close += b.margin <= 2.0 * apart;
    }
    ++recordings;
  }
  fmt::print("{} recordings, {} decisions (window {} frames): labels differ in {}; largest score difference {:.3g} "
    "(largest |score| {:.3g}); float margin within twice that difference in {}\n",
    recordings, decisions, window, differ, largest_apart, largest_score, close);
  return 0;
}
