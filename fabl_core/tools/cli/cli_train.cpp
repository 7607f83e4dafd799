#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "selection_text.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/model/model_io.hpp"

namespace fabl_cli
{

namespace
{

struct TrainArgs
{
  DataOptions data;
  ModelOptions model;
  std::string output;
  bool select{false};
};

/// Refuses an output path whose model could not be written, before the data are read and the model
/// trained (minutes on a large data set); an existing file is left as it is until the new model is saved.
void check_output_path(const std::string & output)
{
  namespace fs = std::filesystem;
  const fs::path path(output);
  std::error_code ec;
  if (fs::is_directory(path, ec)) {throw fabl_core::ConfigError("-o " + output + ": is a folder, not a model file");}
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) {
    throw fabl_core::ConfigError("-o " + output + ": the folder '" + folder.string() + "' does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0 || (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)) {
    throw fabl_core::ConfigError("-o " + output + ": not writable");
  }
}

void run_train(const TrainArgs & a)
{
  check_output_path(a.output);
  const auto ds = load_dataset(a.data);
  auto options = make_training_options(a.model, ds.layout);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {train.push_back(&s);}
  if (const auto grid = selection_grid(a.model, options, a.select)) {
    // The same choice `fabl eval` makes per fold, here on all the given sequences.
    progress("selecting hyperparameters on the " + std::to_string(train.size()) + " sequences");
    const auto sel = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, options, *grid);
    options = sel.applied_to(options);
    fmt::print("selected by cross-validation ({} candidates): {} (mean class accuracy {:.2f} %)\n", sel.candidates,
      selection_text(sel), sel.inner_accuracy);
  }
  progress("training on " + std::to_string(train.size()) + " sequences");
  fabl_core::FablFit fit;
  const auto model = fabl_core::train_model(train, ds.layout, ds.class_names, options, &fit);
  fabl_core::save_model(model, a.output);
  std::size_t crops = 0;
  for (const auto * s : train) {crops += static_cast<std::size_t>(fabl_core::temporal_crop_count(*s, options.temporal_crop));}
  std::string augmented = crops ? fmt::format(" and {} temporal crops of them", crops) : std::string();
  if (options.mirror) {augmented += crops ? ", and the sequences mirrored" : " and their mirror images";}
  fmt::print("trained on {} sequences{}: {} features x {} classes, {} iterations{}, objective {:.6g}; saved {}\n",
    train.size(), augmented, model.feature_dimension(), model.class_count(), fit.iterations,
    fit.converged ? "" : " (iteration limit reached)", fit.objective.empty() ? 0.0 : fit.objective.back(), a.output);
  if (!model.feature_joints.empty()) {
    std::string names;
    for (int j : model.feature_joints) {names += (names.empty() ? "" : ", ") + model.layout.joints[static_cast<std::size_t>(j)].name;}
    fmt::print("body-part selection: {} of {} joints: {}\n", model.feature_joint_count(), model.layout.size(), names);
  }
}

}  // namespace

void add_train_command(CLI::App & app)
{
  auto args = std::make_shared<TrainArgs>();
  auto * cmd = app.add_subcommand("train", "Train a FABL model on recorded sequences and write it as a YAML model file");
  add_data_options(*cmd, args->data);
  add_model_options(*cmd, args->model);
  cmd->add_option("-o,--output", args->output, "Model file to write")->required();
  cmd->add_flag("--select", args->select,
    "Choose gamma_modality, gamma_joint (at the depth of --levels), the second moments, the mirror augmentation "
    "(--mirror auto, the default), the recipe and the body-part selection by cross-validation on "
    "these sequences (by subject, at most 5 folds; one subject: 4 folds of its sequences), the simplest candidate "
    "within one standard error of the best, as eval --select does per fold");
  cmd->callback([args]() {run_train(*args);});
}

}  // namespace fabl_cli
