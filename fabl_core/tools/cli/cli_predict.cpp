#include <fmt/format.h>

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/datasets/cad60_reader.hpp"
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_core/model/model_io.hpp"

namespace fabl_cli
{

namespace
{

struct PredictArgs
{
  std::string model;
  std::string format{"baxter"};
  std::vector<std::string> inputs;
  bool json{false};
};

void run_predict(const PredictArgs & a)
{
  const auto model = fabl_core::load_model(a.model);
  nlohmann::json results = nlohmann::json::array();
  for (const auto & path : a.inputs) {
    const auto seq = a.format == "msr" ? fabl_core::read_msr_sequence(path) :
      a.format == "cad60" ? fabl_core::read_cad60_sequence(path) :
      a.format == "generic" ? fabl_core::read_generic_sequence(path, model.layout) :
      fabl_core::read_baxter_sequence(path, model.layout.size());
    const auto c = model.classify(seq);
    const auto & label = model.class_names[static_cast<std::size_t>(c.label)];
    if (a.json) {
      results.push_back({{"file", path}, {"label", label}, {"class_index", c.label},
          {"scores", std::vector<double>(c.scores.data(), c.scores.data() + c.scores.size())}, {"frames", seq.frames()}});
    } else {
      fmt::print("{}: {} (score {:.3f}, {} frames)\n", path, label, c.scores(c.label), seq.frames());
    }
  }
  if (a.json) {std::cout << results.dump(2) << std::endl;}
}

}  // namespace

void add_predict_command(CLI::App & app)
{
  auto args = std::make_shared<PredictArgs>();
  auto * cmd = app.add_subcommand("predict", "Classify recordings with a trained model");
  cmd->add_option("-m,--model", args->model, "Model file written by 'fabl train'")->required()->check(CLI::ExistingFile);
  cmd->add_option("inputs", args->inputs, "Recordings to classify")->required()->check(CLI::ExistingFile);
  cmd->add_option("--format", args->format, "Recording format: baxter, msr, cad60 or generic (a sequence CSV)")
  ->check(CLI::IsMember({"baxter", "msr", "cad60", "generic"}))->capture_default_str();
  cmd->add_flag("--json", args->json, "Print a JSON array with the label and every class score per file");
  cmd->callback([args]() {run_predict(*args);});
}

}  // namespace fabl_cli
