#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "json_report.hpp"
#include "report.hpp"

namespace fabl_cli
{

namespace
{

struct EvalArgs
{
  DataOptions data;
  ModelOptions model;
  std::string protocol;
  bool json{false};
  bool ablations{false};
  bool select{false};
  std::string test_subjects;
  std::string report;
};

/// One evaluation of a protocol: a name, the sequences it uses, the test subjects of each fold.
struct Run
{
  std::string name;
  fabl_core::Dataset dataset;
  std::vector<std::vector<int>> folds;
};

// The MSR Action3D protocol of Li et al. (CVPRW 2010): cross-subject with the odd subjects training,
// and three 8-action subsets.
const std::vector<int> kMsrTestSubjects = {2, 4, 6, 8, 10};
const std::map<std::string, std::vector<int>> kMsrSubsets = {
  {"as1", {2, 3, 5, 6, 10, 13, 18, 20}},
  {"as2", {1, 4, 7, 8, 9, 11, 12, 14}},
  {"as3", {6, 14, 15, 16, 17, 18, 19, 20}},
};

/// @p ds without the classes named in @p names, relabelled.
fabl_core::Dataset without(const fabl_core::Dataset & ds, const std::vector<std::string> & names)
{
  std::vector<int> keep;
  for (std::size_t c = 0; c < ds.class_names.size(); ++c) {
    if (std::find(names.begin(), names.end(), ds.class_names[c]) == names.end()) {keep.push_back(static_cast<int>(c) + 1);}
  }
  return subset(ds, keep);
}

/// UTKinect's 10 random half/half subject splits: random_splits_test_subjects.txt in the data folder, one
/// split per whitespace-separated field, each its test subjects.
std::vector<Run> random_splits(const fabl_core::Dataset & ds, const std::string & data_dir)
{
  const auto path = (std::filesystem::path(data_dir) / "random_splits_test_subjects.txt").string();
  std::ifstream in(path);
  if (!in) {throw fabl_core::ConfigError("--protocol random10: cannot open " + path);}
  std::vector<Run> runs;
  const auto subjects = ds.subjects();
  for (std::string field; in >> field; ) {
    auto test = parse_subject_list(field, path);
    for (int s : test) {
      if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) {
        throw fabl_core::ConfigError(path + ": split " + std::to_string(runs.size() + 1) + " names subject " +
                std::to_string(s) + ", which the data set does not have");
      }
    }
    runs.push_back({"split" + std::to_string(runs.size() + 1), ds, {test}});
  }
  if (runs.empty()) {throw fabl_core::ConfigError(path + ": no splits");}
  return runs;
}

std::vector<Run> runs_of(const fabl_core::Dataset & ds, const std::string & protocol, const std::string & test_subjects,
  const std::string & data_dir)
{
  if (protocol == "loso") {return {{"loso", ds, fabl_core::leave_one_subject_out(ds)}};}
  if (protocol == "loso-seq") {
    // Leave one sequence out (what UTKinect's papers call LOOCV): every sequence its own "subject".
    auto each = ds;
    for (std::size_t i = 0; i < each.sequences.size(); ++i) {each.sequences[i].subject = static_cast<int>(i + 1);}
    return {{"loso-seq", each, fabl_core::leave_one_subject_out(each)}};
  }
  if (protocol == "random10") {
    if (ds.name != "utkinect") {throw fabl_core::ConfigError("--protocol random10 is for --dataset utkinect");}
    return random_splits(ds, data_dir);
  }
  if (protocol == "split") {
    if (test_subjects.empty()) {throw fabl_core::ConfigError("--protocol split needs --test-subjects, e.g. 2,4");}
    const auto test = parse_subject_list(test_subjects, "--test-subjects");
    const auto subjects = ds.subjects();
    for (int t : test) {
      if (std::find(subjects.begin(), subjects.end(), t) == subjects.end()) {
        std::string have;
        for (int s : subjects) {have += (have.empty() ? "" : ",") + std::to_string(s);}
        throw fabl_core::ConfigError("--test-subjects: subject " + std::to_string(t) + " is not in the data (subjects " +
                have + ")");
      }
    }
    return {{"split", ds, {test}}};
  }
  if (protocol == "loso12") {
    if (ds.name != "cad60") {throw fabl_core::ConfigError("--protocol loso12 is for --dataset cad60");}
    const auto twelve = without(ds, {"still", "random"});
    return {{"loso12", twelve, fabl_core::leave_one_subject_out(twelve)}};
  }
  if (ds.name != "msr") {
    throw fabl_core::ConfigError("--protocol " + protocol + " is for --dataset msr (use loso for " + ds.name + ")");
  }
  if (protocol == "cs20") {return {{"cs20", ds, {kMsrTestSubjects}}};}
  if (protocol == "as") {
    std::vector<Run> r;
    for (const auto & [name, actions] : kMsrSubsets) {r.push_back({name, subset(ds, actions), {kMsrTestSubjects}});}
    return r;
  }
  return {{protocol, subset(ds, kMsrSubsets.at(protocol)), {kMsrTestSubjects}}};
}

std::string describe(const std::string & protocol, const fabl_core::Dataset & ds)
{
  if (protocol == "loso") {
    return fmt::format("{}-fold cross-subject (leave one subject out)", ds.subjects().size());
  }
  if (protocol == "loso12") {return "leave one person out, 12 activities (still and random left out)";}
  if (protocol == "split") {return "subject-wise split (test subjects given)";}
  if (protocol == "loso-seq") {return "leave one sequence out (" + std::to_string(ds.sequences.size()) + " folds)";}
  if (protocol == "random10") {return "10 random half/half subject splits (random_splits_test_subjects.txt), mean and sd";}
  const std::string split = "train subjects 1,3,5,7,9, test 2,4,6,8,10";
  if (protocol == "cs20") {return "cross-subject, all 20 actions (" + split + ")";}
  if (protocol == "as") {return "cross-subject within AS1, AS2, AS3 and their mean (" + split + ")";}
  return "cross-subject within " + protocol + " (" + split + ")";
}

fabl_core::EvaluationResult evaluate(const Run & run, const fabl_core::TrainingOptions & options,
  const std::optional<fabl_core::HyperparameterGrid> & grid)
{
  return fabl_core::cross_validate(run.dataset, run.folds, options,
           [&](int fold, int folds, const std::string & stage) {
             progress(fmt::format("{}: fold {}/{}: {}", run.name, fold + 1, folds, stage));
           }, grid ? &*grid : nullptr);
}

void run_eval(const EvalArgs & a)
{
  if (!a.report.empty()) {prepare_report_folder(a.report);}
  const auto ds = load_dataset(a.data);
  const auto options = make_training_options(a.model, ds.layout);
  const std::string protocol = a.protocol.empty() ?
    (ds.name == "msr" ? "cs20" : ds.name == "generic" && !a.test_subjects.empty() ? "split" : "loso") : a.protocol;
  if (!a.data.actions.empty() && protocol.rfind("as", 0) == 0) {
    throw fabl_core::ConfigError("--actions with --protocol " + protocol + ": the protocol chooses MSR's actions itself "
            "(use --protocol loso or cs20 with --actions)");
  }
  const auto runs = runs_of(ds, protocol, a.test_subjects, a.data.data);

  // The paper's ablations: the full model, feature learning only (gamma_joint = 0) and body-part
  // learning only (gamma_modality = 0), with everything else as given.
  struct Variant {const char * key; const char * title; double gm; double gj;};
  std::vector<Variant> variants = {{"fabl", "FABL (both norms)", options.solver.gamma_modality, options.solver.gamma_joint}};
  if (a.ablations) {
    variants.push_back({"feature_only", "feature learning only (gamma_joint = 0)", options.solver.gamma_modality, 0.0});
    variants.push_back({"body_part_only", "body-part learning only (gamma_modality = 0)", 0.0, options.solver.gamma_joint});
  }

  nlohmann::json out_variants;
  std::vector<ReportRun> report_runs;
  std::string table = fmt::format("{:<46} {:>8} {:>16} {:>12}\n", "variant", "run", "mean class (%)", "overall (%)");
  for (const auto & v : variants) {
    auto o = options;
    o.solver.gamma_modality = v.gm;
    o.solver.gamma_joint = v.gj;
    nlohmann::json per_run;
    double mean_sum = 0.0, overall_sum = 0.0, mean_sq = 0.0, overall_sq = 0.0;
    for (const auto & run : runs) {
      progress(std::string("variant: ") + v.title + ", run " + run.name);
      const auto r = evaluate(run, o, selection_grid(a.model, o, a.select));
      if (!a.report.empty() && std::string(v.key) == "fabl") {
        const bool selected = !r.folds.empty() && r.folds.front().selection;
        const auto ro = selected ? r.folds.front().selection->applied_to(o) : o;
        std::vector<const fabl_core::LabeledSequence *> all;
        for (const auto & sq : run.dataset.sequences) {all.push_back(&sq);}
        progress("report: training on all " + std::to_string(all.size()) + " sequences of " + run.name + " for the pictures");
        report_runs.push_back({run.name, run.dataset, r,
            fabl_core::train_model(all, run.dataset.layout, run.dataset.class_names, ro)});
      }
      auto j = evaluation_to_json(r, o);
      j["protocol"] = run.name;
      per_run[run.name] = j;
      mean_sum += r.confusion.mean_class_accuracy();
      overall_sum += r.confusion.overall_accuracy();
      mean_sq += r.confusion.mean_class_accuracy() * r.confusion.mean_class_accuracy();
      overall_sq += r.confusion.overall_accuracy() * r.confusion.overall_accuracy();
      table += fmt::format("{:<46} {:>8} {:>16.2f} {:>12.2f}\n", v.title, run.name, r.confusion.mean_class_accuracy(),
          r.confusion.overall_accuracy());
      if (!a.ablations && runs.size() == 1 && !a.json && a.report.empty()) {
        fmt::print("{} on {} ({} sequences), recipe {}, {}, intercept {}, ranges {}\n",
          describe(protocol, ds), ds.name, run.dataset.sequences.size(), o.recipe.name,
          a.select ? std::string("gammas selected per fold") :
          fmt::format("gamma_modality {}, gamma_joint {}{}", o.solver.gamma_modality, o.solver.gamma_joint,
            selection_grid(a.model, o, false) ? ", second moments chosen per fold" : ""),
          fabl_core::to_string(o.solver.intercept),
          o.kind == fabl_core::FeatureKind::pyramid ? "n/a (pyramid recipe)" :
          o.fixed_ranges ? a.model.ranges_csv : "fitted on the training subjects");
        fmt::print("{}", evaluation_to_text(r));
        return;
      }
    }
    nlohmann::json vj;
    if (runs.size() == 1) {
      vj = per_run[runs.front().name];
    } else {
      const double n = static_cast<double>(runs.size());
      // Sample standard deviation over the runs (the splits), as papers report mean ± sd.
      const auto sd = [n](double sum, double sq) {return std::sqrt(std::max(0.0, (sq - sum * sum / n) / (n - 1.0)));};
      vj = {{"runs", per_run}, {"mean_class_accuracy", mean_sum / n}, {"overall_accuracy", overall_sum / n},
        {"mean_class_accuracy_sd", sd(mean_sum, mean_sq)}, {"overall_accuracy_sd", sd(overall_sum, overall_sq)}};
      table += fmt::format("{:<46} {:>8} {:>16.2f} {:>12.2f}\n", v.title, "mean", mean_sum / n, overall_sum / n);
      table += fmt::format("{:<46} {:>8} {:>16.2f} {:>12.2f}\n", v.title, "sd", sd(mean_sum, mean_sq), sd(overall_sum, overall_sq));
    }
    out_variants[v.key] = vj;
  }
  if (!a.report.empty()) {
    write_report(a.report, describe(protocol, ds) + " on " + ds.name + ", recipe " + options.recipe.name, report_runs);
    progress("report written to " + a.report + "/summary.md");
  }
  if (a.json) {
    nlohmann::json j = a.ablations ? nlohmann::json{{"variants", out_variants}} : out_variants["fabl"];
    j["dataset"] = ds.name;
    j["layout"] = ds.layout.name;
    nlohmann::json mappings = nlohmann::json::array();
    for (const auto & m : ds.mappings) {mappings.push_back({{"from", m.from}, {"to", m.to}, {"sequences", m.sequences}});}
    j["layout_mappings"] = mappings;
    j["protocol"] = protocol;
    j["protocol_description"] = describe(protocol, ds);
    std::cout << j.dump(2) << std::endl;
  } else {
    fmt::print("{} on {}, recipe {}\n{}", describe(protocol, ds), ds.name, options.recipe.name, table);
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
  cmd->add_option("--protocol", args->protocol,
    "loso (leave one subject out; default for baxter, cad60 and utkinect), split (--test-subjects; utkinect's "
    "cross-subject split is --test-subjects 2,4,6,8,10), loso-seq (leave one sequence out), random10 (utkinect: its "
    "10 random subject splits, mean and sd), loso12 (cad60 without still and random), or for msr: cs20 (default), "
    "as1, as2, as3, as (all three and their mean)")
  ->check(CLI::IsMember({"loso", "loso12", "loso-seq", "random10", "split", "cs20", "as1", "as2", "as3", "as"}));
  cmd->add_option("--test-subjects", args->test_subjects, "Test subjects of --protocol split, e.g. 2,4");
  cmd->add_option("--report", args->report,
    "Write DIR/summary.md with the accuracy table and SVG pictures: confusion matrices, joint importance on the "
    "skeleton, modality importance");
  cmd->add_flag("--json", args->json, "Print one JSON object (accuracies in percent, confusion, per-fold figures)");
  cmd->add_flag("--select", args->select,
    "Choose gamma_modality and gamma_joint (0.01, 0.1, 1, 10) per fold by cross-validation inside its "
    "training subjects (at most 5 inner folds by subject; one subject: by sequence), at the pyramid depth of "
    "--levels; of the candidates within one standard error of the best inner accuracy, the simplest wins (the "
    "largest gamma_joint, then gamma_modality); then, with those fixed, the second moments, the mirror "
    "augmentation (--mirror auto, the default), the paper's histograms instead (default recipe) and the body-part "
    "selection. Without --select the default recipe still chooses the second moments, the mirror augmentation "
    "and between its features and the paper's histograms so, each kept only if better by more than the standard "
    "error of the fold-by-fold differences, unless given. The test subjects are never used");
  cmd->add_flag("--ablations", args->ablations,
    "Also run feature learning only (gamma_joint = 0) and body-part learning only (gamma_modality = 0)");
  cmd->callback([args]() {run_eval(*args);});
}

}  // namespace fabl_cli
