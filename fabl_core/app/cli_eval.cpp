#include <fmt/format.h>

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fabl_core/evaluation.hpp"
#include "json_report.hpp"

namespace fabl_cli
{

namespace
{

struct EvalArgs
{
  DataOptions data;
  ModelOptions model;
  bool json{false};
  bool ablations{false};
};

fabl_core::EvaluationResult evaluate(const fabl_core::Dataset & ds, const fabl_core::TrainingOptions & options)
{
  return fabl_core::cross_validate(ds, fabl_core::leave_one_subject_out(ds), options,
           [](int fold, int folds, const std::string & stage) {
             progress(fmt::format("fold {}/{}: {}", fold + 1, folds, stage));
           });
}

void run_eval(const EvalArgs & a)
{
  const auto ds = load_dataset(a.data);
  const auto options = make_training_options(a.model, ds.layout);
  const std::string protocol = fmt::format("{}-fold cross-subject (leave one subject out)", ds.subjects().size());

  if (!a.ablations) {
    const auto r = evaluate(ds, options);
    if (a.json) {
      auto j = evaluation_to_json(r, options);
      j["dataset"] = ds.name;
      j["protocol"] = protocol;
      std::cout << j.dump(2) << std::endl;
    } else {
      fmt::print("{} on {} ({} sequences), recipe {}, gamma_modality {}, gamma_joint {}, intercept {}, ranges {}\n",
        protocol, ds.name, ds.sequences.size(), options.recipe.name, options.solver.gamma_modality,
        options.solver.gamma_joint, fabl_core::to_string(options.solver.intercept),
        options.fixed_ranges ? a.model.ranges_csv : "fitted on the training subjects");
      fmt::print("{}", evaluation_to_text(r));
    }
    return;
  }

  // The paper's ablations: the full model, feature learning only (gamma_joint = 0) and body-part
  // learning only (gamma_modality = 0), with everything else as given.
  struct Variant {const char * key; const char * title; double gm; double gj;};
  const Variant variants[] = {
    {"fabl", "FABL (both norms)", options.solver.gamma_modality, options.solver.gamma_joint},
    {"feature_only", "feature learning only (gamma_joint = 0)", options.solver.gamma_modality, 0.0},
    {"body_part_only", "body-part learning only (gamma_modality = 0)", 0.0, options.solver.gamma_joint},
  };
  nlohmann::json all;
  std::string table = fmt::format("{:<46} {:>16} {:>12}\n", "variant", "mean class (%)", "overall (%)");
  for (const auto & v : variants) {
    auto o = options;
    o.solver.gamma_modality = v.gm;
    o.solver.gamma_joint = v.gj;
    progress(std::string("variant: ") + v.title);
    const auto r = evaluate(ds, o);
    all[v.key] = evaluation_to_json(r, o);
    table += fmt::format("{:<46} {:>16.2f} {:>12.2f}\n", v.title, r.confusion.mean_class_accuracy(),
        r.confusion.overall_accuracy());
  }
  if (a.json) {
    std::cout << nlohmann::json{{"dataset", ds.name}, {"protocol", protocol}, {"variants", all}}.dump(2) << std::endl;
  } else {
    fmt::print("{} on {}\n{}", protocol, ds.name, table);
  }
}

}  // namespace

void add_eval_command(CLI::App & app)
{
  auto args = std::make_shared<EvalArgs>();
  auto * cmd = app.add_subcommand("eval",
      "Cross-validate subject-wise (train on the other subjects, test on each) and report accuracy");
  add_data_options(*cmd, args->data);
  add_model_options(*cmd, args->model);
  cmd->add_flag("--json", args->json, "Print one JSON object (accuracies in percent, confusion, per-fold figures)");
  cmd->add_flag("--ablations", args->ablations,
    "Also run feature learning only (gamma_joint = 0) and body-part learning only (gamma_modality = 0)");
  cmd->callback([args]() {run_eval(*args);});
}

}  // namespace fabl_cli
